// node --test: the replay's regrowth rule (SPEC section 1) on hand-made lives.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { buildFrames } from '../src/replay-model.js';

const config = {
  world: { layout: ['E0', '00'], energy_regrowth_delay: 3 },
  agent: { start: [0, 0], initial_energy: 1, initial_maintenance: 1 },
};
const stay = (t) => ({ t, action: 'stay', row: 0, col: 0, energy: 1, maintenance: 1 });

test('frame 0 is the start with every energy cell full', () => {
  const { frames } = buildFrames({ age: 0, cause: 'energy', steps: [] }, config);
  assert.equal(frames.length, 1);
  assert.deepEqual([frames[0].row, frames[0].col], [0, 0]);
  assert.equal(frames[0].empty.size, 0);
});

test('a cell taken at step t is empty for steps t+1..t+delay, then taken again', () => {
  const steps = [1, 2, 3, 4, 5, 6].map(stay);
  const { frames } = buildFrames({ age: 6, cause: 'energy', steps }, config);
  // Taken at step 1: sensed empty at steps 2, 3, 4; full at step 5, taken again.
  assert.deepEqual(frames.map((f) => f.ate), [false, true, false, false, false, true, false]);
  assert.deepEqual(frames.map((f) => f.empty.get('0,0') || 0), [0, 3, 2, 1, 0, 3, 2]);
});

test('a move does not take energy and positions follow the steps', () => {
  const steps = [
    { t: 1, action: 'east', row: 0, col: 1, energy: 0.9, maintenance: 0.9 },
    { t: 2, action: 'west', row: 0, col: 0, energy: 0.8, maintenance: 0.8 },
    { t: 3, action: 'stay', row: 0, col: 0, energy: 1, maintenance: 0.7 },
  ];
  const { frames } = buildFrames({ age: 3, cause: 'energy', steps }, config);
  assert.deepEqual(frames.map((f) => f.ate), [false, false, false, true]);
  assert.deepEqual([frames[1].row, frames[1].col], [0, 1]);
  assert.equal(frames[3].empty.get('0,0'), 3);
});

test('delay 0 never empties a cell', () => {
  const c = { ...config, world: { ...config.world, energy_regrowth_delay: 0 } };
  const { frames } = buildFrames({ age: 2, cause: 'energy', steps: [stay(1), stay(2)] }, c);
  assert.deepEqual(frames.map((f) => f.ate), [false, true, true]);
  assert.equal(frames[2].empty.size, 0);
});

test('a variable cell keeps its letter, regrows with its own delay, and frames carry its level', () => {
  const c = {
    world: { layout: ['W0', 'E0'], energy_regrowth_delay: 7 },
    agent: { start: [0, 0], variables: [{ name: 'water', cell: 'W', regrowth_delay: 2, initial: 0.5 }] },
  };
  const step = (t, water) => ({ t, action: 'stay', row: 0, col: 0, energy: 1, maintenance: 1, variables: { water } });
  const { world, frames } = buildFrames({ age: 4, cause: 'energy', steps: [step(1, 1), step(2, 0.9), step(3, 0.8), step(4, 1)] }, c);
  assert.deepEqual(world.layout, ['W0', 'E0']);
  assert.equal(frames[0].variables.water, 0.5);
  // Taken at step 1: empty at steps 2 and 3, full at step 4, taken again.
  assert.deepEqual(frames.map((f) => f.took), [null, 'water', null, null, 'water']);
  assert.deepEqual(frames.map((f) => f.empty.get('0,0') || 0), [0, 2, 1, 0, 2]);
  assert.deepEqual(frames.map((f) => f.variables.water), [0.5, 1, 0.9, 0.8, 1]);
});

test('an undeclared letter is an empty cell', () => {
  const { world } = buildFrames({ age: 0, cause: 'energy', steps: [] }, { world: { layout: ['HW'] } });
  assert.deepEqual(world.layout, ['H0']);
});

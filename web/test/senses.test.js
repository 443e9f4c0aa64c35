// node --test: the senses' form value, the grouping of what a life record says the agent sensed
// (checked against lives `alad evaluate` recorded, fixtures/life-senses*.json, and the world
// recomputed here), and the job page's ceiling line.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { sensesOf, sensesValue, inputsAt, sensedGroups, ceilingParts, bestTestSurvived, WAYS } from '../src/senses.js';
import { buildFrames, worldOf } from '../src/replay-model.js';

const fixture = (name) => JSON.parse(readFileSync(new URL(`./fixtures/${name}`, import.meta.url), 'utf8'));

test('the form sends agent.senses only when a sense beyond cell is ticked, in the inputs order', () => {
  assert.deepEqual(sensesValue([]), {});
  assert.deepEqual(sensesValue(new Set()), {});
  assert.deepEqual(sensesValue(['last_action', 'neighbours']), { value: ['cell', 'neighbours', 'last_action'] });
  assert.deepEqual(sensesValue(['smell', 'last_action', 'neighbours']), { value: ['cell', 'neighbours', 'smell', 'last_action'] });
  assert.deepEqual(sensesValue(['cell', 'bogus']), {});
});

test('Run again reads the senses of a job configuration', () => {
  assert.deepEqual([...sensesOf({ agent: { senses: ['cell', 'smell', 'last_action'] } })], ['smell', 'last_action']);
  assert.deepEqual([...sensesOf({ agent: {} })], []);
  assert.deepEqual([...sensesOf(null)], []);
  // What the form reads back is what the job had.
  assert.deepEqual(sensesValue(sensesOf({ agent: { senses: ['cell', 'neighbours', 'smell'] } })), { value: ['cell', 'neighbours', 'smell'] });
});

test('frame k shows the inputs of step k + 1; none after the last step or without senses', () => {
  const { life } = fixture('life-senses.json');
  assert.deepEqual(inputsAt(life, 0), life.steps[0].inputs);
  assert.deepEqual(inputsAt(life, life.age - 1), life.steps[life.age - 1].inputs);
  assert.equal(inputsAt(life, life.age), null);
  const plain = fixture('life-linear.json').life;
  assert.equal(inputsAt(plain, 0), null);
});

// What the agent should sense in the world, recomputed from the layout, the replay model's
// regrowth and senses.hpp's definitions, to compare with what the daemon recorded.
function expected(config, frame, world, topology) {
  const { rows, cols, layout } = world;
  const move = (r, c, way) => {
    const [dr, dc] = { north: [-1, 0], east: [0, 1], south: [1, 0], west: [0, -1] }[way];
    let [nr, nc] = [r + dr, c + dc];
    if (topology === 'torus') return [(nr + rows) % rows, (nc + cols) % cols];
    if (nr < 0 || nr >= rows || nc < 0 || nc >= cols) return [r, c]; // a wall: its own cell
    return [nr, nc];
  };
  const full = (r, c) => layout[r][c] === 'E' && !frame.empty.has(`${r},${c}`);
  const dist = (r, c, r2, c2) => {
    let dr = Math.abs(r - r2); let dc = Math.abs(c - c2);
    if (topology === 'torus') { dr = Math.min(dr, rows - dr); dc = Math.min(dc, cols - dc); }
    return dr + dc;
  };
  const scent = (r, c, want) => {
    let best = -1;
    for (let i = 0; i < rows; i++) for (let j = 0; j < cols; j++) {
      if (want(i, j)) { const d = dist(r, c, i, j); if (best < 0 || d < best) best = d; }
    }
    return best < 0 ? 0 : 1 - best / (rows + cols);
  };
  const at = (way) => (way === 'here' ? [frame.row, frame.col] : move(frame.row, frame.col, way));
  // Drive: the places (here and the neighbours) nearest to a cell of the lowest level (a share
  // of its maximum; ties to energy, then maintenance, then the variables).
  const levels = [[frame.energy / world.maxEnergy, 'E'], [frame.maintenance / world.maxMaintenance, 'H'],
    ...world.variables.map((v) => [frame.variables[v.name] / v.max, v.cell])];
  let need = levels[0];
  for (const l of levels) if (l[0] < need[0]) need = l;
  return {
    drive: (() => {
      const d = ['here', ...WAYS].map((w) => [w, scent(...at(w), (i, j) => layout[i][j] === need[1])]);
      const top = Math.max(...d.map(([, x]) => x));
      return d.filter(([, x]) => top > 0 && x === top).map(([w]) => w);
    })(),
    neighbours: WAYS.map((way) => {
      const [r, c] = at(way);
      return { way, home: layout[r][c] === 'H' ? 1 : 0, energy_cell: layout[r][c] === 'E' ? 1 : 0, full_energy_cell: full(r, c) ? 1 : 0 };
    }),
    scents: [['full_energy', full], ['energy', (i, j) => layout[i][j] === 'E'], ['home', (i, j) => layout[i][j] === 'H']].map(([kind, want]) =>
      Object.fromEntries(['here', ...WAYS].map((w) => [w, scent(...at(w), want)]).concat([['kind', kind]]))),
    need: need[1],
  };
}

for (const name of ['life-senses.json', 'life-senses-bounded.json']) {
  test(`${name}: the grouped inputs are the world as the agent stands in it, step by step`, () => {
    const { config, life } = fixture(name);
    const world = worldOf(config);
    const topology = config.world.topology || 'torus';
    const { frames } = buildFrames(life, config);
    assert.ok(life.age > 5);
    const needs = new Set();
    for (let k = 0; k < life.age; k++) {
      const g = sensedGroups(life.inputs, inputsAt(life, k));
      const f = frames[k];
      const here = world.layout[f.row][f.col];
      assert.equal(g.cell.home, here === 'H' ? 1 : 0, `step ${k + 1}`);
      assert.equal(g.cell.energy_cell, here === 'E' ? 1 : 0, `step ${k + 1}`);
      const want = expected(config, f, world, topology);
      assert.deepEqual(g.neighbours, want.neighbours, `step ${k + 1}`);
      assert.deepEqual(g.scents.map((s) => s.kind), ['full_energy', 'energy', 'home']);
      for (const [i, s] of g.scents.entries()) {
        for (const w of ['here', ...WAYS]) assert.ok(Math.abs(s[w] - want.scents[i][w]) < 1e-12, `step ${k + 1} ${s.kind} ${w}: ${s[w]} vs ${want.scents[i][w]}`);
      }
      assert.deepEqual(g.drive, want.drive, `step ${k + 1}: drive`);
      assert.ok(g.drive.length >= 1);
      needs.add(want.need);
      // The levels (and a variable's inputs) are the other inputs: the frame's, before the step.
      assert.deepEqual(g.other.map((o) => o.name).slice(0, 2), ['energy', 'maintenance']);
      assert.ok(Math.abs(g.other[0].value - f.energy) < 1e-12);
      if (config.agent.senses.includes('last_action')) assert.equal(g.lastAction, k === 0 ? 'none' : life.steps[k - 1].action);
      else assert.equal(g.lastAction, null);
    }
    // The drive followed more than one need in the life.
    assert.ok(needs.size >= 2, `drive followed only ${[...needs]}`);
  });
}

test('the bounded fixture starts in a corner: its walls read as the home it stands on', () => {
  const { life } = fixture('life-senses-bounded.json');
  const g = sensedGroups(life.inputs, inputsAt(life, 0));
  assert.deepEqual(g.neighbours.filter((n) => n.home === 1).map((n) => n.way), ['north', 'west']);
  assert.equal(g.scents[2].here, 1); // standing on home
});

test('the ceiling line: survival, ceiling, and the blind bound when there is one', () => {
  const ceiling = { worlds: 200, survivable: 196, fraction: 0.98, for_ever: 196, undecided: 0, blind: { survivable: 72, fraction: 0.36, decided: true } };
  assert.deepEqual(ceilingParts(0.27, ceiling).map((p) => p.text), [
    'held-out survival 27%', 'ceiling 98% (an agent that knew each world)', 'paper’s senses at most 36%']);
  assert.deepEqual(ceilingParts(null, { ...ceiling, blind: null, undecided: 2 }).map((p) => p.text), [
    'ceiling 98% (an agent that knew each world, 2 undecided)']);
  assert.deepEqual(ceilingParts(0.125, { ...ceiling, blind: { survivable: 3, fraction: 0.015, decided: false } }).map((p) => p.key), ['survived', 'ceiling', 'blind']);
  assert.equal(ceilingParts(0.125, null)[0].text, 'held-out survival 12.5%');
  assert.match(ceilingParts(0, { ...ceiling, blind: { fraction: 0.015, decided: false } })[2].text, /at most 1\.5% \(search cut short\)/);
  assert.deepEqual(ceilingParts(null, null), []);
});

test('the held-out survival shown is the best run’s latest record', () => {
  const recs = { 0: { generation: 9, test_survived: 0.5 }, 1: { generation: 7, test_survived: 0.25 }, 2: { generation: 3 } };
  assert.deepEqual(bestTestSurvived(1, (r) => recs[r]), { value: 0.25, run: 1, generation: 7 });
  assert.equal(bestTestSurvived(2, (r) => recs[r]), null); // no test worlds in its records
  assert.equal(bestTestSurvived(null, (r) => recs[r]), null);
  assert.equal(bestTestSurvived(4, () => null), null);
});

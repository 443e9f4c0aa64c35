import { test } from 'node:test';
import assert from 'node:assert/strict';
import { evaluateChoice, worldChoices } from '../src/replay-worlds.js';

test('a job with one world has one choice, world 0, its own config', () => {
  const cfg = { world: { layout: ['H.', '.E'], topology: 'torus' }, agent: { start: [0, 0] } };
  const c = worldChoices(cfg);
  assert.equal(c.length, 1);
  assert.equal(c[0].query, '?world=0');
  assert.deepEqual(c[0].config.world.layout, ['H.', '.E']);
  assert.deepEqual(c[0].config.agent.start, [0, 0]);
});

test('training then test worlds, each with its layout and start', () => {
  const cfg = {
    worlds: [{ layout: ['HE'], topology: 'bounded', start: [0, 1] }, { layout: ['H..', '..E'], topology: 'torus' }],
    test_worlds: [{ layout: ['EH', '..'], topology: 'torus', start: [1, 0] }],
    agent: { start: [0, 0], max_age: 9 },
  };
  const c = worldChoices(cfg);
  assert.deepEqual(c.map((x) => x.query), ['?world=0', '?world=1', '?test=1&world=0']);
  assert.deepEqual(c.map((x) => x.label), ['training world 0 (1×2)', 'training world 1 (2×3)', 'test world 0 (2×2)']);
  assert.deepEqual(c[0].config.agent.start, [0, 1]);
  assert.equal(c[0].config.world.topology, 'bounded');
  assert.equal('start' in c[0].config.world, false);
  assert.deepEqual(c[1].config.agent.start, [0, 0]);
  assert.deepEqual(c[2].config.world.layout, ['EH', '..']);
  assert.deepEqual(c[2].config.agent.start, [1, 0]);
  assert.equal(c[2].config.agent.max_age, 9);
  assert.equal(cfg.agent.start[0], 0); // the job's config is not changed
});

test('no config, no choices', () => assert.deepEqual(worldChoices(null), []));

const several = {
  worlds: [{ layout: ['HE'], topology: 'bounded', start: [0, 1] }, { layout: ['H..', '..E'], topology: 'torus', start: [1, 1] }],
  test_worlds: [{ layout: ['EH', '..'], topology: 'torus', start: [1, 0] }, { layout: ['E.H'], topology: 'torus', start: [0, 1] }],
  agent: { start: [0, 0], max_age: 9 },
  episodes: 3,
};
const lives = (n, episodes) => ({ lives: Array.from({ length: n * episodes }, (_, i) => ({ world: Math.floor(i / episodes), episode: i % episodes, age: 100 + i })) });

test('a deterministic agent is evaluated in the picked world alone, once', () => {
  const c = worldChoices(several);
  const how = evaluateChoice(several, c[3]); // test world 1
  assert.equal(how.worlds, undefined);
  assert.equal('worlds' in how.config || 'test_worlds' in how.config, false);
  assert.deepEqual(how.config.world.layout, ['E.H']);
  assert.deepEqual(how.config.agent.start, [0, 1]);
  assert.equal(how.config.episodes, 1);
  const one = { age: 7, steps: [] };
  assert.equal(how.pick(one), one);
});

test('a stochastic agent lives the whole list; the picked world\'s first episode is taken', () => {
  const cfg = { ...several, agent: { ...several.agent, slip_probability: 0.1 } };
  const c = worldChoices(cfg);
  const train = evaluateChoice(cfg, c[1]);
  assert.equal(train.worlds, undefined);
  assert.equal('test_worlds' in train.config, false);
  assert.deepEqual(train.config.worlds, cfg.worlds);
  assert.equal(train.config.episodes, 3);
  assert.equal(train.pick(lives(2, 3)).age, 103);
  const test = evaluateChoice({ ...cfg, agent: { start: 'random' } }, c[3]);
  assert.deepEqual(test.worlds, cfg.test_worlds);
  assert.equal(test.pick(lives(2, 3)).age, 103);
  assert.throws(() => test.pick(lives(1, 3)), /no life in world 1/);
});

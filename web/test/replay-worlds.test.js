import { test } from 'node:test';
import assert from 'node:assert/strict';
import { worldChoices } from '../src/replay-worlds.js';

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

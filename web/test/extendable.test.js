// node --test: which finished jobs the page offers to extend (web/src/progress.js extendable),
// the daemon's rule (docs/api.md, POST /api/v1/jobs/{id}/extend).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { extendable } from '../src/progress.js';

const job = (status, runs, mode = 'run') => ({ status, config: { stop_when_solved: mode, ga: { max_generations: 40 } }, runs });
const run = (status, generation, solved = false) => ({ status, generation, solved });

test('a run that stopped at its limit unsolved, or was cancelled, goes on', () => {
  assert.equal(extendable(job('completed', [run('completed', 40)])), true);
  assert.equal(extendable(job('completed', [run('completed', 12, true), run('completed', 40)])), true);
  assert.equal(extendable(job('cancelled', [run('cancelled', 7), run('completed', 12, true)])), true);
});

test('not a job still going, a failed one, or one whose runs all solved', () => {
  assert.equal(extendable(job('running', [run('running', 3)])), false);
  assert.equal(extendable(job('queued', [run('queued', 0)])), false);
  assert.equal(extendable(job('failed', [run('failed', 3), run('completed', 40)])), false);
  assert.equal(extendable(job('completed', [run('completed', 12, true), run('completed', 40, true)])), false);
  assert.equal(extendable(null), false);
});

test('solved runs go on with stop_when_solved "never"; a lockstep job only whole', () => {
  assert.equal(extendable(job('completed', [run('completed', 40, true)], 'never')), true);
  assert.equal(extendable(job('completed', [run('completed', 40), run('completed', 40)], 'job')), true);
  assert.equal(extendable(job('completed', [run('completed', 40), run('completed', 12, true)], 'job')), false);
});

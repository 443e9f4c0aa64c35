// node --test: the study page's pure parts (web/src/study-view.js): runs.csv with and without
// test-world columns, and the per-arm test-world rows (issue 16).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseRunsCsv, testWorldRows } from '../src/study-view.js';

test('runs.csv: numbers, solved as a boolean, an empty test cell as null', () => {
  const text = 'arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms,test_mean,test_survived\r\n'
    + 'held-out,0,0,3,1,12,40,31.5,9000,12.5,27.25,0.5\r\n'
    + 'plain,1,0,6,0,60,22,10,8000,40,,\r\n';
  assert.deepEqual(parseRunsCsv(text), [
    { arm: 'held-out', job: 0, run: 0, seed: 3, solved: true, generations: 12, best: 40, mean: 31.5, agent_steps: 9000, wall_ms: 12.5, test_mean: 27.25, test_survived: 0.5 },
    { arm: 'plain', job: 1, run: 0, seed: 6, solved: false, generations: 60, best: 22, mean: 10, agent_steps: 8000, wall_ms: 40, test_mean: null, test_survived: null },
  ]);
  const plain = parseRunsCsv('arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms\r\na,0,1,2,0,5,9,3,10,1\r\n');
  assert.equal(plain.length, 1);
  assert.equal('test_mean' in plain[0], false);
});

test('test-world rows: only the arms with test worlds; none at all without', () => {
  const arm = (name, t) => ({ arm: name, finished: 3, test: t });
  const result = {
    arms: [
      arm('held-out', { lives: 4, runs: 3, mean_age: { min: 12, median: 27.25, max: 40 }, survived: { min: 0, median: 0.25, max: 1 }, all_survived: 1 }),
      arm('plain', null),
      arm('waiting', { lives: 4, runs: 0, mean_age: null, survived: null, all_survived: 0 }),
    ],
  };
  assert.deepEqual(testWorldRows(result), [
    { arm: 'held-out', runs: '3 of 3 finished', lives: 4, meanAge: '12 / 27.25 / 40', survived: '0.0% / 25.0% / 100.0%', allSurvived: '1 of 3' },
    { arm: 'waiting', runs: '0 of 3 finished', lives: 4, meanAge: '–', survived: '–', allSurvived: '0 of 0' },
  ]);
  assert.equal(testWorldRows({ arms: [arm('plain', null)] }), null);
});

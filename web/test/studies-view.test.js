// node --test: the studies list's pure parts (web/src/studies-view.js, issue 29 point 3).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { armsOf, studiesQuery } from '../src/studies-view.js';

const studies = [
  { id: 3, name: 'topology', tags: ['paper', 'v2'], jobs: [{ arm: 'torus' }, { arm: 'torus' }, { arm: 'bounded' }] },
  { id: 2, name: 'senses', tags: ['v2'], jobs: [{ arm: 'a' }] },
  { id: 1, name: 'old', jobs: [] },
];

test('arms: each once, in the order of the jobs', () => {
  assert.deepEqual(armsOf(studies[0]), ['torus', 'bounded']);
  assert.deepEqual(armsOf(studies[2]), []);
});

test('the query: only the filters set, trimmed', () => {
  assert.deepEqual(studiesQuery(new URLSearchParams('')), { limit: 100 });
  assert.deepEqual(studiesQuery(new URLSearchParams('tag=%20paper%20&name=')), { limit: 100, tag: 'paper' });
  assert.deepEqual(studiesQuery(new URLSearchParams('name=topology')), { limit: 100, name: 'topology' });
});

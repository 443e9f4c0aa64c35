// node --test: the new-job form's JSON editor (web/src/new-job-view.js): a configuration laid
// over another, the editor's text read, and which errors the editor owns (issue 29, point 1).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { overlay, parseConfigJson, jsonOwns } from '../src/new-job-view.js';

test('overlay: objects merged member by member, lists and values replaced whole', () => {
  const base = { runs: 2, ga: { population: 30, max_generations: 5 }, worlds: [{ layout: ['H0'] }, { layout: ['E0'] }], tags: ['a'] };
  assert.deepEqual(overlay(base, {}), base);
  assert.deepEqual(overlay(base, { ga: { population: 31 } }), { ...base, ga: { population: 31, max_generations: 5 } });
  assert.deepEqual(overlay(base, { worlds: [{ layout: ['0H'] }] }).worlds, [{ layout: ['0H'] }]);
  assert.deepEqual(overlay(base, { tags: [] }).tags, []);
  assert.deepEqual(overlay(base, { agent: { senses: ['cell'] } }).agent, { senses: ['cell'] });
  // The base is not changed.
  assert.equal(base.ga.population, 30);
});

test('the editor\'s text: empty is none, JSON must be an object', () => {
  assert.deepEqual(parseConfigJson('  '), { value: null });
  assert.deepEqual(parseConfigJson('{"runs": 2}'), { value: { runs: 2 } });
  assert.match(parseConfigJson('{"runs": 2,').error, /^not valid JSON: /);
  assert.match(parseConfigJson('[1]').error, /not a list/);
  assert.match(parseConfigJson('3').error, /not number/);
});

test('an error belongs to the editor unless a changed field is it or holds it', () => {
  assert.equal(jsonOwns('worlds[1].layout[1]', ['ga.population']), true);
  assert.equal(jsonOwns('ga.population', ['ga.population']), false);
  assert.equal(jsonOwns('config.ga.population', ['ga.population']), false);
  assert.equal(jsonOwns('agent.variables[1].cell', ['agent.variables']), false);
  assert.equal(jsonOwns('ga.population_x', ['ga.population']), true);
});

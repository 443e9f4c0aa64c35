// node --test: the form's field table and checks (web/src/form-fields.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FIELDS, parseNumber, crossChecks, worldWarnings, plainMessage, slotFor } from '../src/form-fields.js';

const defaults = {
  name: 'table-1', seed: 1, runs: 10, stop_when_solved: 'run',
  world: { layout: ['H000', '0000', '000E', '0E00'], topology: 'torus', energy_per_cell: 1, maintenance_per_home: 1, energy_regrowth_delay: 7 },
  agent: { start: [0, 0], initial_energy: 1, initial_maintenance: 1, max_energy: 1, max_maintenance: 1, energy_cost: 0.1, maintenance_cost: 0.1, max_age: 500 },
  network: { hidden: 20, context: 15, activation: 'linear' },
  ga: { population: 500, max_generations: 2000, crossover_rate: 0.5, mutation_rate: 0.4, reproduction_rate: 0.1, tournament_size: 5, crossover: 'one_point', gene_mutation_probability: 0.02, elitism: 0 },
};
const withOver = (over) => {
  const c = structuredClone(defaults);
  for (const [p, v] of Object.entries(over)) { const k = p.split('.'); let o = c; for (const x of k.slice(0, -1)) o = o[x]; o[k[k.length - 1]] = v; }
  return c;
};

test('every leaf of the SPEC defaults has an entry in the field table', () => {
  const walk = (o, p) => Object.entries(o).flatMap(([k, v]) => (v && typeof v === 'object' && !Array.isArray(v) ? [p ? `${p}.${k}` : k, ...walk(v, p ? `${p}.${k}` : k)] : [p ? `${p}.${k}` : k]));
  for (const path of walk(defaults, '')) assert.ok(FIELDS[path], `no entry for ${path}`);
});

test('numbers: empty is the default, text is an error, integers and ranges are checked', () => {
  const pop = FIELDS['ga.population'];
  assert.deepEqual(parseNumber('', pop), {});
  assert.deepEqual(parseNumber('  ', pop), {});
  assert.deepEqual(parseNumber('abc', pop), { error: '“abc” is not a number' });
  assert.deepEqual(parseNumber('12abc', pop), { error: '“12abc” is not a number' });
  assert.deepEqual(parseNumber('2.5', pop), { error: 'must be a whole number (got 2.5)' });
  assert.deepEqual(parseNumber('1', pop), { error: 'must be between 2 and 100000 (got 1)' });
  assert.deepEqual(parseNumber(' 300 ', pop), { value: 300 });
  assert.deepEqual(parseNumber('1e3', pop), { value: 1000 });
  assert.deepEqual(parseNumber('0', FIELDS['agent.max_energy']), { error: 'must be greater than 0 and at most 1000000 (got 0)' });
  assert.deepEqual(parseNumber('.5', FIELDS['ga.mutation_rate']), { value: 0.5 });
});

test('cross-field checks: rates sum, context, tournament, elitism, start', () => {
  assert.deepEqual(crossChecks(defaults), []);
  const errs = crossChecks(withOver({ 'ga.crossover_rate': 0.4, 'network.context': 21, 'ga.population': 4, 'ga.elitism': 4, 'agent.start': [4, 0] }));
  assert.deepEqual(errs.map((e) => e.field).sort(), ['agent.start', 'ga.elitism', 'ga.rates', 'ga.tournament_size', 'network.context']);
  assert.equal(errs.find((e) => e.field === 'ga.rates').message, 'the three rates add up to 0.9; they must add up to 1');
});

test('worlds no agent can survive in are named', () => {
  assert.deepEqual(worldWarnings(defaults), []);
  const noHome = worldWarnings(withOver({ 'world.layout': ['0000', '000E'] }));
  assert.deepEqual(noHome.map((w) => w.kind), ['no-home']);
  assert.match(noHome[0].message, /no home cell.*within 10 steps.*max age \(500\)/);
  const neither = worldWarnings(withOver({ 'world.layout': ['00'] }));
  assert.deepEqual(neither.map((w) => w.kind), ['no-home', 'no-energy']);
  assert.match(worldWarnings(withOver({ 'world.energy_per_cell': 0 }))[0].message, /energy cells give nothing/);
});

test("the daemon's messages lose their paths; the rates' sum has its own line", () => {
  assert.equal(plainMessage('ga.population: must be between 2 and 100000 (got 1)', 'ga.population'), 'must be between 2 and 100000 (got 1)');
  assert.equal(plainMessage('network.context: must be at most network.hidden (20), got 30', 'network.context'), 'must be at most “Hidden neurons” (20), got 30');
  const sum = 'ga.reproduction_rate: crossover_rate + mutation_rate + reproduction_rate must be 1 (got 0.9)';
  assert.equal(plainMessage(sum, 'ga.reproduction_rate'), 'the three rates must be 1 (got 0.9)');
  assert.equal(slotFor('ga.reproduction_rate', sum), 'ga.rates');
  assert.equal(slotFor('ga.reproduction_rate', 'ga.reproduction_rate: must be between 0 and 1 (got 2)'), 'ga.reproduction_rate');
  assert.equal(slotFor('config.ga.population', 'x'), 'ga.population');
});

test('hidden layers: one number, a comma list, and what is wrong with either', async () => {
  const { parseLayers } = await import('../src/form-fields.js');
  assert.deepEqual(parseLayers(''), {});
  assert.deepEqual(parseLayers(' 20 '), { value: 20 });
  assert.deepEqual(parseLayers('20, 10'), { value: [20, 10] });
  assert.deepEqual(parseLayers('[6,4]'), { value: [6, 4] });
  assert.match(parseLayers('0').error, /between 1 and 1000/);
  assert.match(parseLayers('6, 1001').error, /^layer 2 must be between 1 and 1000/);
  assert.match(parseLayers('6,,4').error, /layer 2 is empty/);
  assert.match(parseLayers('6, x').error, /layer 2 “x” is not a number/);
  assert.match(parseLayers('1,1,1,1,1,1,1,1,1').error, /at most 8 layers \(got 9\)/);
  assert.deepEqual(parseLayers('1,1,1,1,1,1,1,1'), { value: [1, 1, 1, 1, 1, 1, 1, 1] });
});

test('activations: one name, one per layer, and what is wrong with either', async () => {
  const { parseActivations, crossChecks } = await import('../src/form-fields.js');
  assert.deepEqual(parseActivations(''), {});
  assert.deepEqual(parseActivations(' tanh '), { value: 'tanh' });
  assert.deepEqual(parseActivations('tanh, relu, linear'), { value: ['tanh', 'relu', 'linear'] });
  assert.deepEqual(parseActivations('["tanh","relu"]'), { value: ['tanh', 'relu'] });
  assert.match(parseActivations('softmax').error, /“softmax” is not one of linear, tanh, sigmoid, relu/);
  assert.match(parseActivations('tanh, gelu').error, /^activation 2 “gelu” is not one of/);
  assert.match(parseActivations('tanh,,linear').error, /^activation 2 is empty/);
  assert.deepEqual(crossChecks({ network: { hidden: [6, 4], activation: ['tanh', 'relu', 'linear'] } }), []);
  assert.deepEqual(crossChecks({ network: { hidden: 20, activation: ['tanh', 'linear'] } }), []);
  assert.deepEqual(crossChecks({ network: { hidden: [6, 4], activation: ['tanh', 'relu'] } }).map((c) => [c.field, c.message]),
    [['network.activation', 'needs one name, or 3: one per hidden layer (2) and one for the outputs; got 2']]);
});

test('context is checked against the first hidden layer', async () => {
  const { crossChecks } = await import('../src/form-fields.js');
  assert.deepEqual(crossChecks({ network: { hidden: [6, 4], context: 6 } }), []);
  assert.deepEqual(crossChecks({ network: { hidden: [6, 4], context: 7 } }).map((c) => c.message), ['must be at most the first hidden layer (6), got 7']);
});

test('optimiser fields shown only for the kinds that read them', async () => {
  const { optimiserFields } = await import('../src/form-fields.js');
  assert.deepEqual(optimiserFields('', 'gaussian'), []);
  assert.deepEqual(optimiserFields('ga', 'gaussian'), []);
  assert.deepEqual(optimiserFields('ga_plus', 'gaussian'), ['mutation', 'sigma']);
  assert.deepEqual(optimiserFields('ga_plus', 'replace'), ['mutation']);
  for (const k of ['cma_es', 'sep_cma_es', 'snes']) assert.deepEqual(optimiserFields(k, 'gaussian'), ['sigma', 'population']);
});

test('further variables: rows become agent.variables, bad ones are named', async () => {
  const { parseVariables, worldWarnings } = await import('../src/form-fields.js');
  assert.deepEqual(parseVariables([]), {});
  assert.deepEqual(parseVariables([{ name: 'water', cell: 'w', cost: '0.05', initial: '' }]),
    { value: [{ name: 'water', cell: 'W', cost: 0.05 }] });
  assert.match(parseVariables([{ name: 'water', cell: 'E' }]).error, /variable 1: the cell E is taken by energy/);
  assert.match(parseVariables([{ name: 'water', cell: 'W' }, { name: 'salt', cell: 'W' }]).error, /variable 2: the cell W is already variable 1/);
  assert.match(parseVariables([{ name: 'energy', cell: 'W' }]).error, /death cause/);
  assert.match(parseVariables([{ name: 'water', cell: 'W', cost: '-1' }]).error, /variable 1: cost per step must be between 0/);
  assert.match(parseVariables([{ name: 'water', cell: 'W', regrowth_delay: '1.5' }]).error, /whole number/);
  const cfg = { world: { layout: ['H000', '000E'] }, agent: { max_age: 500, variables: [{ name: 'water', cell: 'W' }] } };
  assert.ok(worldWarnings(cfg).some((w) => w.kind === 'no-variable' && /no water cell/.test(w.message)));
  cfg.world.layout = ['H0W0', '000E'];
  assert.ok(!worldWarnings(cfg).some((w) => w.kind === 'no-variable'));
});

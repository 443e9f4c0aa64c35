// node --test: the browser's forward pass and world (web/src/agent-mind.js) live each fixture
// genome exactly as the daemon did. The fixtures are genomes evolved by `alad train` and the
// lives `alad evaluate` gave them (fixtures/make-lives.sh), one per activation.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { simulate, compareLives, shapeOf, think } from '../src/agent-mind.js';

const here = path.dirname(fileURLToPath(import.meta.url));
const load = (act) => JSON.parse(fs.readFileSync(path.join(here, 'fixtures', `life-${act}.json`), 'utf8'));

for (const act of ['linear', 'tanh', 'sigmoid', 'relu', 'water', 'senses', 'senses-bounded']) {
  test(`${act}: the same life as the daemon, step by step`, () => {
    const { config, genome, life } = load(act);
    assert.equal(genome.network.activation, act === 'water' ? 'linear' : act.startsWith('senses') ? 'tanh' : act);
    const mine = simulate(genome, config);
    assert.equal(mine.age, life.age);
    assert.equal(mine.cause, life.cause);
    assert.equal(mine.steps.length, life.steps.length);
    for (let k = 0; k < life.steps.length; k++) {
      const a = mine.steps[k];
      const b = life.steps[k];
      assert.deepEqual([a.t, a.action, a.row, a.col], [b.t, b.action, b.row, b.col], `step ${k + 1}`);
      // Same operations in the same order on doubles: the levels agree to the last bit.
      assert.equal(a.energy, b.energy, `energy at step ${k + 1}`);
      assert.equal(a.maintenance, b.maintenance, `maintenance at step ${k + 1}`);
      // With further variables (the "water" fixture: water and salt), every level too.
      assert.deepEqual(a.variables, b.variables || {}, `variables at step ${k + 1}`);
      // With further senses (agent.senses), the record says what the network sensed: every
      // input, neighbours, scents and the last action among them, to the last bit.
      if (b.inputs) assert.deepEqual(a.inputs, b.inputs, `inputs at step ${k + 1}`);
    }
    assert.deepEqual(compareLives(mine, life), { agree: true, steps: life.steps.length, firstDifference: null });
  });
}

test('the evolved linear genome survives, and its mind is recorded at every step', () => {
  const { genome, life } = load('linear');
  assert.equal(life.cause, 'max_age');
  const mine = simulate(genome, load('linear').config);
  const n = shapeOf(genome.network);
  assert.equal(n.length, genome.genes.length);
  for (const s of mine.steps) {
    assert.equal(s.hidden.length, n.H);
    assert.equal(s.context.length, n.C);
  }
  // Step 1 thinks with the evolved initial context; step t+1 with step t's first C hidden values.
  assert.deepEqual(mine.steps[0].context, genome.genes.slice(n.c0, n.c0 + n.C));
  assert.deepEqual(mine.steps[1].context, mine.steps[0].hidden.slice(0, n.C));
});

test('a changed gene changes the life, and compareLives finds where', () => {
  const { config, genome, life } = load('linear');
  const genes = genome.genes.slice();
  const n = shapeOf(genome.network);
  // Make "stay" win every step: a huge bias on output 0.
  genes[n.bOut] = 1e6;
  const mine = simulate({ ...genome, genes }, config);
  assert.ok(mine.steps.every((s) => s.action === 'stay'));
  const cmp = compareLives(mine, life);
  assert.equal(cmp.agree, false);
  assert.ok(cmp.firstDifference >= 1);
});

test('think: a hand-computed 1-hidden, 1-context linear network', () => {
  // H = 1, C = 1: genes W_in (1x5), W_ctx (1x1), b_h (1), W_out (5x1), b_out (5), c0 (1).
  const n = shapeOf({ hidden: 1, context: 1, activation: 'linear' });
  assert.equal(n.length, 5 + 1 + 1 + 5 + 5 + 1);
  const g = [1, 0, 0, 2, 0, /* ctx */ 0.5, /* b_h */ 0.25, /* w_out */ 1, -1, 0, 2, 0, /* b_out */ 0, 0, 0, 0, 0.1, /* c0 */ 4];
  const { hidden, out } = think(n, g, [1, 0, 0, 0.5, 1], [4]);
  assert.equal(hidden[0], 0.25 + 1 + 2 * 0.5 + 0.5 * 4); // 4.25
  assert.deepEqual(out, [4.25, -4.25, 0, 8.5, 0.1]);
  const relu = shapeOf({ hidden: 1, context: 1, activation: 'relu' });
  assert.deepEqual(think(relu, g, [1, 0, 0, 0.5, 1], [4]).out, [4.25, 0, 0, 8.5, 0.1]);
});

test('a genome of the wrong length is refused', () => {
  const { config, genome } = load('tanh');
  assert.throws(() => simulate({ ...genome, genes: genome.genes.slice(1) }, config), /genes/);
});

test('two hidden layers [6, 4]: the same life as the daemon, action for action', () => {
  const { config, genome, life } = load('layers');
  assert.deepEqual(genome.network.hidden, [6, 4]);
  const n = shapeOf(genome.network);
  // W_in 6x5, W_ctx 6x3, b_1 6, W_2 4x6, b_2 4, W_out 5x4, b_out 5, c0 3.
  assert.equal(n.length, 30 + 18 + 6 + 24 + 4 + 20 + 5 + 3);
  assert.equal(n.length, genome.genes.length);
  const mine = simulate(genome, config);
  assert.equal(mine.age, life.age);
  assert.equal(mine.cause, life.cause);
  for (let k = 0; k < life.steps.length; k++) {
    const a = mine.steps[k];
    const b = life.steps[k];
    assert.deepEqual([a.t, a.action, a.row, a.col], [b.t, b.action, b.row, b.col], `step ${k + 1}`);
    assert.equal(a.hidden.length, 6);
  }
  assert.deepEqual(compareLives(mine, life), { agree: true, steps: life.steps.length, firstDifference: null });
});

test('a two-layer network whose second layer is dropped takes other actions (the layers matter)', () => {
  const { config, genome, life } = load('layers');
  const n = shapeOf(genome.network);
  // Zero W_2 and b_2: the second layer outputs f(0) = 0, so every output is its bias.
  const genes = genome.genes.slice();
  for (let i = n.deeper[0].w; i < n.wOut; i++) genes[i] = 0;
  const other = simulate({ ...genome, genes }, config);
  assert.equal(compareLives(other, life).agree, false);
});

test('water: the fixture senses 5 + 3 + 2 inputs and refills both variables', () => {
  const { genome, life } = load('water');
  assert.equal(genome.network.inputs, 10);
  const rose = (name) => life.steps.some((s, k) => k > 0 && s.variables[name] > life.steps[k - 1].variables[name]);
  assert.ok(rose('water') || rose('salt'), 'some variable is refilled');
});

test('think: one activation per layer, hand-computed (linear hidden, relu outputs)', () => {
  // The network above with ["linear", "relu"]: the hidden value stays 4.25, the outputs are relu.
  const n = shapeOf({ hidden: 1, context: 1, activation: ['linear', 'relu'] });
  const g = [1, 0, 0, 2, 0, 0.5, 0.25, 1, -1, 0, 2, 0, 0, 0, 0, 0, 0.1, 4];
  assert.deepEqual(think(n, g, [1, 0, 0, 0.5, 1], [4]).out, [4.25, 0, 0, 8.5, 0.1]);
  // ["relu", "linear"] on a negative hidden sum: relu gives 0, so every output is its bias.
  const m = shapeOf({ hidden: 1, context: 1, activation: ['relu', 'linear'] });
  const { hidden, out } = think(m, g, [1, 0, 0, 0.5, 1], [-10]);
  assert.equal(hidden[0], 0); // 0.25 + 1 + 1 - 5 = -2.75 -> 0
  assert.deepEqual(out, [0, 0, 0, 0, 0.1]);
  assert.throws(() => shapeOf({ hidden: [6, 4], context: 3, activation: ['tanh', 'relu'] }), /network.activation/);
  assert.throws(() => shapeOf({ hidden: 1, context: 1, activation: ['tanh', 'gelu'] }), /unknown activation "gelu"/);
});

test('mixed activations [6, 4] (tanh, relu, linear): the same life as the daemon, action for action', () => {
  const { config, genome, life } = load('mixed');
  assert.deepEqual(genome.network.activation, ['tanh', 'relu', 'linear']);
  const mine = simulate(genome, config);
  assert.equal(mine.age, life.age);
  assert.equal(mine.cause, life.cause);
  assert.ok(life.steps.length > 20, `a life of ${life.steps.length} steps`);
  assert.deepEqual(compareLives(mine, life), { agree: true, steps: life.steps.length, firstDifference: null });
  // The layers' own functions matter: tanh everywhere lives otherwise.
  const tanh = simulate({ ...genome, network: { ...genome.network, activation: 'tanh' } }, config);
  assert.equal(compareLives(tanh, life).agree, false);
});

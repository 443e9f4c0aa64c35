// The agent's mind in the browser: the Elman network of a genome (SPEC sections 3 and 4) and a
// whole life in its world (sections 1 and 2), step by step, keeping the hidden and context
// activations of every step. The life record the daemon serves carries no activations, so the
// replay recomputes them here; the unit test (web/test/agent-mind.test.js) and the e2e test
// check that this reproduces the daemon's lives action for action.
//
// The arithmetic follows the core's reference evaluator exactly (doubles; the hidden sum is
// the bias, then the inputs, then the context, in index order; the output sum is the bias, then
// the hidden values), so the same genome takes the same actions. An agent with further senses
// (agent.senses: neighbours, smell, drive, last_action; core/include/ala/agent/senses.hpp) senses them after
// the variables, in that order, as the core does. Pure functions, no DOM.
import { worldOf, CELL } from './replay-model.js';

export const ACTIONS = ['stay', 'north', 'east', 'south', 'west'];
const INPUTS = 5;
const OUTPUTS = 5;
const EMPTY_LEVEL = 1e-9; // SPEC section 2, step 9

const ACTIVATIONS = {
  linear: (v) => v,
  tanh: (v) => Math.tanh(v),
  sigmoid: (v) => 1 / (1 + Math.exp(-v)),
  relu: (v) => (v > 0 ? v : 0),
};

/**
 * The network's sizes and gene offsets, from a genome file's `network` (an integer `hidden`, or
 * a list of layer sizes: docs/brains.md). The genes are W_in (H1 x I) | W_ctx (H1 x C) | b_1 |
 * W_2 (H2 x H1) | b_2 | ... | W_out (O x Hn) | b_out | c0; with one layer, section 4's order.
 * H is the first layer (the one the context copies), `deeper` the layers after it.
 */
export function shapeOf(network) {
  const sizes = Array.isArray(network.hidden) ? network.hidden : [network.hidden];
  const C = network.context;
  const I = network.inputs ?? INPUTS;
  const O = network.outputs ?? OUTPUTS;
  const H = sizes[0];
  if (!sizes.length || sizes.length > 8 || !sizes.every((x) => Number.isInteger(x) && x >= 1) || !Number.isInteger(C) || C < 0 || C > H) throw new Error(`unsupported network ${JSON.stringify(network)}`);
  // One activation for every layer, or one per hidden layer and then the output layer.
  const act = network.activation || 'linear';
  const names = Array.isArray(act) ? act : new Array(sizes.length + 1).fill(act);
  if (names.length !== sizes.length + 1) throw new Error(`network.activation: ${names.length} names for ${sizes.length} hidden layers and the outputs`);
  const fs = names.map((name) => {
    if (!ACTIVATIONS[name]) throw new Error(`unknown activation "${name}"`);
    return ACTIVATIONS[name];
  });
  const f = fs[0];
  const wIn = 0;
  const wCtx = wIn + H * I;
  const bH = wCtx + H * C;
  let p = bH + H;
  const deeper = [];
  for (let k = 1; k < sizes.length; k++) {
    deeper.push({ n: sizes[k], prev: sizes[k - 1], w: p, b: p + sizes[k] * sizes[k - 1] });
    p += sizes[k] * sizes[k - 1] + sizes[k];
  }
  const last = sizes[sizes.length - 1];
  const wOut = p;
  const bOut = wOut + O * last;
  const c0 = bOut + O;
  const activation = Array.isArray(act) ? act.join(', ') : act;
  return { I, H, C, O, f, fs, activation, sizes, deeper, last, wIn, wCtx, bH, wOut, bOut, c0, length: c0 + C };
}

// The activation of hidden layer k (0-based), or of the outputs for k = the number of layers.
const fOf = (n, k) => (n.fs ? n.fs[k] : n.f);

/**
 * One step of thought: the first hidden layer (`hidden`), every layer (`layers`) and the
 * outputs for inputs x and context c. Each sum is the bias, then its inputs in index order
 * (then, in layer 1, the context), as both evaluators of the core add them.
 */
export function think(n, g, x, c) {
  const hidden = new Array(n.H);
  const f1 = fOf(n, 0);
  for (let i = 0; i < n.H; i++) {
    let s = g[n.bH + i];
    for (let j = 0; j < n.I; j++) s += g[n.wIn + i * n.I + j] * x[j];
    for (let k = 0; k < n.C; k++) s += g[n.wCtx + i * n.C + k] * c[k];
    hidden[i] = f1(s);
  }
  const layers = [hidden];
  let cur = hidden;
  for (const L of n.deeper || []) {
    const f = fOf(n, layers.length);
    const next = new Array(L.n);
    for (let i = 0; i < L.n; i++) {
      let s = g[L.b + i];
      for (let j = 0; j < L.prev; j++) s += g[L.w + i * L.prev + j] * cur[j];
      next[i] = f(s);
    }
    layers.push(next);
    cur = next;
  }
  const last = n.last ?? n.H;
  const out = new Array(n.O);
  const fOut = fOf(n, layers.length);
  for (let k = 0; k < n.O; k++) {
    let s = g[n.bOut + k];
    for (let i = 0; i < last; i++) s += g[n.wOut + k * last + i] * cur[i];
    out[k] = fOut(s);
  }
  return { hidden, layers, out };
}

/**
 * Lives the genome (a genome file, SPEC section 10) in the world of `config` (section 9, with
 * defaults): {age, cause, steps: [{t, action, row, col, energy, maintenance, inputs, context,
 * hidden, outputs}]}, where `context` is the context the step's thought used (c0 at step 1)
 * and `hidden` is that thought's hidden layer (the next step's context is its first C values).
 */
export function simulate(genome, config) {
  const n = shapeOf(genome.network || {});
  const g = genome.genes;
  if (!Array.isArray(g) || g.length !== n.length) throw new Error(`the genome has ${g && g.length} genes, its network needs ${n.length}`);
  const world = worldOf(config);
  const w = (config && config.world) || {};
  const a = (config && config.agent) || {};
  const topology = w.topology || 'torus';
  const energyGain = Number.isFinite(w.energy_per_cell) ? w.energy_per_cell : 1;
  const homeGain = Number.isFinite(w.maintenance_per_home) ? w.maintenance_per_home : 1;
  const energyCost = Number.isFinite(a.energy_cost) ? a.energy_cost : 0.1;
  const maintCost = Number.isFinite(a.maintenance_cost) ? a.maintenance_cost : 0.1;
  const maxAge = Number.isFinite(a.max_age) ? a.max_age : 500;

  let [row, col] = world.start;
  let energy = world.initialEnergy;
  let maintenance = world.initialMaintenance;
  let context = g.slice(n.c0, n.c0 + n.C);
  const emptyFor = new Map(); // "r,c" -> steps left until full
  const kindAt = (r, c) => world.layout[r][c];
  // Further variables (docs/bodies.md): their levels, sensed after the paper's five inputs.
  const vars = world.variables;
  const level = vars.map((v) => v.initial);
  // Further senses (agent.senses, core/include/ala/agent/senses.hpp), after the variables' inputs.
  const senses = new Set(Array.isArray(a.senses) ? a.senses : []);
  const wantInputs = INPUTS + vars.reduce((k, v) => k + (v.delay > 0 ? 3 : 2), 0) +
    (senses.has('neighbours') ? 12 : 0) + (senses.has('smell') ? 15 : 0) + (senses.has('drive') ? 5 : 0) +
    (senses.has('last_action') ? 5 : 0);
  if (n.I !== wantInputs) throw new Error(`the genome has ${n.I} inputs, the job's agent senses ${wantInputs}`);
  const steps = [];
  let age = 0;
  let lastAction = null;
  // The cell a move that way reaches: across the edge on a torus, else a wall keeps the agent.
  const DELTA = { north: [-1, 0], east: [0, 1], south: [1, 0], west: [0, -1] };
  const toward = (r0, c0, way) => {
    let r = r0 + DELTA[way][0];
    let c = c0 + DELTA[way][1];
    if (topology === 'torus') return [(r + world.rows) % world.rows, (c + world.cols) % world.cols];
    return r < 0 || r >= world.rows || c < 0 || c >= world.cols ? [r0, c0] : [r, c];
  };
  const isFull = (r, c) => kindAt(r, c) === CELL.ENERGY && !(emptyFor.get(`${r},${c}`) > 0);
  // The distance to the nearest cell that `want` accepts (-1: none), and its scent:
  // 1 - d / (rows + cols), 0 without one.
  const nearestAt = (r0, c0, want) => {
    let best = -1;
    for (let r = 0; r < world.rows; r++) {
      for (let c = 0; c < world.cols; c++) {
        if (!want(r, c)) continue;
        let dr = Math.abs(r - r0);
        let dc = Math.abs(c - c0);
        if (topology === 'torus') { dr = Math.min(dr, world.rows - dr); dc = Math.min(dc, world.cols - dc); }
        if (best < 0 || dr + dc < best) best = dr + dc;
      }
    }
    return best;
  };
  const scentAt = (r0, c0, want) => {
    const d = nearestAt(r0, c0, want);
    return d < 0 ? 0 : 1 - d / (world.rows + world.cols);
  };
  const WAYS = ['north', 'east', 'south', 'west'];
  for (;;) {
    // 1. Sense.
    const here = kindAt(row, col);
    const key = `${row},${col}`;
    const full = here === CELL.ENERGY && !(emptyFor.get(key) > 0);
    const x = [here === CELL.HOME ? 1 : 0, here === CELL.ENERGY ? 1 : 0, full ? 1 : 0, energy, maintenance];
    const hereVar = vars.findIndex((v) => v.cell === here);
    const fullVar = hereVar >= 0 && !(emptyFor.get(key) > 0);
    vars.forEach((v, i) => {
      x.push(hereVar === i ? 1 : 0);
      if (v.delay > 0) x.push(hereVar === i && fullVar ? 1 : 0);
      x.push(level[i]);
    });
    if (senses.has('neighbours')) {
      for (const way of WAYS) {
        const [r, c] = toward(row, col, way);
        x.push(kindAt(r, c) === CELL.HOME ? 1 : 0, kindAt(r, c) === CELL.ENERGY ? 1 : 0, isFull(r, c) ? 1 : 0);
      }
    }
    if (senses.has('smell')) {
      const places = [[row, col], ...WAYS.map((way) => toward(row, col, way))];
      for (const want of [isFull, (r, c) => kindAt(r, c) === CELL.ENERGY, (r, c) => kindAt(r, c) === CELL.HOME]) {
        for (const [r, c] of places) x.push(scentAt(r, c, want));
      }
    }
    if (senses.has('drive')) {
      // What the agent needs most: its lowest level as a share of its maximum, ties to energy,
      // then maintenance, then the variables in order (the core's driving_level).
      let which = 0;
      let low = energy / world.maxEnergy;
      if (maintenance / world.maxMaintenance < low) { which = 1; low = maintenance / world.maxMaintenance; }
      vars.forEach((v, i) => { if (level[i] / v.max < low) { which = 2 + i; low = level[i] / v.max; } });
      const needed = which === 0 ? (r, c) => kindAt(r, c) === CELL.ENERGY
        : which === 1 ? (r, c) => kindAt(r, c) === CELL.HOME
          : (r, c) => kindAt(r, c) === vars[which - 2].cell;
      // 1 for each of the five places nearest (among them) to a needed cell; all 0 without one.
      const d = [[row, col], ...WAYS.map((way) => toward(row, col, way))].map(([r, c]) => nearestAt(r, c, needed));
      const least = Math.min(...d.filter((x0) => x0 >= 0));
      for (const x0 of d) x.push(x0 >= 0 && x0 === least ? 1 : 0);
    }
    if (senses.has('last_action')) for (const act of ACTIONS) x.push(act === lastAction ? 1 : 0);
    // 2. Think.
    const used = context;
    const { hidden, layers, out } = think(n, g, x, context);
    if (!layers.every((l) => l.every(Number.isFinite)) || !out.every(Number.isFinite)) return { age, cause: 'brain', steps };
    // 3. Act: the largest output, ties to the lowest index.
    let best = 0;
    for (let k = 1; k < n.O; k++) if (out[k] > out[best]) best = k;
    const action = ACTIONS[best];
    lastAction = action;
    context = hidden.slice(0, n.C);
    // 4. Move.
    let r = row;
    let c = col;
    if (action === 'north') r--;
    else if (action === 'south') r++;
    else if (action === 'east') c++;
    else if (action === 'west') c--;
    if (topology === 'torus') {
      r = (r + world.rows) % world.rows;
      c = (c + world.cols) % world.cols;
    } else if (r < 0 || r >= world.rows || c < 0 || c >= world.cols) {
      r = row;
      c = col;
    }
    row = r;
    col = c;
    // 5. Pay.
    energy -= energyCost;
    maintenance -= maintCost;
    vars.forEach((v, i) => { level[i] -= v.cost; });
    // 6. Refill on a stay (the cell is the one sensed: a stay does not move).
    let emptied = null;
    if (action === 'stay') {
      if (here === CELL.HOME) maintenance = Math.min(world.maxMaintenance, maintenance + homeGain);
      if (full) {
        energy = Math.min(world.maxEnergy, energy + energyGain);
        emptyFor.set(key, world.delay);
        emptied = key;
      }
      if (fullVar) {
        const v = vars[hereVar];
        level[hereVar] = Math.min(v.max, level[hereVar] + v.refill);
        emptyFor.set(key, v.delay);
        emptied = key;
      }
    }
    // 7. Timers of the cells emptied before this step advance.
    for (const [k2, left] of emptyFor) if (k2 !== emptied && left > 0) emptyFor.set(k2, left - 1);
    // 8. Age.
    age++;
    const variables = Object.fromEntries(vars.map((v, i) => [v.name, level[i]]));
    steps.push({ t: age, action, row, col, energy, maintenance, variables, inputs: x, context: used, hidden, outputs: out });
    // 9. Death: energy, maintenance, then the variables in order.
    if (energy <= EMPTY_LEVEL) return { age, cause: 'energy', steps };
    if (maintenance <= EMPTY_LEVEL) return { age, cause: 'maintenance', steps };
    const dry = level.findIndex((l) => l <= EMPTY_LEVEL);
    if (dry >= 0) return { age, cause: vars[dry].name, steps };
    if (age === maxAge) return { age, cause: 'max_age', steps };
  }
}

/**
 * Compares a simulated life with the daemon's life record: {agree, steps, firstDifference}.
 * They agree when the age, the cause and every step's action and position are the same.
 */
export function compareLives(mine, theirs) {
  const a = mine.steps;
  const b = (theirs && theirs.steps) || [];
  const n = Math.min(a.length, b.length);
  for (let k = 0; k < n; k++) {
    if (a[k].action !== b[k].action || a[k].row !== b[k].row || a[k].col !== b[k].col) {
      return { agree: false, steps: n, firstDifference: k + 1 };
    }
  }
  const agree = mine.age === theirs.age && mine.cause === theirs.cause && a.length === b.length;
  return { agree, steps: n, firstDifference: agree ? null : n + 1 };
}

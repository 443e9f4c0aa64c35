// The fields of the new-job form, as a table: one entry per configuration leaf (SPEC section
// 9), in the order the form shows them, with the label, a hint, the kind of input and the
// range the daemon accepts (core/src/config/config.cpp), so the page can say what is wrong with every
// field at once, before the daemon says it about the first one. A new setting is one entry
// here; a leaf of GET /api/v1/defaults that has no entry still gets an input (its kind guessed
// from its default) and is checked by the daemon only.
//
// Pure: no DOM. Tested in web/test/form-fields.test.js.

const LEVEL = 1e6; // kMaxLevel in core/src/config/config.cpp

// kind: 'text' | 'int' | 'number' | 'choice' | 'layout' | 'start' | 'section' | 'rates' | 'layers'
//       | 'activations'
export const FIELDS = {
  name: { label: 'Name', kind: 'text', maxLength: 200 },
  seed: { label: 'Seed', kind: 'int', min: 0, max: 2 ** 53 - 1, hint: 'run i is seeded from this and i' },
  runs: { label: 'Runs', kind: 'int', min: 1, max: 100, hint: 'independent runs' },
  stop_when_solved: { label: 'Stop when solved', kind: 'choice', choices: ['run', 'job', 'never'], hint: '“run”: each run on its own; “job”: the first solved run stops all; “never”: every run lives all its generations' },
  world: { label: 'World', kind: 'section' },
  'world.layout': { label: 'Layout', kind: 'layout', hint: 'click a cell: empty → home → energy' },
  'world.topology': { label: 'Topology', kind: 'choice', choices: ['torus', 'bounded'], hint: 'torus wraps around the edges' },
  'world.energy_per_cell': { label: 'Energy per cell', kind: 'number', min: 0, max: LEVEL },
  'world.maintenance_per_home': { label: 'Maintenance per home stay', kind: 'number', min: 0, max: LEVEL },
  'world.energy_regrowth_delay': { label: 'Energy regrowth delay', kind: 'int', min: 0, max: 1000000, hint: 'steps an energy cell stays empty' },
  agent: { label: 'Agent', kind: 'section' },
  'agent.start': { label: 'Start (row, col)', kind: 'start' },
  'agent.initial_energy': { label: 'Initial energy', kind: 'number', min: 0, max: LEVEL },
  'agent.initial_maintenance': { label: 'Initial maintenance', kind: 'number', min: 0, max: LEVEL },
  'agent.max_energy': { label: 'Max energy', kind: 'number', min: 0, max: LEVEL, openLow: true },
  'agent.max_maintenance': { label: 'Max maintenance', kind: 'number', min: 0, max: LEVEL, openLow: true },
  'agent.energy_cost': { label: 'Energy cost per step', kind: 'number', min: 0, max: LEVEL },
  'agent.maintenance_cost': { label: 'Maintenance cost per step', kind: 'number', min: 0, max: LEVEL },
  'agent.max_age': { label: 'Max age', kind: 'int', min: 1, max: 100000, hint: 'a life this long is solved' },
  // Not in the defaults (none for the paper's agent): its own editor, rows of VARIABLE_COLUMNS.
  'agent.variables': { label: 'Further variables', kind: 'variables', maxItems: 8, hint: 'beyond energy and maintenance, e.g. water from W cells (docs/bodies.md); each adds 2 inputs, 3 if its cells regrow' },
  // Not in the defaults (["cell"], the paper's agent): checkboxes, web/src/senses.js.
  'agent.senses': { label: 'Senses', kind: 'senses', hint: 'what the network senses beyond its own cell and levels (the paper’s five inputs, always on); each sense adds inputs after those of the variables' },
  network: { label: 'Network (Elman)', kind: 'section' },
  'network.hidden': { label: 'Hidden neurons', kind: 'layers', min: 1, max: 1000, maxLayers: 8, hint: 'one number, or layer sizes separated by commas (“20, 10”)' },
  'network.context': { label: 'Context neurons', kind: 'int', min: 0, max: 1000, hint: 'at most the (first) hidden layer' },
  'network.activation': { label: 'Activation', kind: 'activations', choices: ['linear', 'tanh', 'sigmoid', 'relu'], hint: 'linear, tanh, sigmoid or relu for every layer; or one per hidden layer, then the outputs (“tanh, relu, linear”)' },
  ga: { label: 'Genetic algorithm', kind: 'section' },
  'ga.population': { label: 'Population', kind: 'int', min: 2, max: 100000 },
  'ga.max_generations': { label: 'Max generations', kind: 'int', min: 1, max: 1000000 },
  'ga.crossover_rate': { label: 'Crossover rate', kind: 'number', min: 0, max: 1 },
  'ga.mutation_rate': { label: 'Mutation rate', kind: 'number', min: 0, max: 1 },
  'ga.reproduction_rate': { label: 'Reproduction rate', kind: 'number', min: 0, max: 1 },
  'ga.rates': { label: 'Crossover + mutation + reproduction', kind: 'rates', parts: ['ga.crossover_rate', 'ga.mutation_rate', 'ga.reproduction_rate'], hint: 'the three rates must add up to 1' },
  'ga.tournament_size': { label: 'Tournament size', kind: 'int', min: 1, max: 100000, hint: 'at most the population' },
  'ga.crossover': { label: 'Crossover', kind: 'choice', choices: ['one_point', 'two_point', 'uniform'] },
  'ga.gene_mutation_probability': { label: 'Gene mutation probability', kind: 'number', min: 0, max: 1 },
  'ga.elitism': { label: 'Elitism', kind: 'int', min: 0, max: 100000, hint: 'best genomes copied unchanged; less than the population' },
  // The optimiser (docs/api.md, docs/optimisers.md): not in the defaults; "ga" sends nothing.
  // `for` lists the kinds that read a field (the daemon refuses one the kind does not read).
  optimiser: { label: 'Optimiser', kind: 'section' },
  'optimiser.kind': { label: 'Optimiser', kind: 'choice', choices: ['ga', 'ga_plus', 'cma_es', 'sep_cma_es', 'snes'], hint: '“ga”: the paper’s genetic algorithm' },
  'optimiser.mutation': { label: 'Mutation', kind: 'choice', choices: ['gaussian', 'replace'], default: 'gaussian', for: ['ga_plus'] },
  'optimiser.sigma': { label: 'Sigma', kind: 'number', min: 0, max: LEVEL, openLow: true, default: 0.5, for: ['ga_plus', 'cma_es', 'sep_cma_es', 'snes'], hint: 'step size (ga_plus: with gaussian mutation)' },
  'optimiser.population': { label: 'Population (strategy)', kind: 'int', min: 4, max: 100000, default: '4 + floor(3 ln genes)', for: ['cma_es', 'sep_cma_es', 'snes'] },
};

/** The optimiser fields that the kind (and, for ga_plus, the mutation) reads. */
export function optimiserFields(kind, mutation) {
  if (!kind || kind === 'ga') return [];
  const out = [];
  for (const f of ['mutation', 'sigma', 'population']) {
    if (!FIELDS[`optimiser.${f}`].for.includes(kind)) continue;
    if (f === 'sigma' && kind === 'ga_plus' && mutation === 'replace') continue;
    out.push(f);
  }
  return out;
}

/**
 * Hidden layer sizes as typed: "20" -> {value: 20}, "20, 10" -> {value: [20, 10]}, "" -> {}
 * (the default), anything else {error}. One layer is sent as a number (the paper's form).
 */
export function parseLayers(text, spec = FIELDS['network.hidden']) {
  const s = String(text ?? '').trim();
  if (s === '') return {};
  const parts = s.replace(/^\[|\]$/g, '').split(',').map((x) => x.trim());
  if (parts.length > spec.maxLayers) return { error: `at most ${spec.maxLayers} layers (got ${parts.length})` };
  const sizes = [];
  for (const [i, p] of parts.entries()) {
    const r = parseNumber(p, { kind: 'int', min: spec.min, max: spec.max });
    if (p === '') return { error: `layer ${i + 1} is empty` };
    if (r.error) return { error: parts.length > 1 ? `layer ${i + 1} ${r.error}` : r.error };
    sizes.push(r.value);
  }
  return { value: sizes.length === 1 ? sizes[0] : sizes };
}

/**
 * Activations as typed: "tanh" -> {value: "tanh"} (every layer), "tanh, relu, linear" ->
 * {value: ["tanh", "relu", "linear"]} (per hidden layer, then the outputs: docs/brains.md),
 * "" -> {} (the default), an unknown name {error}. The list's length is a cross check.
 */
export function parseActivations(text, spec = FIELDS['network.activation']) {
  const s = String(text ?? '').trim();
  if (s === '') return {};
  const names = s.replace(/^\[|\]$/g, '').split(',').map((x) => x.trim().replace(/^"|"$/g, ''));
  for (const [i, name] of names.entries()) {
    if (!spec.choices.includes(name)) {
      const what = name === '' ? 'is empty' : `“${name}” is not one of ${spec.choices.join(', ')}`;
      return { error: names.length > 1 ? `activation ${i + 1} ${what}` : what };
    }
  }
  return { value: names.length === 1 ? names[0] : names };
}

export const fieldOf = (path) => FIELDS[path] || null;
export const labelOf = (path) => (FIELDS[path] && FIELDS[path].label) || path.split('.').pop().replace(/_/g, ' ');

/** The form's order: the table's, then anything else the defaults hold, as they come. */
export function rank(path) {
  const keys = Object.keys(FIELDS);
  const i = keys.indexOf(path);
  return i < 0 ? keys.length : i;
}

const NUMBER = /^[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?$/;

/**
 * Parses what the user typed in a numeric field: {value} or {error} in plain words, or {} for
 * an empty field (the default applies, and the placeholder says which).
 */
export function parseNumber(text, spec) {
  const s = String(text ?? '').trim();
  if (s === '') return {};
  if (!NUMBER.test(s)) return { error: `“${s}” is not a number` };
  const v = Number(s);
  if (!Number.isFinite(v)) return { error: `${s} is too large` };
  if (spec.kind === 'int' && !Number.isInteger(v)) return { error: `must be a whole number (got ${s})` };
  const lo = spec.min;
  const hi = spec.max;
  if (spec.openLow ? !(v > lo) || v > hi : v < lo || v > hi) {
    return { error: spec.openLow ? `must be greater than ${lo} and at most ${fmt(hi)} (got ${s})` : `must be between ${fmt(lo)} and ${fmt(hi)} (got ${s})` };
  }
  return { value: v };
}

const fmt = (v) => String(v);

// The columns of one further variable (core/src/agent/variable_config.cpp), with their ranges.
export const VARIABLE_COLUMNS = [
  { key: 'name', label: 'Name', kind: 'text', placeholder: 'water' },
  { key: 'cell', label: 'Cell', kind: 'letter', placeholder: 'W' },
  { key: 'initial', label: 'Initial', kind: 'number', min: 0, max: LEVEL, default: 1 },
  { key: 'max', label: 'Max', kind: 'number', min: 0, max: LEVEL, openLow: true, default: 1 },
  { key: 'cost', label: 'Cost per step', kind: 'number', min: 0, max: LEVEL, default: 0.1 },
  { key: 'refill', label: 'Refill', kind: 'number', min: 0, max: LEVEL, default: 1 },
  { key: 'regrowth_delay', label: 'Regrowth delay', kind: 'int', min: 0, max: 1000000, default: 0 },
];
const TAKEN_NAMES = ['energy', 'maintenance', 'brain', 'max_age'];

/**
 * agent.variables from the editor's rows (each {name, cell, initial, ...} as typed text):
 * {value: [...]} with only the fields given, {} for no rows, or {error} naming the first bad
 * row and column, as the daemon would.
 */
export function parseVariables(rows) {
  if (!rows.length) return {};
  if (rows.length > 8) return { error: `at most 8 variables (got ${rows.length})` };
  const out = [];
  for (let i = 0; i < rows.length; i++) {
    const r = rows[i];
    const where = `variable ${i + 1}`;
    const name = String(r.name ?? '').trim();
    const cell = String(r.cell ?? '').trim().toUpperCase();
    if (!/^[a-z][a-z0-9_]{0,31}$/.test(name)) return { error: `${where}: the name must be 1 to 32 lower-case letters, digits or _, starting with a letter (got “${name}”)` };
    if (TAKEN_NAMES.includes(name)) return { error: `${where}: the name “${name}” is a death cause of its own` };
    if (!/^[A-Z]$/.test(cell)) return { error: `${where}: the cell must be one letter A to Z (got “${cell}”)` };
    if (cell === 'H' || cell === 'E') return { error: `${where}: the cell ${cell} is taken by ${cell === 'H' ? 'home' : 'energy'} cells` };
    const clash = out.findIndex((v) => v.name === name || v.cell === cell);
    if (clash >= 0) return { error: `${where}: the ${out[clash].name === name ? `name “${name}”` : `cell ${cell}`} is already variable ${clash + 1}’s` };
    const v = { name, cell };
    for (const col of VARIABLE_COLUMNS.slice(2)) {
      const p = parseNumber(r[col.key], col);
      if (p.error) return { error: `${where}: ${col.label.toLowerCase()} ${p.error}` };
      if (p.value !== undefined) v[col.key] = p.value;
    }
    out.push(v);
  }
  return { value: out };
}

/** A value at a dotted path of an object. */
export function at(obj, path) {
  let o = obj;
  for (const k of path.split('.')) { if (o === null || o === undefined) return undefined; o = o[k]; }
  return o;
}

/**
 * The checks that involve several fields, on the configuration as it will run (what the user
 * entered over the defaults): [{field, message}].
 */
export function crossChecks(cfg) {
  const out = [];
  const layers = at(cfg, 'network.hidden');
  const hidden = Array.isArray(layers) ? layers[0] : layers;
  const context = at(cfg, 'network.context');
  if (Number.isFinite(hidden) && Number.isFinite(context) && context > hidden) out.push({ field: 'network.context', message: Array.isArray(layers) ? `must be at most the first hidden layer (${hidden}), got ${context}` : `must be at most the number of hidden neurons (${hidden}), got ${context}` });
  const acts = at(cfg, 'network.activation');
  const count = Array.isArray(layers) ? layers.length : 1;
  if (Array.isArray(acts) && acts.length !== count + 1) out.push({ field: 'network.activation', message: `needs one name, or ${count + 1}: one per hidden layer (${count}) and one for the outputs; got ${acts.length}` });
  const pop = at(cfg, 'ga.population');
  const tour = at(cfg, 'ga.tournament_size');
  const elit = at(cfg, 'ga.elitism');
  if (Number.isFinite(pop) && Number.isFinite(tour) && tour > pop) out.push({ field: 'ga.tournament_size', message: `must be at most the population (${pop}), got ${tour}` });
  if (Number.isFinite(pop) && Number.isFinite(elit) && elit >= pop) out.push({ field: 'ga.elitism', message: `must be less than the population (${pop}), got ${elit}` });
  const sum = ratesSum(cfg);
  if (sum !== null && Math.abs(sum - 1) > 1e-9) out.push({ field: 'ga.rates', message: `the three rates add up to ${round(sum)}; they must add up to 1` });
  const layout = at(cfg, 'world.layout');
  const start = at(cfg, 'agent.start');
  if (Array.isArray(layout) && layout.length && Array.isArray(start)) {
    const [r, c] = start;
    if (!(r >= 0 && r < layout.length && c >= 0 && c < String(layout[0]).length)) {
      out.push({ field: 'agent.start', message: `must be inside the ${layout.length}×${String(layout[0]).length} world (got row ${r}, column ${c})` });
    }
  }
  return out;
}

const round = (v) => String(Math.round(v * 1e9) / 1e9);

export function ratesSum(cfg) {
  const parts = FIELDS['ga.rates'].parts.map((p) => at(cfg, p));
  if (!parts.every(Number.isFinite)) return null;
  return parts.reduce((a, b) => a + b, 0);
}

/**
 * Worlds no agent can live long in: [{message}]. Without a home cell maintenance only falls,
 * without an energy cell energy only falls; either way every life ends within a fixed number
 * of steps, whatever the network does.
 */
export function worldWarnings(cfg) {
  const out = [];
  const layout = (at(cfg, 'world.layout') || []).join('');
  const maxAge = at(cfg, 'agent.max_age');
  const steps = (level, cost) => (cost > 0 ? Math.ceil(level / cost - 1e-9) : Infinity);
  const check = (cell, what, level, cost, gain) => {
    if (layout.toUpperCase().includes(cell) && gain > 0) return;
    const n = steps(level, cost);
    const why = layout.toUpperCase().includes(cell) ? `its ${what} cells give nothing` : `there is no ${what} cell`;
    if (n === Infinity) return;
    out.push({ kind: cell === 'H' ? 'no-home' : 'no-energy', message: `No agent can survive this world: ${why}, so ${cell === 'H' ? 'maintenance' : 'energy'} only falls and every life ends within ${n} step${n === 1 ? '' : 's'}${Number.isFinite(maxAge) && maxAge > n ? `; no run can reach the max age (${maxAge})` : ''}.` });
  };
  check('H', 'home', at(cfg, 'agent.initial_maintenance'), at(cfg, 'agent.maintenance_cost'), at(cfg, 'world.maintenance_per_home'));
  check('E', 'energy', at(cfg, 'agent.initial_energy'), at(cfg, 'agent.energy_cost'), at(cfg, 'world.energy_per_cell'));
  for (const v of at(cfg, 'agent.variables') || []) {
    if (layout.includes(v.cell) && (v.refill ?? 1) > 0) continue;
    const n = steps(v.initial ?? 1, v.cost ?? 0.1);
    if (n === Infinity) continue;
    out.push({ kind: 'no-variable', message: `No agent can survive this world: ${layout.includes(v.cell) ? `its ${v.name} cells give nothing` : `there is no ${v.name} cell (${v.cell})`}, so ${v.name} only falls and every life ends within ${n} step${n === 1 ? '' : 's'}.` });
  }
  return out;
}

/**
 * The daemon's error in plain words: without the field path it starts with (the form shows it
 * beside that field), and with any other path it names replaced by the field's label.
 */
export function plainMessage(message, field) {
  let m = String(message || '');
  if (field && m.startsWith(field + ': ')) m = m.slice(field.length + 2);
  else m = m.replace(/^(config\.|genome\.)?[a-z_]+(\.[a-z_]+)*(\[\d+\])?: /, '');
  m = m.replace(/\b(?:config\.)?((?:world|agent|network|ga|optimiser)\.[a-z_]+)\b/g, (all, p) => (FIELDS[p] ? `“${FIELDS[p].label}”` : all));
  m = m.replace(/\bcrossover_rate \+ mutation_rate \+ reproduction_rate\b/, 'the three rates');
  return m;
}

/** Where the daemon's error about `field` goes: the rates' sum has its own line. */
export function slotFor(field, message) {
  if (!field) return null;
  const f = field.replace(/^config\./, '');
  if (FIELDS['ga.rates'].parts.includes(f) && /rate \+|sum|add up/.test(String(message))) return 'ga.rates';
  return f;
}

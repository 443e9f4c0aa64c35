// The replay's model: turns a life record (SPEC section 11) and the job's configuration into
// frames to draw, with every energy cell's regrowth state recomputed from the world (section 1).
//
// Frame 0 is the start (agent.start, initial energy and maintenance); frame k is the state after
// step k, i.e. steps[k-1]. An energy cell taken at step t is empty during steps t+1 ... t+delay:
// frame k shows it empty when the agent would sense it empty at step k+1, so frame t (just after
// the agent ate) shows it empty for `delay` more steps, and frame t+delay shows it full again.
// The cells of further variables (agent.variables, docs/bodies.md) keep their letters and, when
// they regrow, the same rule with their own delay; each frame carries every variable's level.
// Pure functions, no DOM: tested with `node --test` (web/test/).

export const CELL = { EMPTY: '0', HOME: 'H', ENERGY: 'E' };

/** A layout row character as one of CELL's values ('.' is empty too), or a declared letter. */
export function cellKind(ch, letters = '') {
  if (ch === 'H' || ch === 'h') return CELL.HOME;
  if (ch === 'E' || ch === 'e') return CELL.ENERGY;
  if (ch && letters.includes(ch)) return ch;
  return CELL.EMPTY;
}

/** agent.variables with the defaults of docs/bodies.md filled in. */
export function variablesOf(config) {
  const list = (config && config.agent && Array.isArray(config.agent.variables)) ? config.agent.variables : [];
  const n = (v, d) => (Number.isFinite(v) ? v : d);
  return list.map((v) => ({
    name: String(v.name), cell: String(v.cell), initial: n(v.initial, 1), max: n(v.max, 1),
    cost: n(v.cost, 0.1), refill: n(v.refill, 1), delay: n(v.regrowth_delay, 0),
  }));
}

/** The world part of a configuration with the SPEC defaults filled in. */
export function worldOf(config) {
  const w = (config && config.world) || {};
  const a = (config && config.agent) || {};
  const given = Array.isArray(w.layout) && w.layout.length ? w.layout : ['H000', '0000', '000E', '0E00'];
  const variables = variablesOf(config);
  const letters = variables.map((v) => v.cell).join('');
  const layout = given.map((row) => [...String(row)].map((ch) => cellKind(ch, letters)).join(''));
  return {
    variables,
    layout,
    rows: layout.length,
    cols: layout[0].length,
    delay: Number.isFinite(w.energy_regrowth_delay) ? w.energy_regrowth_delay : 7,
    start: Array.isArray(a.start) ? a.start : [0, 0],
    initialEnergy: Number.isFinite(a.initial_energy) ? a.initial_energy : 1,
    initialMaintenance: Number.isFinite(a.initial_maintenance) ? a.initial_maintenance : 1,
    maxEnergy: Number.isFinite(a.max_energy) ? a.max_energy : 1,
    maxMaintenance: Number.isFinite(a.max_maintenance) ? a.max_maintenance : 1,
  };
}

/**
 * Frames of a life: [{t, row, col, energy, maintenance, variables: {name: level}, action, ate,
 * took (the name of the variable refilled, or null), empty: Map("r,c" -> steps left)}].
 * `empty` lists only the energy and variable cells that are regrowing in that frame.
 */
export function buildFrames(life, config) {
  const world = worldOf(config);
  const steps = (life && Array.isArray(life.steps) && life.steps) || [];
  const kindAt = (r, c) => (world.layout[r] || '')[c] || CELL.EMPTY;
  const variableAt = (r, c) => world.variables.find((v) => v.cell === kindAt(r, c)) || null;
  const delayAt = (key) => {
    const [r, c] = key.split(',').map(Number);
    const v = variableAt(r, c);
    return v ? v.delay : world.delay;
  };
  const taken = new Map(); // "r,c" -> the step at which the cell was last taken
  const isFullAt = (key, t) => {
    const t0 = taken.get(key);
    return t0 === undefined || !(t >= t0 + 1 && t <= t0 + delayAt(key));
  };
  const emptyAfter = (k) => {
    const m = new Map();
    for (const [key, t0] of taken) {
      const left = t0 + delayAt(key) - k;
      if (k >= t0 && left > 0) m.set(key, left);
    }
    return m;
  };
  const levels = (s) => Object.fromEntries(world.variables.map((v) =>
    [v.name, s && s.variables && Number.isFinite(s.variables[v.name]) ? s.variables[v.name] : NaN]));

  const frames = [{
    t: 0,
    row: world.start[0],
    col: world.start[1],
    energy: world.initialEnergy,
    maintenance: world.initialMaintenance,
    variables: Object.fromEntries(world.variables.map((v) => [v.name, v.initial])),
    action: null,
    ate: false,
    took: null,
    empty: new Map(),
  }];
  let row = world.start[0];
  let col = world.start[1];
  for (let k = 1; k <= steps.length; k++) {
    const s = steps[k - 1];
    const key = `${row},${col}`;
    let ate = false;
    let took = null;
    // A stay on a full energy cell takes its energy (section 2, step 6); the stay does not move,
    // so the cell is the one the agent stood on before this step. A variable's cell likewise.
    const v = variableAt(row, col);
    if (s.action === 'stay' && kindAt(row, col) === CELL.ENERGY && isFullAt(key, k)) {
      taken.set(key, k);
      ate = true;
    } else if (s.action === 'stay' && v && isFullAt(key, k)) {
      if (v.delay > 0) taken.set(key, k);
      took = v.name;
    }
    row = s.row;
    col = s.col;
    frames.push({
      t: Number.isFinite(s.t) ? s.t : k,
      row,
      col,
      energy: s.energy,
      maintenance: s.maintenance,
      variables: levels(s),
      action: s.action,
      ate,
      took,
      empty: emptyAfter(k),
    });
  }
  return { world, frames, age: life ? life.age : 0, cause: life ? life.cause : '' };
}

// The replay's model: turns a life record (SPEC section 11) and the job's configuration into
// frames to draw, with every energy cell's regrowth state recomputed from the world (section 1).
//
// Frame 0 is the start (agent.start, initial energy and maintenance); frame k is the state after
// step k, i.e. steps[k-1]. An energy cell taken at step t is empty during steps t+1 ... t+delay:
// frame k shows it empty when the agent would sense it empty at step k+1, so frame t (just after
// the agent ate) shows it empty for `delay` more steps, and frame t+delay shows it full again.
// Pure functions, no DOM: tested with `node --test` (web/test/).

export const CELL = { EMPTY: '0', HOME: 'H', ENERGY: 'E' };

/** A layout row character as one of CELL's values ('.' is empty too). */
export function cellKind(ch) {
  if (ch === 'H' || ch === 'h') return CELL.HOME;
  if (ch === 'E' || ch === 'e') return CELL.ENERGY;
  return CELL.EMPTY;
}

/** The world part of a configuration with the SPEC defaults filled in. */
export function worldOf(config) {
  const w = (config && config.world) || {};
  const a = (config && config.agent) || {};
  const given = Array.isArray(w.layout) && w.layout.length ? w.layout : ['H000', '0000', '000E', '0E00'];
  const layout = given.map((row) => [...String(row)].map(cellKind).join(''));
  return {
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
 * Frames of a life: [{t, row, col, energy, maintenance, action, empty: Map("r,c" -> steps left)}].
 * `empty` lists only the energy cells that are regrowing in that frame.
 */
export function buildFrames(life, config) {
  const world = worldOf(config);
  const steps = (life && Array.isArray(life.steps) && life.steps) || [];
  const kindAt = (r, c) => cellKind((world.layout[r] || '')[c]);
  const taken = new Map(); // "r,c" -> the step at which the cell was last taken
  const isFullAt = (key, t) => {
    const t0 = taken.get(key);
    return t0 === undefined || !(t >= t0 + 1 && t <= t0 + world.delay);
  };
  const emptyAfter = (k) => {
    const m = new Map();
    for (const [key, t0] of taken) {
      const left = t0 + world.delay - k;
      if (k >= t0 && left > 0) m.set(key, left);
    }
    return m;
  };

  const frames = [{
    t: 0,
    row: world.start[0],
    col: world.start[1],
    energy: world.initialEnergy,
    maintenance: world.initialMaintenance,
    action: null,
    ate: false,
    empty: new Map(),
  }];
  let row = world.start[0];
  let col = world.start[1];
  for (let k = 1; k <= steps.length; k++) {
    const s = steps[k - 1];
    const key = `${row},${col}`;
    let ate = false;
    // A stay on a full energy cell takes its energy (section 2, step 6); the stay does not move,
    // so the cell is the one the agent stood on before this step.
    if (s.action === 'stay' && kindAt(row, col) === CELL.ENERGY && isFullAt(key, k)) {
      taken.set(key, k);
      ate = true;
    }
    row = s.row;
    col = s.col;
    frames.push({
      t: Number.isFinite(s.t) ? s.t : k,
      row,
      col,
      energy: s.energy,
      maintenance: s.maintenance,
      action: s.action,
      ate,
      empty: emptyAfter(k),
    });
  }
  return { world, frames, age: life ? life.age : 0, cause: life ? life.cause : '' };
}

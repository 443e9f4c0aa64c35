// What the agent senses (agent.senses, issue 22; core/include/ala/agent/senses.hpp) as the dashboard
// shows it: the form's choice of senses, what a life record says the network sensed at each
// step (its `inputs`, named by the record's `inputs`), grouped for the replay's readout, and the
// job page's line of held-out survival against the ceiling (GET /api/v1/jobs/{id}/ceiling).
// Pure functions, no DOM: tested in web/test/senses.test.js.

/** The senses beyond "cell" (always on: the paper's five inputs), in the inputs' order. */
export const SENSES = [
  { key: 'neighbours', label: 'neighbours', hint: 'for each of the 4 neighbouring cells: home? energy cell? full now? (12 inputs)' },
  { key: 'smell', label: 'smell', hint: 'scents of full energy, of any energy and of home, falling with distance, here and on each neighbour (15 inputs)' },
  { key: 'drive', label: 'drive', hint: 'which way to what the agent needs most (its lowest level: energy cells, homes or a variable’s cells): its cell or the neighbours nearest to one (5 inputs)' },
  { key: 'last_action', label: 'last action', hint: 'the action taken on the previous step (5 inputs)' },
];

/** The senses beyond "cell" of a configuration (a job's or a form's): a Set of SENSES keys. */
export function sensesOf(config) {
  const list = config && config.agent && Array.isArray(config.agent.senses) ? config.agent.senses : [];
  return new Set(list.filter((s) => SENSES.some((x) => x.key === s)));
}

/**
 * agent.senses from the form's checkboxes (a Set or list of keys): {} when none is ticked (the
 * default, ["cell"], is then left to the daemon), else {value: ["cell", ...]} in the inputs' order.
 */
export function sensesValue(checked) {
  const on = new Set(checked);
  const extra = SENSES.map((s) => s.key).filter((k) => on.has(k));
  return extra.length ? { value: ['cell', ...extra] } : {};
}

/** What the agent senses in frame k of a replay (the inputs of step k + 1), or null. */
export function inputsAt(life, k) {
  if (!life || !Array.isArray(life.inputs) || !Array.isArray(life.steps)) return null;
  const s = life.steps[k];
  return s && Array.isArray(s.inputs) ? s.inputs : null;
}

export const WAYS = ['north', 'east', 'south', 'west'];
const SCENTS = [['full_energy', 'full energy'], ['energy', 'energy'], ['home', 'home']];
const ACTIONS = ['stay', 'north', 'east', 'south', 'west'];

/**
 * One step's inputs, grouped by the names of the record's `inputs`:
 *   cell:       {home, energy_cell, full_energy_cell} of the agent's own cell (0 or 1)
 *   neighbours: [{way, home, energy_cell, full_energy_cell}] north, east, south, west, or null
 *   scents:     [{kind, label, here, north, east, south, west}] full energy, energy, home, or null
 *   drive:      the places ('here', 'north', ...) nearest to what the agent needs most ([] when
 *               the world has none of it), or null without the sense
 *   lastAction: the previous step's action, 'none' on the first step, or null without the sense
 *   other:      [{name, value}] every other input (the levels, further variables)
 */
export function sensedGroups(names, values) {
  const v = new Map(names.map((n, i) => [n, values[i]]));
  const used = new Set();
  const take = (n) => { used.add(n); return v.get(n); };
  const cell = { home: take('home'), energy_cell: take('energy_cell'), full_energy_cell: take('full_energy_cell') };
  const neighbours = v.has('north_home')
    ? WAYS.map((way) => ({
      way, home: take(`${way}_home`), energy_cell: take(`${way}_energy_cell`), full_energy_cell: take(`${way}_full_energy_cell`),
    }))
    : null;
  const row = (kind, label, name) => Object.fromEntries([['kind', kind], ['label', label],
    ...['here', ...WAYS].map((w) => [w, take(name(w))])]);
  const scents = v.has('scent_home_here') ? SCENTS.map(([kind, label]) => row(kind, label, (w) => `scent_${kind}_${w}`)) : [];
  const drive = v.has('drive_here') ? ['here', ...WAYS].filter((w) => take(`drive_${w}`) === 1) : null;
  let lastAction = null;
  if (v.has('last_stay')) {
    const on = ACTIONS.filter((a) => take(`last_${a}`) === 1);
    lastAction = on.length ? on[0] : 'none';
  }
  const other = names.filter((n) => !used.has(n)).map((name) => ({ name, value: v.get(name) }));
  return { cell, neighbours, scents: scents.length ? scents : null, drive, lastAction, other };
}

const pct = (f) => `${Math.round(f * 1000) / 10}%`;

/**
 * The job page's line: the best genome's held-out survival against the ceiling.
 * `survived`: the best genome's test_survived (0 to 1) or null; `ceiling`: the answer of
 * GET .../ceiling or null. Returns [] when there is nothing to say, else the parts to show.
 */
export function ceilingParts(survived, ceiling) {
  const parts = [];
  if (Number.isFinite(survived)) parts.push({ key: 'survived', text: `held-out survival ${pct(survived)}` });
  if (ceiling && Number.isFinite(ceiling.fraction)) {
    const undecided = ceiling.undecided ? `, ${ceiling.undecided} undecided` : '';
    parts.push({ key: 'ceiling', text: `ceiling ${pct(ceiling.fraction)} (an agent that knew each world${undecided})` });
    if (ceiling.blind && Number.isFinite(ceiling.blind.fraction)) {
      parts.push({ key: 'blind', text: `paper’s senses at most ${pct(ceiling.blind.fraction)}${ceiling.blind.decided ? '' : ' (search cut short)'}` });
    }
  }
  return parts;
}

/**
 * The held-out survival to show for a job: the test_survived of the latest record of its best
 * run (the run's best genome at that generation), as {value, run, generation}, or null.
 * `lastOf(run)` gives a run's latest stats record.
 */
export function bestTestSurvived(bestRun, lastOf) {
  if (!Number.isInteger(bestRun)) return null;
  const rec = lastOf(bestRun);
  if (!rec || !Number.isFinite(rec.test_survived)) return null;
  return { value: rec.test_survived, run: bestRun, generation: rec.generation };
}

// The worlds a job's best agent can be replayed in: its training worlds (`worlds`, or the one
// `world`) and its held-out test worlds (`test_worlds`), as GET /api/v1/jobs/{id}/best/life
// numbers them (?world=W, ?test=1&world=W; docs/api.md). Each choice carries the job's
// configuration with that world in `world` and the world's own start in `agent.start`, so the
// replay draws the layout the life was lived in. Pure: no DOM. Tested in
// web/test/replay-worlds.test.js.

/** [{key, label, test, index, query, config}], training worlds first; [] without a config. */
export function worldChoices(config) {
  if (!config) return [];
  const train = Array.isArray(config.worlds) && config.worlds.length ? config.worlds : [config.world || {}];
  const test = Array.isArray(config.test_worlds) ? config.test_worlds : [];
  const size = (w) => (Array.isArray(w.layout) && w.layout.length ? ` (${w.layout.length}×${String(w.layout[0]).length})` : '');
  const choice = (w, index, isTest) => {
    const { start, ...world } = w || {};
    const agent = { ...(config.agent || {}) };
    if (Array.isArray(start)) agent.start = start;
    return {
      key: `${isTest ? 'test' : 'train'}-${index}`,
      label: `${isTest ? 'test' : 'training'} world ${index}${size(w || {})}`,
      test: isTest,
      index,
      query: isTest ? `?test=1&world=${index}` : `?world=${index}`,
      config: { ...config, world: { ...(config.world || {}), ...world }, agent },
    };
  };
  return [...train.map((w, i) => choice(w, i, false)), ...test.map((w, i) => choice(w, i, true))];
}

/**
 * How to live a genome in one world choice with POST /api/v1/evaluate so that the life is the
 * one GET .../best/life?world=W (&test=1) gives for the job's best genome: {config, worlds?} for
 * the request body, and `pick(answer)` to take that life from the answer. Slips and random
 * starts draw per life from its index in the whole world list (core's draw_trials), so a
 * stochastic agent lives every world of the list and the picked one's first episode is taken;
 * a deterministic agent lives only the picked world, once (the same life, less to send back).
 */
export function evaluateChoice(config, choice) {
  const agent = (config && config.agent) || {};
  const stochastic = agent.start === 'random' || Number(agent.slip_probability) > 0;
  const pickFrom = (world) => (answer) => {
    if (!answer || !Array.isArray(answer.lives)) return answer;
    const life = answer.lives.find((l) => l.world === world && l.episode === 0);
    if (!life) throw new Error(`no life in world ${world} in the answer`);
    return life;
  };
  if (!stochastic) {
    const { worlds: _w, test_worlds: _t, ...one } = choice.config;
    return { config: { ...one, episodes: 1 }, pick: pickFrom(0) };
  }
  const { test_worlds: _t, ...base } = config;
  if (choice.test) return { config: base, worlds: config.test_worlds, pick: pickFrom(choice.index) };
  return { config: base, pick: pickFrom(choice.index) };
}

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

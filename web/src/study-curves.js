// A study's learning curves: one line per arm, the median over the arm's runs (those that
// reached each generation: chart-data.js medianSeries) of best and mean age per generation (and
// the held-out test figures when the arm has test worlds), on the dashboard's chart group (the
// same cursor, zoom, log axes, smoothing and downloads as a job's page); and, per arm, its jobs
// and a link comparing its runs. Finished jobs are read whole from their event stream (the fast
// way in), running ones through GET .../stats, only what is new at each refresh.
import { api, jobHistory } from './api.js';
import { h } from './dom.js';
import { ChartGroup, runColor } from './charts.js';
import { StatsStore } from './stats-store.js';
import { medianSeries } from './chart-data.js';

const ACTIVE = ['queued', 'running'];
const KEYS = ['best', 'mean', 'test_mean', 'test_survived'];

/** The comparison page of some jobs, every run of each (#/compare?runs=7,9). */
export const compareHref = (jobIds) => `#/compare?runs=${jobIds.join(',')}`;

export function studyCurves(studyId) {
  const group = new ChartGroup({ name: `study-${studyId}` });
  const stores = new Map(); // job id -> StatsStore
  const complete = new Set(); // job ids whose whole history is in
  const note = h('p', { class: 'muted small', id: 'study-curves-note' }, 'Loading the arms’ statistics…');
  const links = h('ul', { class: 'arm-links', id: 'study-arm-links' });
  const el = h('div', { class: 'study-curves', id: 'study-curves' }, note, group.el, links);
  let busy = false;
  let alive = true;

  async function load(s) {
    for (const j of s.jobs) {
      if (complete.has(j.id) || j.status === 'queued') continue;
      let store = stores.get(j.id);
      if (!store) { store = new StatsStore(); stores.set(j.id, store); }
      if (!ACTIVE.includes(j.status)) {
        const events = await jobHistory(j.id);
        for (const e of events) {
          if (e.event !== 'generation') continue;
          try { store.add(JSON.parse(e.data)); } catch { /* a malformed record is skipped */ }
        }
        if (events.some((e) => e.event === 'end')) complete.add(j.id);
        continue;
      }
      const plan = s.plan && s.plan.jobs && s.plan.jobs[j.job];
      const runs = (plan && plan.config && plan.config.runs) || (s.definition && s.definition.runs_per_job) || 1;
      for (let run = 0; run < runs; run++) {
        for (;;) {
          const last = store.lastOf(run);
          const page = await api.stats(j.id, { run, after: last ? last.generation : 0, limit: 10000 });
          const recs = (page && page.stats) || [];
          for (const r of recs) store.add(r);
          if (recs.length < 10000) break;
        }
      }
    }
  }

  function draw(s) {
    const arms = [...new Set(s.jobs.map((j) => j.arm))];
    const plan = s.plan && s.plan.jobs && s.plan.jobs[0];
    group.setConfig(plan ? plan.config : null);
    const counts = [];
    group.setSeries(arms.map((arm, k) => {
      const runs = [];
      for (const j of s.jobs.filter((x) => x.arm === arm)) {
        const store = stores.get(j.id);
        if (store) for (const recs of store.byRun.values()) runs.push({ recs });
      }
      counts.push(runs.length);
      return { id: `arm:${arm}`, label: arm, color: runColor(k), recs: medianSeries(runs, KEYS),
        ended: s.jobs.filter((x) => x.arm === arm).every((x) => !ACTIVE.includes(x.status)) };
    }));
    const total = counts.reduce((a, b) => a + b, 0);
    note.textContent = total ? 'Each line is the median of its arm’s runs at each generation, of the runs that reached it (hover for how many).'
      : 'No generation yet: the curves start with the arms’ first generations.';
    links.replaceChildren(...arms.map((arm, k) => {
      const ids = s.jobs.filter((x) => x.arm === arm).map((x) => x.id);
      return h('li', { dataset: { arm } },
        h('span', { class: 'swatch', style: `background:${runColor(k)}` }), h('span', { class: 'mono' }, arm), ` · ${counts[k]} run${counts[k] === 1 ? '' : 's'} · jobs `,
        ids.map((id, i) => [i ? ', ' : '', h('a', { href: `#/jobs/${id}` }, `#${id}`)]),
        ' · ', h('a', { href: compareHref(ids), class: 'arm-compare' }, 'compare its runs'));
    }));
  }

  return {
    el,
    /** The study as the daemon gave it: loads what is new, then draws. */
    async update(s) {
      if (busy || !alive) return;
      busy = true;
      try {
        await load(s);
        if (alive) draw(s);
      } catch (e) {
        if (alive) note.textContent = `Could not load the arms’ statistics: ${e.message}`;
      } finally {
        busy = false;
      }
    },
    destroy() { alive = false; group.destroy(); },
  };
}

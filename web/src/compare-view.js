// Comparison: runs picked from several jobs, overlaid on one chart group (the same linked
// cursor, zoom, legend, log scales, smoothing and band as a job's page), with one sortable
// summary table and its "solved x of n" row. The pick lives in the URL
// (#/compare?runs=7.0,7.1,9 : runs 0 and 1 of job 7, every run of job 9), so a comparison can
// be bookmarked or shared. Jobs still running are followed every few seconds.
import { api, jobHistory } from './api.js';
import { followJob } from './job-stream.js';
import { h, num, statusBadge } from './dom.js';
import { ChartGroup } from './charts.js';
import { SortableTable, solvedSummary } from './table.js';
import { StatsStore } from './stats-store.js';
import { isRunDone, isSolved } from './progress.js';
import { jobsOf } from './jobs-view.js';

const PALETTE = ['#2f7ed8', '#e4572e', '#29a36a', '#a05cd6', '#f0a202', '#17a2b8', '#d6336c', '#6c757d', '#8d6e63', '#3f51b5'];
const REFRESH_MS = 3000;
const ACTIVE = ['queued', 'running'];

/** "7.0,7.1,9" -> {runs: Set("7.0", "7.1"), wholeJobs: Set(9)} */
export function parsePick(text) {
  const runs = new Set();
  const wholeJobs = new Set();
  for (const part of String(text || '').split(',')) {
    const m = part.trim().match(/^(\d+)(?:\.(\d+))?$/);
    if (!m) continue;
    if (m[2] === undefined) wholeJobs.add(Number(m[1]));
    else runs.add(`${Number(m[1])}.${Number(m[2])}`);
  }
  return { runs, wholeJobs };
}

export function mountCompare(root, params) {
  let alive = true;
  let timer = null;
  const jobs = new Map(); // id -> job
  const stores = new Map(); // id -> StatsStore
  const { runs: picked, wholeJobs } = parsePick(params.get('runs'));
  const group = new ChartGroup({ name: 'compare' });
  const picker = h('div', { class: 'picker', id: 'compare-picker' }, h('p', { class: 'muted' }, 'Loading jobs…'));
  const status = h('p', { class: 'muted small', id: 'compare-status' }, '');
  const jobName = (job) => job.name || (job.config && job.config.name) || `job ${job.id}`;
  const table = new SortableTable([
    { key: 'job', label: 'Job', value: (r) => r.job.id, cell: (r) => h('a', { href: `#/jobs/${r.job.id}` }, `${jobName(r.job)} #${r.job.id}`) },
    { key: 'run', label: 'Run', value: (r) => r.run.run, cell: (r) => h('span', {}, h('span', { class: 'swatch', style: `background:${r.color}` }), String(r.run.run)) },
    { key: 'seed', label: 'Seed', num: true, value: (r) => r.run.seed, cell: (r) => h('span', { class: 'mono' }, r.run.seed ?? '–') },
    { key: 'status', label: 'Status', value: (r) => r.run.status, cell: (r) => statusBadge(r.run.status) },
    { key: 'population', label: 'Population', num: true, value: (r) => r.job.config?.ga?.population, cell: (r) => r.job.config?.ga?.population ?? '–' },
    { key: 'generations', label: 'Generations', num: true, value: (r) => r.generations, cell: (r) => r.generations ?? '–' },
    { key: 'mean', label: 'Mean age', num: true, value: (r) => r.run.mean, cell: (r) => num(r.run.mean, 1) },
    { key: 'best', label: 'Best age', num: true, value: (r) => r.run.best, cell: (r) => num(r.run.best, 0) },
    { key: 'solved', label: 'Solved', value: (r) => (r.solved ? 1 : 0), cell: (r) => (r.solved ? h('span', { class: 'badge s-completed' }, 'yes') : 'no') },
  ], { id: 'compare-table', className: 'summary', rowAttrs: (r) => ({ dataset: { series: r.id } }) });

  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' }, h('h1', {}, 'Compare runs'), h('span', { class: 'muted small' }, 'Pick runs from any jobs; they are drawn together.')),
      picker, status),
    h('section', { class: 'card', id: 'charts-card' }, h('h2', {}, 'Age per generation'), group.el),
    h('section', { class: 'card' }, h('h2', {}, 'Summary'), h('div', { class: 'table-wrap' }, table.el)));

  function selection() {
    const out = [];
    for (const key of [...picked].sort((a, b) => {
      const [ja, ra] = a.split('.').map(Number);
      const [jb, rb] = b.split('.').map(Number);
      return ja - jb || ra - rb;
    })) {
      const [jid, run] = key.split('.').map(Number);
      const job = jobs.get(jid);
      if (!job) continue;
      const r = (job.runs || []).find((x) => x.run === run);
      if (!r) continue;
      out.push({ id: key, job, run: r });
    }
    return out;
  }

  function writeUrl() {
    const text = [...picked].join(',');
    history.replaceState(null, '', `#/compare${text ? `?runs=${text}` : ''}`);
  }

  function drawPicker(list) {
    picker.replaceChildren(...list.map((job) => {
      const runs = job.runs || [];
      const all = h('input', { type: 'checkbox', 'aria-label': `every run of job ${job.id}`, checked: runs.length > 0 && runs.every((r) => picked.has(`${job.id}.${r.run}`)),
        onchange: (ev) => { for (const r of runs) { const k = `${job.id}.${r.run}`; if (ev.target.checked) picked.add(k); else picked.delete(k); } changed(); } });
      return h('div', { class: 'picker-job', dataset: { jobId: job.id } },
        h('header', {}, h('label', { class: 'inline' }, all, `${jobName(job)} #${job.id}`), statusBadge(job.status),
          h('span', { class: 'muted small' }, `${runs.length} runs · population ${job.config?.ga?.population ?? '?'}`)),
        h('div', { class: 'picker-runs' }, runs.map((r) => h('label', {},
          h('input', { type: 'checkbox', dataset: { key: `${job.id}.${r.run}` }, checked: picked.has(`${job.id}.${r.run}`),
            onchange: (ev) => { const k = `${job.id}.${r.run}`; if (ev.target.checked) picked.add(k); else picked.delete(k); changed(); } }),
          `run ${r.run}`, h('span', { class: 'muted' }, ` · best ${num(r.best, 0)}${isSolved(r) ? ` · solved at ${r.generation}` : ` · ${r.generation || 0} gens`}`)))));
    }));
    if (!list.length) picker.replaceChildren(h('p', { class: 'muted' }, 'No jobs yet.'));
  }

  /**
   * Loads the stats of every picked job: its event stream replays the history (and follows it
   * while the job runs); GET .../stats, much slower when compressed, only if the stream fails.
   * Resolves once every picked job's replay has ended or its records are all in.
   */
  const streams = new Map(); // job id -> {source, done: Promise}
  function loadStats() {
    const waits = [];
    for (const jid of new Set(selection().map((s) => s.job.id))) {
      if (!stores.has(jid)) stores.set(jid, new StatsStore());
      if (!streams.has(jid)) streams.set(jid, openJobStream(jid));
      waits.push(streams.get(jid).done);
    }
    return Promise.all(waits);
  }

  function openJobStream(jid) {
    const store = stores.get(jid);
    const entry = { source: null, done: null };
    entry.done = new Promise(async (resolve) => {
      // A finished job: its whole stream in one fetch (see job-view.js).
      if (!ACTIVE.includes(jobs.get(jid)?.status)) {
        try {
          const events = await jobHistory(jid);
          for (const e of events) if (e.event === 'generation') { try { store.add(JSON.parse(e.data)); } catch { /* skipped */ } }
          if (events.some((e) => e.event === 'end')) { resolve(); return; }
        } catch { /* the EventSource below */ }
      }
      let replayed = false;
      entry.source = followJob(jid, {
        onRecord(record) {
          // While the history replays, draw nothing: the caller draws once it is all in.
          if (store.add(record) && replayed) scheduleDraw();
          // A running job's stream never ends: consider it loaded once it has what the job said.
          const job = jobs.get(jid);
          if (!replayed && job && (job.runs || []).every((r) => (store.lastOf(r.run)?.generation || 0) >= (r.generation || 0))) { replayed = true; resolve(); }
        },
        onEnd: resolve,
        async onError(closed) {
          if (!closed) return; // EventSource retries by itself
          try { await restStats(jid); } catch { /* the next refresh tries again */ }
          streams.delete(jid);
          resolve();
        },
      });
      const job = jobs.get(jid);
      if (job && (job.runs || []).every((r) => !r.generation)) { replayed = true; resolve(); }
    });
    return entry;
  }

  async function restStats(jid) {
    const store = stores.get(jid);
    for (const r of jobs.get(jid)?.runs || []) {
      for (;;) {
        const have = store.lastOf(r.run)?.generation || 0;
        if (have >= (r.generation || 0)) break;
        const page = await api.stats(jid, { run: r.run, after: have, limit: 10000 });
        const recs = (page && page.stats) || [];
        for (const rec of recs) store.add(rec);
        if (recs.length < 10000) break;
      }
    }
  }

  let drawQueued = false;
  function scheduleDraw() {
    if (drawQueued) return;
    drawQueued = true;
    setTimeout(() => { drawQueued = false; if (alive) draw(); }, 250);
  }

  function draw() {
    const sel = selection();
    const series = sel.map((s, i) => ({
      id: s.id,
      label: `#${s.job.id} run ${s.run.run}`,
      color: PALETTE[i % PALETTE.length],
      recs: (stores.get(s.job.id)?.byRun.get(s.run.run)) || [],
      ended: isRunDone(s.run),
    }));
    // One y axis top for the best-age chart: the largest max_age of the picked jobs.
    const maxAge = Math.max(0, ...sel.map((s) => s.job.config?.agent?.max_age ?? 0));
    group.setConfig(maxAge ? { agent: { max_age: maxAge } } : null);
    group.setSeries(series);
    group.setEmpty(sel.length ? null : 'Pick runs above: each one becomes a line in both charts.');
    const rows = sel.map((s, i) => ({ ...s, color: PALETTE[i % PALETTE.length], generations: s.run.generation, solved: isSolved(s.run) }));
    const sum = solvedSummary(rows);
    table.set(rows, rows.length ? h('tr', { class: 'summary-row', id: 'compare-footer', dataset: { solved: sum.solved, total: sum.total, median: sum.median ?? '' } },
      h('td', { colSpan: 9, 'data-label': 'Picked runs' }, sum.text)) : null);
    status.textContent = `${sel.length} run${sel.length === 1 ? '' : 's'} picked from ${new Set(sel.map((s) => s.job.id)).size} job${new Set(sel.map((s) => s.job.id)).size === 1 ? '' : 's'}`;
  }

  async function changed() {
    writeUrl();
    try {
      await loadStats();
    } catch (e) {
      status.textContent = `Could not load the statistics: ${e.message}`;
    }
    if (alive) draw();
    if (alive && selection().some((s) => ACTIVE.includes(s.job.status))) { clearTimeout(timer); timer = setTimeout(refresh, REFRESH_MS); }
  }

  async function refresh() {
    clearTimeout(timer);
    try {
      const list = jobsOf(await api.jobs({ limit: 100 }));
      for (const j of list) jobs.set(j.id, j);
      // Jobs named in the URL but older than the list's first page.
      for (const k of [...picked, ...[...wholeJobs].map((j) => `${j}.0`)]) {
        const jid = Number(k.split('.')[0]);
        if (!jobs.has(jid)) { try { jobs.set(jid, await api.job(jid)); } catch { /* deleted: left out */ } }
      }
      for (const jid of wholeJobs) for (const r of jobs.get(jid)?.runs || []) picked.add(`${jid}.${r.run}`);
      if (wholeJobs.size) { wholeJobs.clear(); writeUrl(); }
      if (!alive) return;
      drawPicker([...jobs.values()].sort((a, b) => b.id - a.id));
      await loadStats();
      if (!alive) return;
      draw();
    } catch (e) {
      if (!alive) return;
      status.textContent = `Could not load jobs: ${e.message}`;
    }
    // Follow the picked runs of jobs still going.
    if (alive && selection().some((s) => ACTIVE.includes(s.job.status))) timer = setTimeout(refresh, REFRESH_MS);
  }
  refresh();
  return () => {
    alive = false;
    clearTimeout(timer);
    for (const s of streams.values()) if (s.source) s.source.close();
    group.destroy();
  };
}

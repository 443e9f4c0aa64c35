// The jobs list: every job with status, per-run progress, best age, solved runs and age,
// refreshed every two seconds while the page is open.
import { api } from './api.js';
import { h, toDate, ago, num, statusBadge } from './dom.js';
import { progressBars, progressOf, displayStatus, isSolved, maxGenerations } from './progress.js';
import { SortableTable } from './table.js';
import { isDown, onConnection } from './connection.js';

const REFRESH_MS = 2000;

/** The list answer as an array, whatever the envelope ({"jobs": [...]}, or a bare array). */
export function jobsOf(answer) {
  if (Array.isArray(answer)) return answer;
  if (answer && Array.isArray(answer.jobs)) return answer.jobs;
  if (answer && Array.isArray(answer.items)) return answer.items;
  return [];
}

function runsCount(job) {
  if (Array.isArray(job.runs)) return job.runs.length;
  return (job.config && job.config.runs) || 0;
}

function solvedRuns(job) {
  if (!Array.isArray(job.runs)) return null;
  return job.runs.filter(isSolved).length;
}

function bestOf(job) {
  if (Number.isFinite(job.best)) return job.best;
  if (job.best && Number.isFinite(job.best.fitness)) return job.best.fitness;
  if (Number.isFinite(job.best_fitness)) return job.best_fitness;
  if (Array.isArray(job.runs) && job.runs.length) {
    const bests = job.runs.map((r) => r.best).filter(Number.isFinite);
    if (bests.length) return Math.max(...bests);
  }
  return null;
}

// The last list the daemon gave, kept for the page's life: while the daemon does not answer,
// the list shows it, every status marked unknown.
let lastList = null;

export function mountJobs(root) {
  const created = (job) => toDate(job.created_at ?? job.submitted_at ?? job.created);
  const table = new SortableTable([
    { key: 'id', label: '#', num: true, value: (j) => j.id, cell: (j) => String(j.id) },
    { key: 'name', label: 'Name', value: (j) => j.name || (j.config && j.config.name) || '',
      cell: (j) => [h('a', { class: 'job-name', href: `#/jobs/${j.id}` }, j.name || (j.config && j.config.name) || `job ${j.id}`), h('span', { class: 'muted id-suffix' }, ` #${j.id}`),
        // A study's job says so, linking to the study (issue 29, point 3).
        j.study ? h('a', { class: 'tag study-link', href: `#/studies/${j.study.id}`, title: `part of study #${j.study.id} (${j.study.study}), arm ${j.study.arm}` }, `study #${j.study.id} · ${j.study.arm}`) : null] },
    { key: 'status', label: 'Status', value: (j) => displayStatus(j), cell: (j) => {
      // While the daemon does not answer, a row's status is only the last one known.
      if (!isDown()) return statusBadge(displayStatus(j));
      const b = statusBadge('unknown');
      b.textContent = 'status unknown';
      b.title = `The daemon does not answer; last known status: ${displayStatus(j)}`;
      return b;
    } },
    { key: 'progress', label: 'Progress', title: 'sort by the share of runs finished', value: (j) => { const p = progressOf(j); return p.total ? p.finished / p.total : null; }, cell: (j) => progressBars(j) },
    { key: 'best', label: 'Best age', num: true, value: (j) => bestOf(j), cell: (j) => num(bestOf(j), 0) },
    { key: 'solved', label: 'Solved', num: true, value: (j) => solvedRuns(j), cell: (j) => { const s = solvedRuns(j); return s === null ? '–' : `${s}/${runsCount(j)}`; } },
    { key: 'created', label: 'Created', value: (j) => { const d = created(j); return d ? d.getTime() : null; }, cell: (j) => ago(created(j)) },
  ], { id: 'jobs-table', className: 'jobs', rowKey: (j) => j.id, rowAttrs: (job) => ({ class: 'clickable', dataset: { jobId: job.id, status: job.status }, onclick: (ev) => { if (!ev.target.closest('a')) location.hash = `#/jobs/${job.id}`; } }) });
  const status = h('p', { class: 'muted small', id: 'jobs-status' }, 'Loading…');
  const filter = h('select', { id: 'jobs-filter', 'aria-label': 'Filter by status', onchange: () => { pagesWanted = 1; refresh(); } },
    ['', 'queued', 'running', 'completed', 'cancelled', 'failed'].map((s) => h('option', { value: s }, s || 'all statuses')));
  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('h1', {}, 'Jobs'),
        h('div', { class: 'actions' }, filter, h('a', { class: 'button primary', href: '#/new' }, '+ New job'))),
      h('div', { class: 'table-wrap' }, table.el),
      status));

  let timer = null;
  let alive = true;
  let pagesWanted = 1;
  const more = h('button', { type: 'button', id: 'jobs-more', hidden: true, onclick: () => { pagesWanted++; refresh(); } }, 'Show older jobs');
  root.querySelector('.card').append(more);
  async function refresh() {
    clearTimeout(timer);
    try {
      // Pages of 100, newest first, following next_before as far as the user asked.
      const jobs = [];
      let before = null;
      let hasMore = false;
      for (let p = 0; p < pagesWanted; p++) {
        const answer = await api.jobs({ limit: 100, status: filter.value || undefined, before: before || undefined });
        jobs.push(...jobsOf(answer));
        before = answer && answer.next_before;
        hasMore = Boolean(before);
        if (!before) break;
      }
      if (!alive) return;
      more.hidden = !hasMore;
      table.set(jobs);
      if (!filter.value && pagesWanted === 1) lastList = jobs;
      status.textContent = jobs.length ? `${jobs.length} job${jobs.length > 1 ? 's' : ''} · updated ${new Date().toLocaleTimeString()}` : (filter.value ? `No ${filter.value} jobs.` : 'No jobs yet: start one with “New job”.');
    } catch (e) {
      if (!alive) return;
      status.textContent = `Could not load jobs: ${e.message}`;
    }
    if (alive) timer = setTimeout(refresh, REFRESH_MS);
  }
  const offConnection = onConnection(() => { table.el.classList.toggle('stale', isDown()); table.draw(); });
  table.el.classList.toggle('stale', isDown());
  if (lastList) table.set(lastList);
  refresh();
  return () => { alive = false; clearTimeout(timer); offConnection(); };
}

export { bestOf, solvedRuns, runsCount, maxGenerations, progressBars };

// The jobs list: every job with status, per-run progress, best age, solved runs and age,
// refreshed every two seconds while the page is open.
import { api } from './api.js';
import { h, toDate, ago, num, statusBadge } from './dom.js';

const REFRESH_MS = 2000;

/** The list answer as an array, whatever the envelope ({"jobs": [...]}, or a bare array). */
export function jobsOf(answer) {
  if (Array.isArray(answer)) return answer;
  if (answer && Array.isArray(answer.jobs)) return answer.jobs;
  if (answer && Array.isArray(answer.items)) return answer.items;
  return [];
}

export function maxGenerations(job) {
  return (job.config && job.config.ga && job.config.ga.max_generations) || 2000;
}

function runsCount(job) {
  if (Array.isArray(job.runs)) return job.runs.length;
  return (job.config && job.config.runs) || 0;
}

function solvedRuns(job) {
  if (!Array.isArray(job.runs)) return null;
  return job.runs.filter((r) => r.solved === true || r.solved > 0 || r.status === 'solved').length;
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

/** One mini bar per run: its generation against max_generations (full when it stopped early). */
export function progressBars(job) {
  const max = maxGenerations(job);
  const runs = Array.isArray(job.runs) ? job.runs : [];
  if (!runs.length) return h('span', { class: 'muted' }, job.status === 'queued' && job.queue_position != null ? `queue #${job.queue_position}` : '–');
  const done = (r) => ['completed', 'solved', 'cancelled', 'failed'].includes(r.status);
  return h('div', { class: 'runbars', title: runs.map((r) => `run ${r.run}: ${r.generation || 0}/${max}`).join('\n') },
    runs.map((r) => {
      const frac = Math.min(1, (r.generation || 0) / max);
      const solved = r.solved === true || r.solved > 0;
      return h('span', { class: `runbar${solved ? ' solved' : ''}${done(r) ? ' done' : ''}` },
        h('span', { style: `width:${(solved ? 1 : frac) * 100}%` }));
    }),
    h('small', {}, `${Math.max(...runs.map((r) => r.generation || 0))}/${max}`));
}

export function mountJobs(root) {
  const tbody = h('tbody');
  const status = h('p', { class: 'muted small', id: 'jobs-status' }, 'Loading…');
  const filter = h('select', { id: 'jobs-filter', 'aria-label': 'Filter by status', onchange: () => { pagesWanted = 1; refresh(); } },
    ['', 'queued', 'running', 'completed', 'cancelled', 'failed'].map((s) => h('option', { value: s }, s || 'all statuses')));
  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('h1', {}, 'Jobs'),
        h('div', { class: 'actions' }, filter, h('a', { class: 'button primary', href: '#/new' }, '+ New job'))),
      h('div', { class: 'table-wrap' },
        h('table', { class: 'jobs', id: 'jobs-table' },
          h('thead', {}, h('tr', {}, ['#', 'Name', 'Status', 'Progress', 'Best age', 'Solved', 'Created'].map((c) => h('th', { class: c === 'Best age' || c === 'Solved' ? 'num' : '' }, c)))),
          tbody)),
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
        const q = new URLSearchParams({ limit: '100' });
        if (filter.value) q.set('status', filter.value);
        if (before) q.set('before', before);
        const answer = await api.jobs('?' + q);
        jobs.push(...jobsOf(answer));
        before = answer && answer.next_before;
        hasMore = Boolean(before);
        if (!before) break;
      }
      if (!alive) return;
      more.hidden = !hasMore;
      tbody.replaceChildren(...jobs.map(row));
      status.textContent = jobs.length ? `${jobs.length} job${jobs.length > 1 ? 's' : ''} · updated ${new Date().toLocaleTimeString()}` : (filter.value ? `No ${filter.value} jobs.` : 'No jobs yet: start one with “New job”.');
    } catch (e) {
      if (!alive) return;
      status.textContent = `Could not load jobs: ${e.message}`;
    }
    if (alive) timer = setTimeout(refresh, REFRESH_MS);
  }
  function row(job) {
    const solved = solvedRuns(job);
    const open = () => { location.hash = `#/jobs/${job.id}`; };
    return h('tr', { class: 'clickable', dataset: { jobId: job.id, status: job.status }, onclick: open },
      h('td', { 'data-label': '#' }, String(job.id)),
      h('td', { 'data-label': 'Name' }, h('a', { href: `#/jobs/${job.id}` }, job.name || (job.config && job.config.name) || `job ${job.id}`), h('span', { class: 'muted id-suffix' }, ` #${job.id}`)),
      h('td', { 'data-label': 'Status' }, statusBadge(job.status)),
      h('td', { 'data-label': 'Progress' }, progressBars(job)),
      h('td', { 'data-label': 'Best age', class: 'num' }, num(bestOf(job), 0)),
      h('td', { 'data-label': 'Solved', class: 'num' }, solved === null ? '–' : `${solved}/${runsCount(job)}`),
      h('td', { 'data-label': 'Created' }, ago(toDate(job.created_at ?? job.submitted_at ?? job.created))));
  }
  refresh();
  return () => { alive = false; clearTimeout(timer); };
}

export { bestOf, solvedRuns, runsCount };

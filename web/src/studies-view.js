// The studies list (#/studies, GET /api/v1/studies): every study with its status, arms, jobs,
// planned runs, tags and age, newest first, sortable by any column, filtered by tag and by
// name (the daemon's `tag=` and `name=`; the filter lives in the URL: #/studies?tag=paper), and
// refreshed every few seconds while the page is open (the refresh keeps the keyboard focus
// where it was: table.js).
import { api } from './api.js';
import { h, toDate, ago, statusBadge } from './dom.js';
import { SortableTable } from './table.js';

/**
 * @typedef {import('./api-types').Schemas['StudySummary']} StudySummary
 */

const REFRESH_MS = 3000;

/**
 * The arms of a study summary, in the order of its jobs (an arm has one job or several).
 * @param {Pick<StudySummary, 'jobs'>} s
 */
export function armsOf(s) {
  return [...new Set((s.jobs || []).map((j) => j.arm))];
}

/**
 * The query of the list from the page's parameters: only what is set.
 * @param {URLSearchParams} params
 */
export function studiesQuery(params) {
  /** @type {{limit: number, tag?: string, name?: string}} */
  const q = { limit: 100 };
  const tag = (params.get('tag') || '').trim();
  const name = (params.get('name') || '').trim();
  if (tag) q.tag = tag;
  if (name) q.name = name;
  return q;
}

/**
 * @param {HTMLElement} root
 * @param {URLSearchParams} params
 */
export function mountStudies(root, params) {
  let alive = true;
  /** @type {ReturnType<typeof setTimeout> | undefined} */
  let timer;
  const tagIn = h('input', { type: 'search', id: 'studies-tag', name: 'tag', value: params.get('tag') || '', placeholder: 'a tag', autocomplete: 'off', spellcheck: false });
  const nameIn = h('input', { type: 'search', id: 'studies-name', name: 'name', value: params.get('name') || '', placeholder: 'a whole name', autocomplete: 'off', spellcheck: false });
  const status = h('p', { class: 'muted small', id: 'studies-status' }, 'Loading…');
  const error = h('p', { class: 'form-error', id: 'studies-error', role: 'alert' });
  /** @param {StudySummary} s */
  const created = (s) => toDate(s.created_at);
  /** @param {string} tag */
  const tagLink = (tag) => h('a', { class: 'tag', href: `#/studies?tag=${encodeURIComponent(tag)}`, title: `the studies tagged ${tag}` }, tag);
  const table = new SortableTable([
    { key: 'id', label: '#', num: true, value: (/** @type {StudySummary} */ s) => s.id, cell: (/** @type {StudySummary} */ s) => String(s.id) },
    { key: 'name', label: 'Name', value: (/** @type {StudySummary} */ s) => s.name, cell: (/** @type {StudySummary} */ s) => h('a', { href: `#/studies/${s.id}` }, s.name || `study ${s.id}`) },
    { key: 'status', label: 'Status', value: (/** @type {StudySummary} */ s) => s.status, cell: (/** @type {StudySummary} */ s) => statusBadge(s.status) },
    { key: 'arms', label: 'Arms', num: true, value: (/** @type {StudySummary} */ s) => armsOf(s).length,
      cell: (/** @type {StudySummary} */ s) => h('span', { title: armsOf(s).join(', ') }, String(armsOf(s).length)) },
    { key: 'jobs', label: 'Jobs', num: true, title: 'sort by the share of jobs finished',
      value: (/** @type {StudySummary} */ s) => (s.jobs.length ? s.jobs.filter((j) => !['queued', 'running'].includes(j.status)).length / s.jobs.length : null),
      cell: (/** @type {StudySummary} */ s) => `${s.jobs.filter((j) => !['queued', 'running'].includes(j.status)).length} of ${s.jobs.length} done` },
    { key: 'runs', label: 'Runs', num: true, value: (/** @type {StudySummary} */ s) => s.runs_planned, cell: (/** @type {StudySummary} */ s) => String(s.runs_planned) },
    { key: 'tags', label: 'Tags', value: (/** @type {StudySummary} */ s) => (s.tags || []).join(' '), cell: (/** @type {StudySummary} */ s) => (s.tags && s.tags.length ? h('span', { class: 'tags' }, s.tags.map(tagLink)) : '–') },
    { key: 'created', label: 'Created', value: (/** @type {StudySummary} */ s) => { const d = created(s); return d ? d.getTime() : null; }, cell: (/** @type {StudySummary} */ s) => ago(created(s)) },
  ], {
    id: 'studies-table', className: 'jobs',
    rowKey: (/** @type {StudySummary} */ s) => String(s.id),
    rowAttrs: (/** @type {StudySummary} */ s) => ({ dataset: { studyId: s.id, status: s.status } }),
  });

  /** @param {Event} ev */
  function apply(ev) {
    ev.preventDefault();
    const q = new URLSearchParams();
    if (tagIn.value.trim()) q.set('tag', tagIn.value.trim());
    if (nameIn.value.trim()) q.set('name', nameIn.value.trim());
    const text = q.toString();
    // The filter in the URL (bookmarkable); replaceState: no reload, no history entry per keystroke.
    history.replaceState(null, '', `#/studies${text ? `?${text}` : ''}`);
    params = q;
    refresh();
  }

  const filters = h('form', { class: 'actions filters', id: 'studies-filter', role: 'search', onsubmit: apply },
    h('label', { class: 'inline', for: 'studies-tag' }, 'Tag ', tagIn),
    h('label', { class: 'inline', for: 'studies-name' }, 'Name ', nameIn),
    h('button', { type: 'submit', id: 'studies-apply' }, 'Filter'));
  root.append(h('section', { class: 'card' },
    h('div', { class: 'card-head' }, h('h1', {}, 'Studies'), filters),
    h('p', { class: 'muted small' }, 'A study runs variants of a job over seeds (docs/studies.md); start one from a job’s page (“Vary this job”).'),
    error,
    h('div', { class: 'table-wrap' }, table.el),
    status));

  let asked = 0; // the latest refresh: an older answer (the filter changed meanwhile) is dropped
  async function refresh() {
    clearTimeout(timer);
    const mine = ++asked;
    try {
      const q = studiesQuery(params);
      const answer = await api.studies(q);
      if (!alive || mine !== asked) return;
      const list = (answer && answer.studies) || [];
      table.set(list);
      error.textContent = '';
      const what = [q.tag ? `tagged ${q.tag}` : '', q.name ? `named ${q.name}` : ''].filter(Boolean).join(' and ');
      status.textContent = list.length ? `${list.length} stud${list.length > 1 ? 'ies' : 'y'}${what ? ` ${what}` : ''}`
        : (what ? `No studies ${what}.` : 'No studies yet: start one from a job’s page (“Vary this job”).');
    } catch (e) {
      if (!alive || mine !== asked) return;
      error.textContent = `Could not load the studies: ${e instanceof Error ? e.message : e}`;
    }
    if (alive && mine === asked) timer = setTimeout(refresh, REFRESH_MS);
  }
  refresh();
  return () => { alive = false; clearTimeout(timer); };
}

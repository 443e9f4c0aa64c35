// A study's page: its variants (arms) side by side — the learning curves per arm (given by the
// caller: study-curves.js, kept out of this file so that it stays type-checked and testable
// without a browser), the solve rate with its Wilson 95% interval as bars, the distribution of
// generations to solution, the verdict, and for arms with held-out test worlds their best
// genomes' figures there — a link comparing the arms' jobs, and a sortable table of every run
// linking to its job. Refreshed every few seconds while the study runs (the result is live).
import { api } from './api.js';
import { h, num, statusBadge, download } from './dom.js';
import { SortableTable } from './table.js';

/**
 * The answers' types, from docs/openapi.yaml (npm run typecheck checks this file against them).
 * @typedef {import('./api-types').Schemas['Study']} Study
 * @typedef {import('./api-types').Schemas['StudyResult']} StudyResult
 * @typedef {Record<string, any>} RunRow a row of runs.csv
 * @typedef {{el: HTMLElement, update: (s: Study) => Promise<void>, destroy: () => void}} Curves
 */

const ACTIVE = ['queued', 'running'];
const POLL_MS = 2000;

/**
 * runs.csv (arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms, and with test
 * worlds test_mean,test_survived) as objects; an empty cell (a run without test worlds) is null.
 */
export function parseRunsCsv(text) {
  const [head, ...lines] = text.trim().split(/\r?\n/);
  const keys = head.split(',');
  return lines.filter(Boolean).map((line) => {
    const cells = line.split(',');
    /** @type {Record<string, any>} */
    const row = {};
    keys.forEach((k, i) => {
      const c = cells[i];
      row[k] = k === 'arm' ? c : k === 'solved' ? c === 'true' || c === '1' : c === '' || c === undefined ? null : Number(c);
    });
    return row;
  });
}

/** @param {number} x a fraction */
const pct = (x) => `${(100 * x).toFixed(1)}%`;

/**
 * The arms' best genomes in their held-out test worlds; null when no arm has test worlds.
 * @param {StudyResult} result
 */
export function testWorldRows(result) {
  const rows = result.arms.flatMap((a) => {
    const t = a.test;
    if (!t) return [];
    return [{
      arm: a.arm,
      runs: `${t.runs} of ${a.finished} finished`,
      lives: t.lives,
      meanAge: t.mean_age ? `${num(t.mean_age.min, 2)} / ${num(t.mean_age.median, 2)} / ${num(t.mean_age.max, 2)}` : '–',
      survived: t.survived ? `${pct(t.survived.min)} / ${pct(t.survived.median)} / ${pct(t.survived.max)}` : '–',
      allSurvived: `${t.all_survived} of ${t.runs}`,
    }];
  });
  return rows.length ? rows : null;
}

/** @param {StudyResult} result */
function testWorldTable(result) {
  const rows = testWorldRows(result);
  if (!rows) return null;
  return h('div', { class: 'table-wrap' }, h('table', { id: 'study-test' },
    h('thead', {}, h('tr', {}, ['Arm', 'Runs', 'Test lives a run', 'Test mean age (min / median / max)', 'Test lives survived (min / median / max)', 'Runs surviving every test life'].map((c) => h('th', {}, c)))),
    h('tbody', {}, rows.map((r) => h('tr', { dataset: { arm: r.arm } },
      h('td', { class: 'mono' }, r.arm), h('td', {}, r.runs), h('td', {}, r.lives), h('td', {}, r.meanAge),
      h('td', {}, r.survived), h('td', {}, r.allSurvived))))),
  h('p', { class: 'muted small' }, 'Each run\'s best genome (by training fitness) at its last generation, in the arm\'s held-out test worlds; arms without test worlds are left out.'));
}

/** @param {StudyResult} result */
function rateBars(result) {
  // One row per arm: a bar for the rate, a whisker for the Wilson interval, on a 0-100% axis.
  return h('div', { class: 'study-bars', id: 'study-bars' },
    result.arms.map((a) => {
      const [lo, hi] = a.wilson_95;
      return h('div', { class: 'study-bar-row', dataset: { arm: a.arm } },
        h('span', { class: 'study-bar-label mono' }, a.arm),
        h('div', { class: 'study-bar-track', title: `${a.solved} of ${a.finished} solved; 95% interval ${(lo * 100).toFixed(0)}%–${(hi * 100).toFixed(0)}%` },
          h('div', { class: 'study-bar-fill', style: `width: ${(a.rate * 100).toFixed(2)}%` }),
          h('div', { class: 'study-bar-ci', style: `left: ${(lo * 100).toFixed(2)}%; width: ${((hi - lo) * 100).toFixed(2)}%` })),
        h('span', { class: 'study-bar-value small' },
          `${a.solved}/${a.finished} (${(a.rate * 100).toFixed(0)}%, ${(lo * 100).toFixed(0)}–${(hi * 100).toFixed(0)}%)`,
          a.finished < a.planned ? ` · ${a.planned - a.finished} to go` : ''));
    }));
}

/**
 * @param {StudyResult} result
 * @param {RunRow[]} runs
 * @param {number} maxGenerations
 */
function generationDots(result, runs, maxGenerations) {
  // Each solved run is a dot at its generation to solution, one line per arm.
  const max = Math.max(1, maxGenerations || Math.max(1, ...runs.map((r) => r.generations)));
  return h('div', { class: 'study-bars', id: 'study-generations' },
    result.arms.map((a) => {
      const solved = runs.filter((r) => r.arm === a.arm && r.solved);
      const g = a.generations_to_solution;
      return h('div', { class: 'study-bar-row', dataset: { arm: a.arm } },
        h('span', { class: 'study-bar-label mono' }, a.arm),
        h('div', { class: 'study-bar-track' },
          solved.map((r) => h('span', { class: 'study-dot', title: `seed ${r.seed}: ${r.generations} generations`, style: `left: ${(100 * r.generations / max).toFixed(2)}%` }))),
        h('span', { class: 'study-bar-value small' }, g ? `min ${num(g.min)} · median ${num(g.median)} · max ${num(g.max)}` : 'none solved'));
    }),
    h('p', { class: 'muted small' }, `generations to solution, 0 to ${max}`));
}

/**
 * The run table's columns; the test ones only when some arm has test worlds.
 * @param {boolean} tests
 * @param {(run: RunRow) => number | undefined} jobId the job's id of a run (runs.csv names its index)
 */
export function runColumns(tests, jobId) {
  /** @type {Array<{key: string, label: string, num?: boolean, className?: string, value: (r: RunRow) => any, cell: (r: RunRow) => any}>} */
  const cols = [
    { key: 'arm', label: 'Arm', className: 'mono', value: (r) => r.arm, cell: (r) => r.arm },
    { key: 'job', label: 'Job', num: true, value: (r) => jobId(r), cell: (r) => h('a', { href: `#/jobs/${jobId(r)}` }, `#${jobId(r)}`) },
    { key: 'run', label: 'Run', num: true, value: (r) => r.run, cell: (r) => String(r.run) },
    { key: 'seed', label: 'Seed', num: true, value: (r) => r.seed, cell: (r) => String(r.seed) },
    { key: 'solved', label: 'Solved', value: (r) => (r.solved ? 1 : 0), cell: (r) => (r.solved ? 'yes' : 'no') },
    { key: 'generations', label: 'Generations', num: true, value: (r) => r.generations, cell: (r) => String(r.generations) },
    { key: 'best', label: 'Best age', num: true, value: (r) => r.best, cell: (r) => String(r.best) },
    { key: 'mean', label: 'Mean age', num: true, value: (r) => r.mean, cell: (r) => num(r.mean) },
  ];
  if (tests) {
    cols.push(
      { key: 'test_mean', label: 'Test mean age', num: true, className: 'test-mean', value: (r) => r.test_mean, cell: (r) => (r.test_mean == null ? '–' : num(r.test_mean, 2)) },
      { key: 'test_survived', label: 'Test survived', num: true, className: 'test-survived', value: (r) => r.test_survived, cell: (r) => (r.test_survived == null ? '–' : pct(r.test_survived)) });
  }
  return cols;
}

/**
 * @param {HTMLElement} root
 * @param {number} id
 * @param {(id: number) => Curves} [makeCurves] the learning curves per arm
 */
export function mountStudy(root, id, makeCurves) {
  let alive = true;
  /** @type {ReturnType<typeof setTimeout> | null} */
  let timer = null;
  /** @type {Study | null} */
  let study = null;
  const curves = makeCurves ? makeCurves(id) : null;
  const compareLink = h('a', { class: 'button', id: 'study-compare', href: '#/compare', title: 'every run of the study’s jobs on one chart' }, 'Compare the arms…');
  /** @type {SortableTable | null} */
  let runsTable = null;
  let runsTests = null;
  const runsBox = h('div', { class: 'table-wrap' });
  const metadataText = h('pre', { class: 'mono config', id: 'study-metadata-json' });
  const metadataBox = h('details', { id: 'study-metadata', hidden: true }, h('summary', {}, 'Metadata'), metadataText);
  const title = h('h1', { id: 'study-title' }, `Study #${id}`);
  const badge = h('span', { id: 'study-status' });
  const meta = h('p', { class: 'muted small', id: 'study-meta' });
  const message = h('p', { class: 'form-error', id: 'study-message', role: 'alert' });
  const cancelBtn = h('button', { type: 'button', id: 'study-cancel', class: 'danger', onclick: cancel }, 'Cancel');
  const deleteBtn = h('button', { type: 'button', id: 'study-delete', class: 'danger', onclick: remove }, 'Delete');
  const csvLink = h('a', { class: 'button', id: 'study-csv', href: '#' , onclick: downloadCsv }, 'Result CSV');
  const rates = h('div');
  const generations = h('div');
  const verdict = h('p', { id: 'study-verdict' });
  const testWorlds = h('div');
  const testCard = h('section', { class: 'card', id: 'study-test-card', hidden: true }, h('h2', {}, 'Held-out test worlds'), testWorlds);

  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('div', { class: 'title-line' }, title, badge),
        h('div', { class: 'actions' }, cancelBtn, deleteBtn, compareLink, csvLink)),
      meta, metadataBox, message),
    curves ? h('section', { class: 'card', id: 'study-curves-card' }, h('h2', {}, 'Learning curves per arm'), curves.el) : null,
    h('section', { class: 'card' }, h('h2', {}, 'Solve rate with its 95% interval'), rates, verdict),
    h('section', { class: 'card' }, h('h2', {}, 'Generations to solution'), generations),
    testCard,
    h('section', { class: 'card' }, h('h2', {}, 'Every run'), runsBox));

  async function refresh() {
    try {
      study = await api.study(id);
      const runsText = await api.studyCsv(id, 'runs');
      if (!alive) return;
      render(study, parseRunsCsv(runsText));
      message.textContent = '';
    } catch (e) {
      if (alive) message.textContent = e.message;
    }
    if (alive && (!study || ACTIVE.includes(study.status))) timer = setTimeout(refresh, POLL_MS);
  }

  /**
   * @param {Study} s
   * @param {RunRow[]} runs
   */
  function render(s, runs) {
    title.textContent = `Study #${s.id}: ${s.name}`;
    badge.replaceChildren(statusBadge(s.status));
    const r = s.result;
    meta.textContent = `${r.runs_finished} of ${r.runs_planned} runs finished · ${s.jobs.length} jobs · ${s.definition.variants ? Object.keys(s.definition.variants).length : 0} variants`;
    cancelBtn.hidden = !ACTIVE.includes(s.status);
    deleteBtn.hidden = ACTIVE.includes(s.status);
    const maxGen = s.plan && s.plan.jobs && s.plan.jobs[0] && s.plan.jobs[0].config ? s.plan.jobs[0].config.ga.max_generations : 0;
    rates.replaceChildren(rateBars(r));
    generations.replaceChildren(generationDots(r, runs, maxGen));
    verdict.textContent = r.verdict && r.verdict.text ? r.verdict.text : '';
    const table = testWorldTable(r);
    testCard.hidden = !table;
    testWorlds.replaceChildren(...(table ? [table] : []));
    // Test columns only when some arm has test worlds; a run without them shows a dash there.
    const tests = r.arms.some((a) => a.test);
    const jobIds = new Map(s.jobs.map((j) => [j.job, j.id]));
    if (!runsTable || runsTests !== tests) {
      runsTests = tests;
      runsTable = new SortableTable(runColumns(tests, (run) => jobIds.get(run.job)), {
        id: 'study-runs-table', className: 'summary',
        rowKey: (/** @type {RunRow} */ run) => `${run.job}.${run.run}`,
        rowAttrs: (/** @type {RunRow} */ run) => ({ class: run.solved ? 'solved' : '', dataset: { arm: run.arm, job: run.job, run: run.run } }),
      });
      runsTable.body.id = 'study-runs';
      runsBox.replaceChildren(runsTable.el);
    }
    runsTable.set(runs);
    compareLink.href = `#/compare?runs=${s.jobs.map((j) => j.id).join(',')}`;
    if (curves) curves.update(s);
    const tags = s.tags;
    meta.dataset.tags = tags ? tags.join(',') : '';
    if (tags && tags.length) meta.append(` · tags: ${tags.join(', ')}`);
    // The study's own metadata (kept and shown, never read: docs/api.md).
    metadataBox.hidden = !s.metadata || !Object.keys(s.metadata).length;
    metadataText.textContent = s.metadata ? JSON.stringify(s.metadata, null, 2) : '';
  }

  async function cancel() {
    if (!confirm(`Cancel study #${id}? Every job of it not finished stops where it is.`)) return;
    try { await api.cancelStudy(id); } catch (e) { message.textContent = e.message; }
    if (timer) clearTimeout(timer);
    refresh();
  }

  async function remove() {
    if (!confirm(`Delete study #${id} and all its jobs?`)) return;
    try {
      await api.removeStudy(id);
      location.hash = '#/';
    } catch (e) { message.textContent = e.message; }
  }

  async function downloadCsv(ev) {
    ev.preventDefault();
    download(`study-${id}.csv`, await api.studyCsv(id, 'result'), 'text/csv');
  }

  refresh();
  return () => { alive = false; if (timer) clearTimeout(timer); if (curves) curves.destroy(); };
}

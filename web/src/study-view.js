// A study's page: its variants (arms) side by side — the solve rate with its Wilson 95% interval
// as bars, the distribution of generations to solution, the verdict, and for arms with held-out
// test worlds their best genomes' figures there — and a table of every run linking to its job.
// Refreshed every few seconds while the study runs (the result is live).
import { api } from './api.js';
import { h, num, statusBadge, download } from './dom.js';

/**
 * The answers' types, from docs/openapi.yaml (npm run typecheck checks this file against them).
 * @typedef {import('./api-types').Schemas['Study']} Study
 * @typedef {import('./api-types').Schemas['StudyResult']} StudyResult
 * @typedef {Record<string, any>} RunRow a row of runs.csv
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

export function mountStudy(root, id) {
  let alive = true;
  let timer = null;
  let study = null;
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
  const runsHead = h('tr', {});
  const runsBody = h('tbody', { id: 'study-runs' });

  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('div', { class: 'title-line' }, title, badge),
        h('div', { class: 'actions' }, cancelBtn, deleteBtn, csvLink)),
      meta, message),
    h('section', { class: 'card' }, h('h2', {}, 'Solve rate with its 95% interval'), rates, verdict),
    h('section', { class: 'card' }, h('h2', {}, 'Generations to solution'), generations),
    testCard,
    h('section', { class: 'card' }, h('h2', {}, 'Every run'),
      h('div', { class: 'table-wrap' }, h('table', {},
        h('thead', {}, runsHead),
        runsBody))));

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
    const columns = ['Arm', 'Job', 'Run', 'Seed', 'Solved', 'Generations', 'Best age', 'Mean age'];
    if (tests) columns.push('Test mean age', 'Test survived');
    runsHead.replaceChildren(...columns.map((c) => h('th', {}, c)));
    const jobIds = new Map(s.jobs.map((j) => [j.job, j.id]));
    runsBody.replaceChildren(...runs.map((run) => {
      const jobId = jobIds.get(run.job);
      return h('tr', { class: run.solved ? 'solved' : '' },
        h('td', { class: 'mono' }, run.arm),
        h('td', {}, h('a', { href: `#/jobs/${jobId}` }, `#${jobId}`)),
        h('td', {}, run.run), h('td', {}, run.seed), h('td', {}, run.solved ? 'yes' : 'no'),
        h('td', {}, run.generations), h('td', {}, run.best), h('td', {}, num(run.mean)),
        ...(tests ? [h('td', { class: 'test-mean' }, run.test_mean == null ? '–' : num(run.test_mean, 2)),
          h('td', { class: 'test-survived' }, run.test_survived == null ? '–' : pct(run.test_survived))] : []));
    }));
  }

  async function cancel() {
    try { await api.cancelStudy(id); } catch (e) { message.textContent = e.message; }
    clearTimeout(timer);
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
  return () => { alive = false; clearTimeout(timer); };
}

// A study's page: its variants (arms) side by side — the solve rate with its Wilson 95% interval
// as bars, the distribution of generations to solution, the verdict — and a table of every run
// linking to its job. Refreshed every few seconds while the study runs (the result is live).
import { api, request } from './api.js';
import { h, num, statusBadge, download } from './dom.js';

const ACTIVE = ['queued', 'running'];
const POLL_MS = 2000;

/** runs.csv (arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms) as objects. */
export function parseRunsCsv(text) {
  const [head, ...lines] = text.trim().split('\n');
  const keys = head.split(',');
  return lines.filter(Boolean).map((line) => {
    const cells = line.split(',');
    const row = {};
    keys.forEach((k, i) => { row[k] = k === 'arm' ? cells[i] : k === 'solved' ? cells[i] === 'true' || cells[i] === '1' : Number(cells[i]); });
    return row;
  });
}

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
  const runsBody = h('tbody', { id: 'study-runs' });

  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('div', { class: 'title-line' }, title, badge),
        h('div', { class: 'actions' }, cancelBtn, deleteBtn, csvLink)),
      meta, message),
    h('section', { class: 'card' }, h('h2', {}, 'Solve rate with its 95% interval'), rates, verdict),
    h('section', { class: 'card' }, h('h2', {}, 'Generations to solution'), generations),
    h('section', { class: 'card' }, h('h2', {}, 'Every run'),
      h('div', { class: 'table-wrap' }, h('table', {},
        h('thead', {}, h('tr', {}, ['Arm', 'Job', 'Run', 'Seed', 'Solved', 'Generations', 'Best age', 'Mean age'].map((c) => h('th', {}, c)))),
        runsBody))));

  async function refresh() {
    try {
      study = await api.study(id);
      const runsText = await (await request('GET', `/studies/${id}/runs.csv`, undefined, { raw: true })).text();
      if (!alive) return;
      render(study, parseRunsCsv(runsText));
      message.textContent = '';
    } catch (e) {
      if (alive) message.textContent = e.message;
    }
    if (alive && (!study || ACTIVE.includes(study.status))) timer = setTimeout(refresh, POLL_MS);
  }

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
    const jobIds = new Map(s.jobs.map((j) => [j.job, j.id]));
    runsBody.replaceChildren(...runs.map((run) => {
      const jobId = jobIds.get(run.job);
      return h('tr', { class: run.solved ? 'solved' : '' },
        h('td', { class: 'mono' }, run.arm),
        h('td', {}, h('a', { href: `#/jobs/${jobId}` }, `#${jobId}`)),
        h('td', {}, run.run), h('td', {}, run.seed), h('td', {}, run.solved ? 'yes' : 'no'),
        h('td', {}, run.generations), h('td', {}, run.best), h('td', {}, num(run.mean)));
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
    const res = await request('GET', `/studies/${id}/result.csv`, undefined, { raw: true });
    download(`study-${id}.csv`, await res.text(), 'text/csv');
  }

  refresh();
  return () => { alive = false; clearTimeout(timer); };
}

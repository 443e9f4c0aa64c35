// A job's page: status and actions, the charts of best and mean age per generation and run
// (from the event stream: its replay of the history, then live while the job is active),
// the Table-2-style summary, downloads, and the replay of the best agent or of a pasted or
// uploaded genome in the job's world, with the network's activations.
//
// States it shows as they are: queued (position, no "live" over an empty chart), running with
// no generation yet, done, deleted (no actions, no downloads), and "daemon unreachable" (the
// status is then unknown: the last known one is kept in the badge's title).
//
// A finished job may be extended (POST .../extend, here or elsewhere): its event log then goes
// on past its `end`. The page keeps its stream open past the end (job-stream.js `pastEnd`) of a
// job it followed live, or of a finished one that could be extended, so an extension shows as
// it happens: running again, then the new generations.
import { api, ApiError, jobHistory } from './api.js';
import { followJob } from './job-stream.js';
import { bestTestSurvived, ceilingParts } from './senses.js';
import { h, toDate, ago, duration, num, download, statusBadge } from './dom.js';
import { ChartGroup, runColor } from './charts.js';
import { Replay } from './replay-view.js';
import { evaluateChoice, worldChoices } from './replay-worlds.js';
import { progressBars, maxGenerations, displayStatus, isRunDone, isSolved, extendable } from './progress.js';
import { SortableTable, solvedSummary } from './table.js';
import { isDown, onConnection, check as checkConnection } from './connection.js';
import { StatsStore } from './stats-store.js';
import { varyForm } from './vary-form.js';

const FIELDS = ['run', 'generation', 'best', 'mean', 'min', 'median', 'std', 'solved', 'agent_steps', 'elapsed_ms'];
const ACTIVE = ['queued', 'running'];
const POLL_MS = 3000;

export function toCsv(records) {
  const lines = [FIELDS.join(',')];
  for (const r of records) lines.push(FIELDS.map((f) => (r[f] === undefined || r[f] === null ? '' : r[f])).join(','));
  return lines.join('\n') + '\n';
}

// The last state the daemon gave of each job opened, for the page's life: a job opened while
// the daemon does not answer shows it (as "status unknown") instead of nothing.
const lastKnown = new Map();

export function mountJob(root, id) {
  let alive = true;
  let job = lastKnown.get(id) ? structuredClone(lastKnown.get(id)) : null;
  let deleted = false;
  let source = null;
  let ended = false;
  let pollTimer = null;
  let renderQueued = false;
  let statusTimer = null;
  let streamOpen = false;
  let watching = false; // a stream is open (or EventSource reconnects it), past the end or not
  let lastEventId = null; // of a finished job's history read whole
  const stats = new StatsStore();

  const title = h('h1', { id: 'job-title' }, `Job #${id}`);
  const badge = h('span', { id: 'job-status' });
  const meta = h('p', { class: 'muted small', id: 'job-meta' });
  const progress = h('div', { id: 'job-progress' });
  // A job with test worlds: its best genome's held-out survival against the ceiling.
  const ceilingLine = h('p', { class: 'small ceiling-line', id: 'job-ceiling', hidden: true });
  let ceiling = null;
  let ceilingAsked = false;
  const message = h('p', { class: 'form-error', id: 'job-message', role: 'alert' });
  const cancelBtn = h('button', { type: 'button', id: 'job-cancel', class: 'danger', onclick: cancel, hidden: true }, 'Cancel');
  const deleteBtn = h('button', { type: 'button', id: 'job-delete', class: 'danger', onclick: remove, hidden: true }, 'Delete');
  const againLink = h('a', { class: 'button', href: `#/new?from=${id}`, id: 'job-again' }, 'Run again…');
  const compareLink = h('a', { class: 'button', href: `#/compare?runs=${id}`, id: 'job-compare', title: 'overlay this job’s runs with runs of other jobs' }, 'Compare…');
  // Extend a finished job to more generations: a small form under the head, errors by field.
  const extendBtn = h('button', { type: 'button', id: 'job-extend', hidden: true, title: 'go on from the checkpoints to a higher max_generations', onclick: () => showExtend(true) }, 'Extend…');
  const extendInput = h('input', { type: 'number', id: 'extend-max', min: 1, step: 1, 'aria-label': 'New max_generations' });
  const extendErr = h('p', { class: 'field-error', id: 'extend-error', role: 'alert' });
  // novalidate: the daemon checks the value and names the field, the same words as everywhere.
  const extendForm = h('form', { id: 'job-extend-form', class: 'extend-form', hidden: true, novalidate: true, onsubmit: (ev) => { ev.preventDefault(); extend(); } },
    h('label', { for: 'extend-max' }, 'Extend to max_generations '), extendInput,
    h('button', { type: 'submit', class: 'primary', id: 'extend-submit' }, 'Extend'),
    h('button', { type: 'button', id: 'extend-close', onclick: () => showExtend(false) }, 'Close'),
    extendErr);
  const dlGenome = h('button', { type: 'button', id: 'dl-genome', onclick: downloadGenome }, 'Best genome');
  const dlCsv = h('button', { type: 'button', id: 'dl-csv', onclick: () => downloadStats('csv') }, 'Stats CSV');
  const dlJson = h('button', { type: 'button', id: 'dl-json', onclick: () => downloadStats('json') }, 'Stats JSON');
  const downloads = h('div', { class: 'downloads', id: 'job-downloads' }, h('span', { class: 'muted small' }, 'Download: '), dlGenome, dlCsv, dlJson);
  const liveNote = h('span', { class: 'muted small', id: 'live-note' }, '');
  const group = new ChartGroup({ name: `job-${id}` });
  const replay = new Replay();
  const replayMsg = h('p', { class: 'muted small', id: 'replay-msg' }, 'Load the best agent’s life, or paste a genome file.');
  const replayBestBtn = h('button', { type: 'button', class: 'primary', id: 'replay-best', onclick: replayBest }, 'Replay best agent');
  // With several worlds (training and held-out test worlds): which one the best agent lives in.
  let worlds = [];
  const worldSel = h('select', { id: 'replay-world', 'aria-label': 'World to replay in', hidden: true, onchange: () => { if (!replay.el.hidden) (shownRun === null ? replayBest() : replayRun(shownRun)); } });
  let shownRun = null; // the run whose best agent the replay shows (null: the job's best)
  const genomeText = h('textarea', { id: 'genome-text', rows: 4, class: 'mono', placeholder: '{"format": "ala-genome", "version": 1, ...}', spellcheck: false });
  const genomeFile = h('input', { type: 'file', id: 'genome-file', accept: '.json,application/json', onchange: loadFile });
  const genomeErr = h('p', { class: 'field-error', id: 'genome-error', role: 'alert' });

  const runOf = (run) => ((job && job.runs) || []).find((r) => r.run === run) || { run };
  const summary = new SortableTable([
    { key: 'run', label: 'Run', num: false, value: (r) => r.run, cell: (r) => h('span', {}, h('span', { class: 'swatch', style: `background:${runColor(r.run)}` }), String(r.run)) },
    { key: 'seed', label: 'Seed', num: true, value: (r) => r.seed, cell: (r) => h('span', { class: 'mono' }, r.seed ?? '–') },
    { key: 'status', label: 'Status', value: (r) => r.status, cell: (r) => (r.status ? statusBadge(isDown() ? 'unknown' : r.status) : '–') },
    { key: 'time', label: 'Running time', num: true, title: 'sort by running time: the run’s wall time where the daemon reports it, else the sum of its generations’ elapsed_ms', value: (r) => r.ms || null, cell: (r) => (r.ms ? duration(r.ms) : '–') },
    { key: 'generations', label: 'Generations', num: true, value: (r) => r.generations, cell: (r) => r.generations ?? '–' },
    { key: 'mean', label: 'Mean age', num: true, value: (r) => r.mean, cell: (r) => num(r.mean, 1) },
    { key: 'best', label: 'Best age', num: true, value: (r) => (Number.isFinite(r.best) ? r.best : null), cell: (r) => (Number.isFinite(r.best) ? String(r.best) : '–') },
    { key: 'solved', label: 'Solved', value: (r) => (r.solved ? 1 : 0), cell: (r) => (r.solved ? h('span', { class: 'badge s-completed' }, 'yes') : 'no') },
    { key: 'genome', label: 'Best genome', cell: (r) => (Number.isFinite(r.best) && !deleted
      ? h('span', { class: 'row-actions' },
        h('button', { type: 'button', class: 'small', title: `Replay run ${r.run}'s best agent`, onclick: () => replayRun(r.run) }, 'replay'),
        h('button', { type: 'button', class: 'small', title: `Download run ${r.run}'s best genome`, onclick: () => downloadRunGenome(r.run) }, 'download'))
      : '–') },
  ], { id: 'summary-table', className: 'summary', rowAttrs: (r) => ({ dataset: { run: r.run } }) });

  const head = h('section', { class: 'card', id: 'job-head' },
    h('div', { class: 'card-head' },
      h('div', { class: 'title-line' }, title, badge),
      h('div', { class: 'actions' }, cancelBtn, extendBtn, deleteBtn, compareLink, againLink)),
    meta, progress, ceilingLine, message, extendForm, downloads);
  const body = [
    h('section', { class: 'card', id: 'charts-card' },
      h('div', { class: 'card-head' }, h('h2', {}, 'Age per generation'), liveNote),
      group.el),
    h('section', { class: 'card' },
      h('h2', {}, 'Summary'),
      h('div', { class: 'table-wrap' }, summary.el)),
    h('section', { class: 'card', id: 'replay-card' },
      h('div', { class: 'card-head' }, h('h2', {}, 'Replay'), h('div', { class: 'actions' }, worldSel, replayBestBtn)),
      replayMsg,
      replay.el,
      h('details', { class: 'genome-input' },
        h('summary', {}, 'Replay a genome file in this job’s world'),
        h('div', { class: 'field wide' },
          h('label', { for: 'genome-text' }, 'Paste a genome file (SPEC section 10) or choose one'),
          genomeText,
          h('div', { class: 'row' }, genomeFile, h('button', { type: 'button', id: 'genome-evaluate', class: 'primary', onclick: evaluateGenome }, 'Evaluate and replay')),
          genomeErr))),
    h('section', { class: 'card' },
      h('details', {}, h('summary', {}, 'Configuration'), h('pre', { class: 'mono config', id: 'job-config' }, ''))),
  ];
  root.append(head, ...body);
  replay.el.hidden = true;
  const offConnection = onConnection(() => { if (alive) { renderJob(); renderLive(); } });

  function scheduleRender() {
    if (renderQueued) return;
    renderQueued = true;
    setTimeout(() => { renderQueued = false; if (alive) renderStats(); }, 250);
  }

  function runIds() {
    const ids = new Set(((job && job.runs) || []).map((r) => r.run));
    for (const run of stats.byRun.keys()) ids.add(run);
    return [...ids].sort((a, b) => a - b);
  }

  function renderStats() {
    group.setConfig(job && job.config);
    group.setSeries(runIds().map((run) => ({
      id: `${id}.${run}`,
      label: `run ${run}`,
      color: runColor(run),
      recs: stats.byRun.get(run) || [],
      ended: isRunDone(runOf(run)),
    })));
    renderEmpty();
    // The stream is ahead of the last job poll: move the progress bars along with it.
    if (job && Array.isArray(job.runs)) {
      for (const r of job.runs) {
        const last = stats.lastOf(r.run);
        if (last && last.generation > (r.generation || 0)) {
          r.generation = last.generation;
          if (!Number.isFinite(r.best) || last.best > r.best) r.best = last.best;
        }
      }
      progress.replaceChildren(progressBars(job));
    }
    renderSummary();
    renderCeiling();
  }

  const hasTestWorlds = () => Array.isArray(job?.config?.test_worlds) && job.config.test_worlds.length > 0;

  /** Asks the ceiling of the test worlds once (the daemon keeps it: a job never changes). */
  async function askCeiling() {
    if (ceilingAsked || deleted || !hasTestWorlds()) return;
    ceilingAsked = true;
    try {
      ceiling = await api.ceiling(id);
    } catch (e) {
      // Unanswered (the daemon is down): ask again on a later render; a refusal stays.
      if (!(e instanceof ApiError) || e.status === 0) ceilingAsked = false;
      return;
    }
    if (!alive || deleted) return;
    const lines = [{ value: ceiling.fraction, label: `ceiling ${Math.round(ceiling.fraction * 100)}%` }];
    if (ceiling.blind) lines.push({ value: ceiling.blind.fraction, label: `paper’s senses at most ${Math.round(ceiling.blind.fraction * 100)}%`, dash: [2, 3], color: '--muted' });
    group.setLines('test_survived', lines);
    renderCeiling();
  }

  function renderCeiling() {
    if (!hasTestWorlds() || deleted) { ceilingLine.hidden = true; return; }
    const best = bestTestSurvived(job.best_run, (run) => stats.lastOf(run));
    const parts = ceilingParts(best ? best.value : null, ceiling);
    ceilingLine.hidden = parts.length === 0;
    ceilingLine.replaceChildren(...parts.flatMap((p, i) => [...(i ? [' · '] : []), h('span', { dataset: { part: p.key } }, p.text)]));
    if (best) ceilingLine.firstChild.title = `the test worlds survived by run ${best.run}’s best genome at generation ${best.generation} (the job’s best run)`;
    ceilingLine.dataset.survived = best ? String(best.value) : '';
    ceilingLine.dataset.ceiling = ceiling ? String(ceiling.fraction) : '';
    ceilingLine.dataset.blind = ceiling && ceiling.blind ? String(ceiling.blind.fraction) : '';
  }

  function renderEmpty() {
    if (stats.count > 0 || !job) { group.setEmpty(null); return; }
    if (job.status === 'queued') group.setEmpty(`Queued${job.queue_position != null ? ` (position ${job.queue_position})` : ''}: the charts start with the job’s first generation.`);
    else if (ACTIVE.includes(job.status)) group.setEmpty('Running: waiting for the first generation…');
    else group.setEmpty(`This job was ${job.status} before its first generation: there is nothing to chart.`);
  }

  function summaryRows() {
    return runIds().map((run) => {
      const r = runOf(run);
      const recs = stats.byRun.get(run) || [];
      const last = stats.lastOf(run);
      // Running time: the run's wall time when the API gives it, else the sum of its
      // generations' elapsed_ms (the time spent evolving, without the daemon's own work).
      let ms = 0;
      for (const x of recs) if (x && Number.isFinite(x.elapsed_ms)) ms += x.elapsed_ms;
      const started = toDate(r.started_at);
      const finished = toDate(r.finished_at);
      if (Number.isFinite(r.wall_ms)) ms = r.wall_ms;
      else if (started) ms = (finished || new Date()) - started;
      let best = Number.isFinite(r.best) ? r.best : -Infinity;
      for (const x of recs) if (x && x.best > best) best = x.best;
      const maxAge = job?.config?.agent?.max_age ?? 500;
      return {
        run, seed: r.seed, status: r.status, ms,
        generations: last ? last.generation : r.generation,
        mean: last ? last.mean : r.mean,
        best: Number.isFinite(best) ? best : null,
        solved: isSolved(r) || Boolean(last && last.best >= maxAge),
      };
    });
  }

  function renderSummary() {
    const rows = summaryRows();
    const s = solvedSummary(rows);
    summary.set(rows, rows.length ? h('tr', { class: 'summary-row', id: 'summary-footer', dataset: { solved: s.solved, total: s.total, median: s.median ?? '' } },
      h('td', { colSpan: 9, 'data-label': 'All runs' }, s.text)) : null);
  }

  function renderLive() {
    liveNote.classList.remove('live', 'neutral');
    if (deleted || !job) { liveNote.textContent = ''; return; }
    if (isDown()) { liveNote.textContent = 'daemon unreachable, retrying…'; liveNote.classList.add('neutral'); return; }
    if (job.status === 'queued') { liveNote.textContent = 'queued: nothing to stream yet'; liveNote.classList.add('neutral'); return; }
    if (job.status === 'running' && streamOpen) { liveNote.textContent = '● live'; liveNote.classList.add('live'); return; }
    if (ACTIVE.includes(job.status) && !ended) { liveNote.textContent = 'connecting…'; liveNote.classList.add('neutral'); return; }
    liveNote.textContent = '';
  }

  let varyAdded = false;
  function renderJob() {
    if (!job || deleted) return;
    if (!varyAdded) {
      // Once the configuration is known: the study this job belongs to, and the form that
      // starts a new study from it.
      varyAdded = true;
      const head = root.querySelector('section.card');
      if (job.study) head.append(h('p', { class: 'small', id: 'job-study' }, 'Part of ', h('a', { href: `#/studies/${job.study.id}` }, `study #${job.study.id} (${job.study.study})`), `, variant ${job.study.variant}`));
      head.after(varyForm(job));
    }
    const name = job.name || (job.config && job.config.name) || '';
    title.textContent = `Job #${job.id}${name ? ' · ' + name : ''}`;
    document.title = `${title.textContent} — ALA`;
    if (isDown()) {
      const b = statusBadge('unknown');
      b.textContent = 'status unknown';
      b.title = `The daemon does not answer; last known status: ${displayStatus(job)}`;
      badge.replaceChildren(b);
    } else {
      const shown = displayStatus(job);
      const b = statusBadge(shown);
      if (shown === 'waiting') b.title = 'The job is running, but none of its runs is: they wait in the queue for a worker (the daemon may be restarting).';
      badge.replaceChildren(b);
    }
    head.classList.toggle('stale', isDown());
    const created = toDate(job.created_at ?? job.submitted_at);
    const started = toDate(job.started_at);
    const finished = toDate(job.finished_at ?? job.completed_at);
    const bits = [`created ${ago(created)}`];
    if (job.status === 'queued' && job.queue_position != null) bits.push(`queue position ${job.queue_position}`);
    if (started) bits.push(`ran ${duration((finished || new Date()) - started)}`);
    bits.push(`${(job.config && job.config.runs) || (job.runs || []).length} runs · population ${job.config?.ga?.population ?? '?'} · up to ${maxGenerations(job)} generations`);
    meta.textContent = bits.join(' · ');
    if (job.status === 'failed' && job.error) message.textContent = `The job failed: ${job.error}`;
    progress.replaceChildren(progressBars(job));
    const active = ACTIVE.includes(job.status);
    cancelBtn.hidden = !active;
    deleteBtn.hidden = active;
    extendBtn.hidden = !extendable(job);
    if (extendBtn.hidden) extendForm.hidden = true;
    // Nothing to download or replay before the first generation.
    const anything = Number.isFinite(job.best) || stats.count > 0;
    downloads.hidden = !anything;
    replayBestBtn.disabled = !anything;
    // While the daemon does not answer, nothing that needs it can be done (issue 29, point 10).
    const down = isDown();
    for (const btn of [cancelBtn, deleteBtn, extendBtn, dlGenome, dlCsv, dlJson, replayBestBtn]) {
      if (down && btn.dataset.upTitle === undefined) { btn.dataset.upTitle = btn.title; btn.title = 'the daemon does not answer'; }
      else if (!down && btn.dataset.upTitle !== undefined) { btn.title = btn.dataset.upTitle; delete btn.dataset.upTitle; }
      if (down) btn.disabled = true;
    }
    if (!down) { for (const btn of [cancelBtn, deleteBtn, extendBtn, dlGenome, dlCsv, dlJson]) btn.disabled = false; }
    compareLink.href = `#/compare?runs=${((job.runs || []).map((r) => `${job.id}.${r.run}`).join(',')) || job.id}`;
    document.getElementById('job-config').textContent = JSON.stringify(job.config, null, 2);
    const choices = worldChoices(job.config);
    if (choices.map((c) => c.key).join() !== worlds.map((c) => c.key).join()) {
      worlds = choices;
      worldSel.replaceChildren(...choices.map((c) => h('option', { value: c.key }, c.label)));
      worldSel.hidden = choices.length < 2;
    }
    renderSummary();
    renderEmpty();
    renderLive();
    askCeiling();
    renderCeiling();
  }

  /** The job is gone (deleted here or elsewhere): say so, offer nothing that needs it. */
  function showDeleted() {
    deleted = true;
    stop();
    replay.destroy();
    group.destroy();
    document.title = `Job #${id} — ALA`;
    root.replaceChildren(h('section', { class: 'card', id: 'job-deleted' },
      h('div', { class: 'card-head' }, h('div', { class: 'title-line' }, h('h1', { id: 'job-title' }, `Job #${id}`), h('span', { id: 'job-status' }, h('span', { class: 'badge s-deleted' }, 'deleted')))),
      h('p', {}, job ? 'This job was deleted, with its statistics and genomes.' : 'There is no such job: it was deleted, or never existed.'),
      h('div', { class: 'actions' }, job ? h('a', { class: 'button', href: `#/new?from=${id}`, id: 'job-again', hidden: true }, 'Run again…') : null,
        h('a', { class: 'button primary', href: '#/' }, 'Back to the jobs'))));
  }

  async function refreshJob() {
    try {
      const next = await api.job(id);
      if (!alive || deleted) return;
      job = next;
      lastKnown.set(id, next);
      message.textContent = '';
      renderJob();
    } catch (e) {
      if (!alive || deleted) return;
      if (e.status === 404) { showDeleted(); return; }
      if (e.status !== 0) message.textContent = `Could not load the job: ${e.message}`;
      else if (!job) meta.textContent = 'The daemon does not answer; the job shows when it does.';
      renderJob();
    }
  }

  function poll() {
    clearTimeout(pollTimer);
    pollTimer = setTimeout(async () => {
      await refreshJob();
      if (alive && job && !started) { start(); return; }
      if (alive && !deleted && !streamOpen && !ended) await catchUp();
      if (alive && !deleted && (isDown() || (job && (ACTIVE.includes(job.status) || (!streamOpen && !ended))))) poll();
    }, POLL_MS);
  }

  /** New stats from GET .../stats, run by run (a finished job, or no stream). */
  async function catchUp() {
    try {
      for (const r of (job && job.runs) || []) {
        for (;;) {
          const last = stats.lastOf(r.run);
          const have = last ? last.generation : 0;
          if (have >= (r.generation || 0)) break;
          const page = await api.stats(id, { run: r.run, after: have, limit: 10000 });
          const recs = (page && page.stats) || [];
          for (const rec of recs) stats.add(rec);
          if (recs.length < 10000) break;
        }
      }
      if (!alive) return;
      scheduleRender();
      const caughtUp = ((job && job.runs) || []).every((r) => (stats.lastOf(r.run)?.generation || 0) >= (r.generation || 0));
      if (job && !ACTIVE.includes(job.status) && caughtUp) {
        ended = true; // a finished job with every record: no stream needed
        if (source) source.close();
        renderLive();
      }
    } catch { /* the next poll tries again */ }
  }

  /**
   * The job's stream, from its start or (`after`: the id of the last event read, a finished
   * job's history already in) past its end, waiting for an extension.
   */
  function openStream(after = null) {
    if (!alive || deleted || (ended && after === null)) return;
    if (source) source.close();
    // A finished job's stream is only its history: draw once, at its end, not at every 250 ms
    // of the replay (each intermediate draw of a long job costs as much as the last one).
    let historyOnly = after === null && Boolean(job && !ACTIVE.includes(job.status));
    const load = after === null ? (window.__alaJobLoad = { job: performance.now(), first: null, end: null, records: 0, via: 'EventSource' }) : { records: 0 };
    watching = true;
    source = followJob(id, {
      after,
      pastEnd: true,
      onOpen() {
        streamOpen = true;
        refreshJob();
        renderLive();
      },
      onRecord(record) {
        if (load.first === null) load.first = performance.now();
        load.records++;
        if (stats.add(record) && !historyOnly) scheduleRender();
      },
      // Status events come in bursts (every run's, and all of them when a finished job
      // replays): one refresh of the job per burst.
      onStatus() {
        clearTimeout(statusTimer);
        statusTimer = setTimeout(() => { if (alive) refreshJob(); }, 300);
      },
      async onEnd() {
        ended = true;
        streamOpen = false;
        load.end = performance.now();
        if (historyOnly) renderStats();
        await refreshJob();
        renderStats();
        renderLive();
      },
      // The job was extended: events after its end. Running again, drawn live.
      onResume() {
        ended = false;
        historyOnly = false;
        streamOpen = true;
        clearTimeout(statusTimer);
        statusTimer = setTimeout(() => { if (alive) refreshJob(); }, 300);
        renderLive();
        poll();
      },
      onError(closed) {
        streamOpen = false;
        if (closed) watching = false;
        renderLive();
        // The daemon may have gone away: ask /livez, so the banner and the badge say so.
        checkConnection();
        if (closed && !ended && alive) {
          poll();
          setTimeout(async () => { if (alive && !ended && !deleted) { await refreshJob(); openStream(); } }, 3000);
        } else if (!ended) {
          poll();
        } else if (closed && alive && !deleted) {
          refreshJob(); // the stream past the end was refused: the job may have been deleted
        }
      },
    });
    renderLive();
  }

  function stop() {
    ended = true;
    if (source) source.close();
    clearTimeout(pollTimer);
    clearTimeout(statusTimer);
  }

  async function cancel() {
    const left = ((job && job.runs) || []).filter((r) => !isRunDone(r)).length;
    if (!confirm(`Cancel job ${id}? ${left} run${left === 1 ? '' : 's'} not finished stop where they are (their generations so far are kept; a cancelled job can be extended later).`)) return;
    cancelBtn.disabled = true;
    try {
      await api.cancel(id);
      await refreshJob();
    } catch (e) {
      message.textContent = `Cancel failed: ${e.message}`;
    } finally {
      cancelBtn.disabled = false;
    }
  }

  async function remove() {
    if (!confirm(`Delete job ${id} with all its statistics and genomes?`)) return;
    try {
      await api.remove(id);
      stop();
      location.hash = '#/';
    } catch (e) {
      message.textContent = `Delete failed: ${e.message}`;
    }
  }

  function showExtend(open) {
    extendForm.hidden = !open;
    extendErr.textContent = '';
    if (!open || !job) return;
    const max = maxGenerations(job);
    extendInput.min = String(max + 1);
    if (!extendInput.value || Number(extendInput.value) <= max) extendInput.value = String(max * 2);
    extendInput.focus();
  }

  async function extend() {
    extendErr.textContent = '';
    const value = Number(extendInput.value);
    const submit = /** @type {HTMLButtonElement} */ (document.getElementById('extend-submit'));
    submit.disabled = true;
    try {
      const next = await api.extend(id, Number.isInteger(value) && extendInput.value !== '' ? value : /** @type {any} */ (extendInput.value));
      if (!alive || deleted) return;
      job = next;
      lastKnown.set(id, next);
      extendForm.hidden = true;
      renderJob();
      // The stream past the end shows the rest; without one (it gave up), a new one from the start.
      if (!watching) { ended = false; openStream(); poll(); }
    } catch (e) {
      // The daemon names the field (max_generations); the message says what was wrong with it.
      const field = e instanceof ApiError ? e.field : null;
      extendErr.dataset.field = field || '';
      extendErr.textContent = field ? `${field}: ${e.message.replace(`${field}: `, '')}` : `Extend failed: ${e.message}`;
    } finally {
      submit.disabled = false;
    }
  }

  async function downloadGenome() {
    try {
      download(`job-${id}-best.json`, JSON.stringify(await api.best(id), null, 1));
    } catch (e) {
      message.textContent = `No best genome yet: ${e.message}`;
    }
  }

  /**
   * All the stats: the records the page holds when it has every one the job reports (the
   * stream gave them), else from the API page by page (slow when compressed: see the top).
   */
  async function fetchStats() {
    const want = ((job && job.runs) || []).reduce((n, r) => n + (r.generation || 0), 0);
    if (job && !ACTIVE.includes(job.status) && want > 0 && stats.count >= want) return stats.all();
    const out = [];
    try {
      for (const run of runIds()) {
        let after = 0;
        for (;;) {
          const page = await api.stats(id, { run, after, limit: 10000 });
          const recs = (page && page.stats) || [];
          out.push(...recs);
          if (recs.length < 10000) break;
          after = recs[recs.length - 1].generation;
        }
      }
    } catch {
      return stats.all();
    }
    return out.length >= stats.count ? out : stats.all();
  }

  async function downloadStats(kind) {
    const recs = await fetchStats();
    if (kind === 'csv') download(`job-${id}-stats.csv`, toCsv(recs), 'text/csv');
    else download(`job-${id}-stats.json`, JSON.stringify({ stats: recs }, null, 1));
  }

  function showReplay(life, genome, label, config = job && job.config) {
    replay.el.hidden = false;
    replay.load(life, config, label, genome);
    replayMsg.textContent = '';
    replay.play();
  }

  async function replayBest() {
    replayBestBtn.disabled = true;
    replayMsg.textContent = 'Loading the best agent’s life…';
    shownRun = null;
    try {
      const choice = worlds.find((c) => c.key === worldSel.value) || worlds[0];
      if (!choice || worlds.length < 2) {
        const [life, genome] = await Promise.all([api.bestLife(id), api.best(id)]);
        showReplay(life, genome, 'Best agent of the job', choice ? choice.config : job && job.config);
      } else {
        const [life, genome] = await Promise.all([api.bestLife(id, choice.test ? { test: '1', world: choice.index } : { world: choice.index }), api.best(id)]);
        showReplay(life, genome, `Best agent of the job, ${choice.label}`, choice.config);
      }
    } catch (e) {
      replayMsg.textContent = `No best agent yet: ${e.message}`;
    } finally {
      replayBestBtn.disabled = false;
    }
  }

  async function downloadRunGenome(run) {
    try {
      download(`job-${id}-run-${run}-best.json`, JSON.stringify(await api.runBest(id, run), null, 1));
    } catch (e) {
      message.textContent = `No best genome for run ${run} yet: ${e.message}`;
    }
  }

  /** A run's best agent: its genome from the API, evaluated in the world the picker names. */
  async function replayRun(run) {
    replayMsg.textContent = `Loading run ${run}’s best agent…`;
    try {
      const genome = await api.runBest(id, run);
      const choice = worlds.find((c) => c.key === worldSel.value) || worlds[0];
      if (!choice || worlds.length < 2 || !job) {
        const life = await api.evaluate(genome, job && job.config);
        showReplay(life, genome, `Best agent of run ${run}`);
      } else {
        const how = evaluateChoice(job.config, choice);
        const life = how.pick(await api.evaluate(genome, how.config, how.worlds));
        showReplay(life, genome, `Best agent of run ${run}, ${choice.label}`, choice.config);
      }
      shownRun = run;
      document.getElementById('replay-card').scrollIntoView({ block: 'start', behavior: 'smooth' });
    } catch (e) {
      replayMsg.textContent = `Could not replay run ${run}: ${e.message}`;
    }
  }

  async function loadFile() {
    const f = genomeFile.files && genomeFile.files[0];
    if (f) genomeText.value = await f.text();
  }

  async function evaluateGenome() {
    genomeErr.textContent = '';
    let genome;
    try {
      genome = JSON.parse(genomeText.value);
    } catch (e) {
      genomeErr.textContent = `Not JSON: ${e.message}`;
      return;
    }
    try {
      const life = await api.evaluate(genome, job && job.config);
      showReplay(life, genome, 'Your genome in this job’s world');
      replay.el.scrollIntoView({ block: 'nearest', behavior: 'smooth' });
    } catch (e) {
      genomeErr.textContent = e.message.replace(/^genome(\.[\w[\]]+)?: /, '');
    }
  }

  let started = false;
  async function start() {
    if (started || !job || deleted || !alive) return;
    started = true;
    // The event stream replays the job's whole history, then follows it live; a finished job's
    // stream ends after the replay, so one fetch reads it whole. It is the fast way in: GET
    // .../stats answers the same records gzip-compressed when the browser asks for it, which
    // takes the daemon about a second per thousand records (docs/dashboard.md); the stats
    // route is the fallback.
    if (!ACTIVE.includes(job.status) && (await loadHistory())) {
      if (extendable(job) && lastEventId !== null) openStream(lastEventId);
      return;
    }
    openStream();
    if (ACTIVE.includes(job.status)) poll();
  }

  /** A finished job's history in one fetch of its stream; false if that did not work. */
  async function loadHistory() {
    const load = (window.__alaJobLoad = { job: performance.now(), first: null, end: null, records: 0, via: 'fetch' });
    try {
      const events = await jobHistory(id);
      if (!alive) return true;
      load.first = performance.now();
      for (const e of events) {
        if (e.event !== 'generation') continue;
        try { if (stats.add(JSON.parse(e.data))) load.records++; } catch { /* a malformed record is skipped */ }
      }
      load.end = performance.now();
      if (!events.some((e) => e.event === 'end')) return false; // cut short: the stream takes over
      lastEventId = events[events.length - 1].id;
      ended = true;
      renderStats();
      renderLive();
      return true;
    } catch {
      return false;
    }
  }

  (async () => {
    if (job) renderJob();
    await refreshJob();
    if (!alive || deleted) return;
    if (job) start();
    else poll(); // the daemon did not answer: poll until it does
  })();

  return () => {
    alive = false;
    offConnection();
    stop();
    if (!deleted) { replay.destroy(); group.destroy(); }
  };
}

// A job's page: status and actions, live charts of best and mean age per generation and run
// (from the event stream), the Table-2-style summary, downloads, and the replay of the best
// agent or of a pasted or uploaded genome in the job's world.
import { api, eventsUrl } from './api.js';
import { h, toDate, ago, duration, num, download, statusBadge } from './dom.js';
import { AgeChart, runColor } from './charts.js';
import { Replay } from './replay-view.js';
import { progressBars, maxGenerations } from './jobs-view.js';
import { varyForm } from './vary-form.js';

const FIELDS = ['run', 'generation', 'best', 'mean', 'min', 'median', 'std', 'solved', 'agent_steps', 'elapsed_ms'];
const ACTIVE = ['queued', 'running'];
const POLL_MS = 3000;

export function toCsv(records) {
  const lines = [FIELDS.join(',')];
  for (const r of records) lines.push(FIELDS.map((f) => (r[f] === undefined || r[f] === null ? '' : r[f])).join(','));
  return lines.join('\n') + '\n';
}

/** The stats records of a job, in (run, generation) order. */
class StatsStore {
  constructor() { this.byRun = new Map(); this.count = 0; }
  add(rec) {
    if (!rec || !Number.isInteger(rec.run) || !Number.isInteger(rec.generation)) return false;
    let recs = this.byRun.get(rec.run);
    if (!recs) { recs = []; this.byRun.set(rec.run, recs); }
    if (!recs[rec.generation - 1]) this.count++;
    recs[rec.generation - 1] = rec;
    return true;
  }
  all() {
    const out = [];
    for (const run of [...this.byRun.keys()].sort((a, b) => a - b)) for (const r of this.byRun.get(run)) if (r) out.push(r);
    return out;
  }
  lastOf(run) {
    const recs = this.byRun.get(run) || [];
    for (let i = recs.length - 1; i >= 0; i--) if (recs[i]) return recs[i];
    return null;
  }
}

export function mountJob(root, id) {
  let alive = true;
  let job = null;
  let source = null;
  let ended = false;
  let pollTimer = null;
  let renderQueued = false;
  let statusTimer = null;
  let streamOpen = false;
  const stats = new StatsStore();

  const title = h('h1', { id: 'job-title' }, `Job #${id}`);
  const badge = h('span', { id: 'job-status' });
  const meta = h('p', { class: 'muted small', id: 'job-meta' });
  const progress = h('div', { id: 'job-progress' });
  const message = h('p', { class: 'form-error', id: 'job-message', role: 'alert' });
  const cancelBtn = h('button', { type: 'button', id: 'job-cancel', class: 'danger', onclick: cancel }, 'Cancel');
  const deleteBtn = h('button', { type: 'button', id: 'job-delete', class: 'danger', onclick: remove }, 'Delete');
  const againLink = h('a', { class: 'button', href: `#/new?from=${id}`, id: 'job-again' }, 'Run again…');
  const dlGenome = h('button', { type: 'button', id: 'dl-genome', onclick: downloadGenome }, 'Best genome');
  const dlCsv = h('button', { type: 'button', id: 'dl-csv', onclick: () => downloadStats('csv') }, 'Stats CSV');
  const dlJson = h('button', { type: 'button', id: 'dl-json', onclick: () => downloadStats('json') }, 'Stats JSON');
  const bestChartEl = h('div', { class: 'chart', id: 'chart-best', dataset: { points: 0 } });
  const meanChartEl = h('div', { class: 'chart', id: 'chart-mean', dataset: { points: 0 } });
  const liveNote = h('span', { class: 'muted small', id: 'live-note' }, '');
  const summaryBody = h('tbody');
  const replay = new Replay();
  const replayMsg = h('p', { class: 'muted small', id: 'replay-msg' }, 'Load the best agent’s life, or paste a genome file.');
  const replayBestBtn = h('button', { type: 'button', class: 'primary', id: 'replay-best', onclick: replayBest }, 'Replay best agent');
  const genomeText = h('textarea', { id: 'genome-text', rows: 4, class: 'mono', placeholder: '{"format": "ala-genome", "version": 1, ...}', spellcheck: false });
  const genomeFile = h('input', { type: 'file', id: 'genome-file', accept: '.json,application/json', onchange: loadFile });
  const genomeErr = h('p', { class: 'field-error', id: 'genome-error', role: 'alert' });

  root.append(
    h('section', { class: 'card' },
      h('div', { class: 'card-head' },
        h('div', { class: 'title-line' }, title, badge),
        h('div', { class: 'actions' }, cancelBtn, deleteBtn, againLink)),
      meta, progress, message,
      h('div', { class: 'downloads' }, h('span', { class: 'muted small' }, 'Download: '), dlGenome, dlCsv, dlJson)),
    h('section', { class: 'card' },
      h('div', { class: 'card-head' }, h('h2', {}, 'Age per generation'), liveNote),
      h('div', { class: 'charts' }, bestChartEl, meanChartEl)),
    h('section', { class: 'card' },
      h('h2', {}, 'Summary'),
      h('div', { class: 'table-wrap' },
        h('table', { class: 'summary', id: 'summary-table' },
          h('thead', {}, h('tr', {}, ['Run', 'Seed', 'Status', 'Running time', 'Generations', 'Mean age', 'Best age', 'Solved', 'Best genome'].map((c) =>
            h('th', { class: ['Seed', 'Running time', 'Generations', 'Mean age', 'Best age'].includes(c) ? 'num' : '',
              title: c === 'Running time' ? 'wall time of the run where the daemon reports it, else the sum of its generations’ elapsed_ms' : undefined }, c)))),
          summaryBody))),
    h('section', { class: 'card', id: 'replay-card' },
      h('div', { class: 'card-head' }, h('h2', {}, 'Replay'), h('div', { class: 'actions' }, replayBestBtn)),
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
      h('details', {}, h('summary', {}, 'Configuration'), h('pre', { class: 'mono config', id: 'job-config' }, ''))));
  replay.el.hidden = true;

  const bestChart = new AgeChart(bestChartEl, 'Best age', 'best');
  const meanChart = new AgeChart(meanChartEl, 'Mean age', 'mean');

  function maxAge() { return (job && job.config && job.config.agent && job.config.agent.max_age) || 500; }

  function scheduleRender() {
    if (renderQueued) return;
    renderQueued = true;
    setTimeout(() => { renderQueued = false; if (alive) renderStats(); }, 250);
  }

  function renderStats() {
    bestChart.update(stats.byRun, maxAge());
    meanChart.update(stats.byRun, maxAge());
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
  }

  function renderSummary() {
    const runs = new Map();
    for (const r of (job && job.runs) || []) runs.set(r.run, r);
    for (const run of stats.byRun.keys()) if (!runs.has(run)) runs.set(run, { run });
    const rows = [...runs.values()].sort((a, b) => a.run - b.run).map((r) => {
      const recs = stats.byRun.get(r.run) || [];
      const last = stats.lastOf(r.run);
      // Running time: the run's wall time when the API gives it, else the sum of its
      // generations' elapsed_ms (the time spent evolving, without the daemon's own work).
      let ms = 0;
      for (const x of recs) if (x && Number.isFinite(x.elapsed_ms)) ms += x.elapsed_ms;
      const started = toDate(r.started_at);
      const finished = toDate(r.finished_at);
      if (Number.isFinite(r.wall_ms)) ms = r.wall_ms;
      else if (started) ms = (finished || new Date()) - started;
      const best = recs.reduce((m, x) => (x && x.best > m ? x.best : m), Number.isFinite(r.best) ? r.best : -Infinity);
      const gens = last ? last.generation : r.generation;
      const solved = r.solved === true || r.solved > 0 || (last && last.best >= maxAge());
      return h('tr', { dataset: { run: r.run } },
        h('td', { 'data-label': 'Run' }, h('span', {}, h('span', { class: 'swatch', style: `background:${runColor(r.run)}` }), String(r.run))),
        h('td', { 'data-label': 'Seed', class: 'num mono' }, r.seed ?? '–'),
        h('td', { 'data-label': 'Status' }, r.status ? statusBadge(r.status) : '–'),
        h('td', { 'data-label': 'Running time', class: 'num' }, ms ? duration(ms) : '–'),
        h('td', { 'data-label': 'Generations', class: 'num' }, gens ?? '–'),
        h('td', { 'data-label': 'Mean age', class: 'num' }, num(last ? last.mean : r.mean, 1)),
        h('td', { 'data-label': 'Best age', class: 'num' }, Number.isFinite(best) ? String(best) : '–'),
        h('td', { 'data-label': 'Solved' }, solved ? h('span', { class: 'badge s-completed' }, 'yes') : 'no'),
        h('td', { 'data-label': 'Best genome' }, Number.isFinite(best)
          ? h('span', { class: 'row-actions' },
            h('button', { type: 'button', class: 'small', title: `Replay run ${r.run}'s best agent`, onclick: () => replayRun(r.run) }, 'replay'),
            h('button', { type: 'button', class: 'small', title: `Download run ${r.run}'s best genome`, onclick: () => downloadRunGenome(r.run) }, 'download'))
          : '–'));
    });
    summaryBody.replaceChildren(...rows);
  }

  let varyAdded = false;
  function renderJob() {
    if (!job) return;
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
    badge.replaceChildren(statusBadge(job.status));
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
    document.getElementById('job-config').textContent = JSON.stringify(job.config, null, 2);
    renderSummary();
  }

  async function refreshJob() {
    try {
      job = await api.job(id);
      if (!alive) return;
      message.textContent = '';
      renderJob();
    } catch (e) {
      if (!alive) return;
      message.textContent = e.status === 404 ? `Job ${id} does not exist (any more).` : `Could not load the job: ${e.message}`;
      if (e.status === 404) stop();
    }
  }

  function poll() {
    clearTimeout(pollTimer);
    pollTimer = setTimeout(async () => {
      await refreshJob();
      if (alive && !streamOpen && !ended) await catchUp();
      if (alive && job && (ACTIVE.includes(job.status) || (!streamOpen && !ended))) poll();
    }, POLL_MS);
  }

  /** Without the stream (refused past the daemon's cap, say): new stats from GET .../stats. */
  async function catchUp() {
    try {
      for (const r of (job && job.runs) || []) {
        const last = stats.lastOf(r.run);
        if ((last ? last.generation : 0) >= (r.generation || 0)) continue;
        const page = await api.stats(id, `?run=${r.run}&after=${last ? last.generation : 0}&limit=10000`);
        for (const rec of (page && page.stats) || []) stats.add(rec);
      }
      scheduleRender();
      const caughtUp = ((job && job.runs) || []).every((r) => (stats.lastOf(r.run)?.generation || 0) >= (r.generation || 0));
      if (job && !ACTIVE.includes(job.status) && caughtUp) {
        ended = true; // a finished job with every record: no stream needed
        if (source) source.close();
        liveNote.textContent = '';
      }
    } catch { /* the next poll tries again */ }
  }

  function openStream() {
    if (!alive || ended) return;
    source = new EventSource(eventsUrl(id));
    liveNote.textContent = 'connecting…';
    source.addEventListener('open', () => {
      streamOpen = true;
      const live = job && ACTIVE.includes(job.status);
      liveNote.textContent = live ? '● live' : '';
      liveNote.classList.toggle('live', Boolean(live));
    });
    source.addEventListener('generation', (ev) => {
      try {
        if (stats.add(JSON.parse(ev.data))) scheduleRender();
      } catch { /* a malformed record is skipped */ }
    });
    // Status events come in bursts (every run's, and all of them when a finished job replays):
    // one refresh of the job per burst.
    source.addEventListener('status', () => {
      clearTimeout(statusTimer);
      statusTimer = setTimeout(() => { if (alive) refreshJob(); }, 300);
    });
    source.addEventListener('end', async () => {
      ended = true;
      streamOpen = false;
      source.close();
      liveNote.textContent = '';
      liveNote.classList.remove('live');
      await refreshJob();
      renderStats();
    });
    source.addEventListener('error', () => {
      // EventSource retries by itself (with Last-Event-ID) unless the answer was an HTTP error.
      if (source.readyState === EventSource.CLOSED && !ended && alive) {
        streamOpen = false;
        catchUp();
        poll();
        liveNote.textContent = 'stream lost, retrying…';
        liveNote.classList.remove('live');
        setTimeout(() => { if (alive && !ended) { refreshJob(); openStream(); } }, 3000);
      } else if (!ended) {
        liveNote.textContent = 'reconnecting…';
      }
    });
  }

  function stop() {
    ended = true;
    if (source) source.close();
    clearTimeout(pollTimer);
    clearTimeout(statusTimer);
  }

  async function cancel() {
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

  async function downloadGenome() {
    try {
      download(`job-${id}-best.json`, JSON.stringify(await api.best(id), null, 1));
    } catch (e) {
      message.textContent = `No best genome yet: ${e.message}`;
    }
  }

  /** All the stats from the API, page by page; falls back to the records the stream gave. */
  async function fetchStats() {
    const out = [];
    try {
      for (const run of [...new Set([...((job && job.runs) || []).map((r) => r.run), ...stats.byRun.keys()])].sort((a, b) => a - b)) {
        let after = 0;
        for (;;) {
          const page = await api.stats(id, `?run=${run}&after=${after}&limit=1000`);
          const recs = (page && page.stats) || [];
          out.push(...recs);
          if (recs.length < 1000) break;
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

  async function replayBest() {
    replayBestBtn.disabled = true;
    replayMsg.textContent = 'Loading the best agent’s life…';
    try {
      const life = await api.bestLife(id);
      replay.el.hidden = false;
      replay.load(life, job && job.config, 'Best agent of the job');
      replayMsg.textContent = '';
      replay.play();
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

  /** A run's best agent: its genome from the API, evaluated in the job's world. */
  async function replayRun(run) {
    replayMsg.textContent = `Loading run ${run}’s best agent…`;
    try {
      const genome = await api.runBest(id, run);
      const life = await api.evaluate(genome, job && job.config);
      replay.el.hidden = false;
      replay.load(life, job && job.config, `Best agent of run ${run}`);
      replayMsg.textContent = '';
      replay.play();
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
      replay.el.hidden = false;
      replay.load(life, job && job.config, 'Your genome in this job’s world');
      replayMsg.textContent = '';
      replay.play();
      replay.el.scrollIntoView({ block: 'nearest', behavior: 'smooth' });
    } catch (e) {
      genomeErr.textContent = e.message;
    }
  }

  (async () => {
    await refreshJob();
    if (!alive || !job) return;
    openStream();
    if (ACTIVE.includes(job.status)) poll();
  })();

  return () => {
    alive = false;
    stop();
    replay.destroy();
    bestChart.destroy();
    meanChart.destroy();
  };
}

// End-to-end test of the dashboard: Debian's chromium, driven by playwright-core, against a
// running `alad serve` (scripts/test-e2e starts one and sets E2E_BASE_URL).
//
// Every check is a step in one browser session; a step fails on a thrown error, or on any
// console error or page error seen while it ran (the only exceptions are the HTTP errors a step
// provokes on purpose, e.g. the 400 of an invalid field, which Chromium logs as "Failed to load
// resource"). Screenshots go to E2E_ARTIFACTS (default tests/e2e/artifacts). The last line is
// `e2e: N passed, M failed`; the exit status is non-zero when anything failed.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { buildFrames } from '../../web/src/replay-model.js';

const here = path.dirname(fileURLToPath(import.meta.url));
const BASE = (process.env.E2E_BASE_URL || '').replace(/\/$/, '');
const ART = process.env.E2E_ARTIFACTS || path.join(here, 'artifacts');
const TOKEN_BASE = (process.env.E2E_TOKEN_BASE_URL || '').replace(/\/$/, '');
const TOKEN = process.env.E2E_TOKEN || '';
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
// The watched job: small enough to finish in seconds, large enough to watch it grow.
// Long enough to watch on a fast machine: neither run of seed 3 reaches age 500, so both go all
// 4000 generations (about 5 s here), short enough for a slow one.
const JOB = JSON.parse(process.env.E2E_JOB || '{"runs": 2, "seed": 3, "population": 500, "max_generations": 4000}');

if (!BASE) {
  console.error('E2E_BASE_URL is not set (scripts/test-e2e sets it)');
  process.exit(2);
}
fs.mkdirSync(ART, { recursive: true });

const results = [];
let allowed = []; // [{status, url}] HTTP errors the running step provokes on purpose
let stepErrors = [];

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function assert(cond, message) {
  if (!cond) throw new Error(message);
}
async function until(what, fn, timeoutMs = 20000, everyMs = 100) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(everyMs);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}${last instanceof Error ? ` (${last.message})` : ''}`);
}

function watch(page, label) {
  page.on('pageerror', (e) => stepErrors.push(`[${label}] page error: ${e.message}`));
  page.on('console', (msg) => {
    if (msg.type() !== 'error') return;
    const text = msg.text();
    const url = (msg.location() && msg.location().url) || '';
    const m = text.match(/status of (\d{3})/);
    if (m && allowed.some((a) => a.status === Number(m[1]) && url.includes(a.url))) return;
    stepErrors.push(`[${label}] console error: ${text}${url ? ` (${url})` : ''}`);
  });
}

async function step(name, fn, page) {
  stepErrors = [];
  const t0 = Date.now();
  let error = null;
  try {
    await fn();
    await sleep(50); // let late console messages of this step arrive
  } catch (e) {
    error = e;
  }
  allowed = [];
  if (!error && stepErrors.length) error = new Error(stepErrors.join('\n'));
  const ms = Date.now() - t0;
  results.push({ name, ok: !error, ms });
  if (error) {
    console.log(`not ok - ${name} (${ms} ms)\n  ${String(error.message || error).split('\n').join('\n  ')}`);
    if (page) await page.screenshot({ path: path.join(ART, `FAILED-${name.replace(/\W+/g, '-')}.png`), fullPage: true }).catch(() => {});
  } else {
    console.log(`ok - ${name} (${ms} ms)`);
  }
  return !error;
}

const shot = (page, name) => page.screenshot({ path: path.join(ART, `${name}.png`), fullPage: true });

async function api(method, route, body, base = BASE, token = '') {
  const headers = { Accept: 'application/json' };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  if (token) headers.Authorization = `Bearer ${token}`;
  const res = await fetch(base + route, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  return { status: res.status, body: text ? JSON.parse(text) : null };
}

function launch() {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'ala-e2e-chromium-'));
  return chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic',
      '--no-first-run', '--disable-component-update', '--disable-sync'],
  }).then((ctx) => ({ ctx, userDataDir }));
}

async function main() {
  const { ctx, userDataDir } = await launch();
  const page = ctx.pages()[0] || (await ctx.newPage());
  watch(page, 'main');
  page.on('dialog', (d) => d.accept());
  page.setDefaultTimeout(15000);
  const state = {};

  await step('the jobs page opens at /', async () => {
    await page.goto(BASE + '/');
    await page.locator('h1', { hasText: 'Jobs' }).waitFor();
    await page.locator('#jobs-status').filter({ hasNotText: 'Loading' }).waitFor();
    await shot(page, '01-jobs-empty');
  }, page);

  await step('the new-job form is prefilled with GET /api/v1/defaults', async () => {
    const defaults = (await api('GET', '/api/v1/defaults')).body;
    state.defaults = defaults;
    await page.click('a[data-nav="new"]');
    await page.locator('#new-job-form [data-field="ga.population"] input').waitFor();
    const val = (f) => page.locator(`[data-field="${f}"] input, [data-field="${f}"] select`).first().inputValue();
    assert(Number(await val('ga.population')) === defaults.ga.population, 'ga.population not prefilled');
    assert(Number(await val('ga.max_generations')) === defaults.ga.max_generations, 'ga.max_generations not prefilled');
    assert(Number(await val('runs')) === defaults.runs, 'runs not prefilled');
    assert((await val('world.topology')) === defaults.world.topology, 'world.topology not prefilled');
    assert((await val('network.activation')) === defaults.network.activation, 'network.activation not prefilled');
    const cells = await page.locator('#layout-grid .cell').count();
    assert(cells === defaults.world.layout.length * defaults.world.layout[0].length, `layout grid has ${cells} cells`);
    // Every leaf of the defaults has a field.
    const leaves = [];
    const walk = (o, p) => { for (const [k, v] of Object.entries(o)) { const q = p ? `${p}.${k}` : k; if (v && typeof v === 'object' && !Array.isArray(v)) walk(v, q); else leaves.push(q); } };
    walk(defaults, '');
    for (const f of leaves) assert(await page.locator(`[data-field="${f}"]`).count() === 1, `no field for ${f}`);
    await shot(page, '02-new-job-form');
  }, page);

  await step('the layout grid cycles a cell and resizes', async () => {
    const cell = page.locator('#layout-grid .cell[data-row="1"][data-col="1"]');
    const kinds = [];
    for (let i = 0; i < 3; i++) {
      await cell.click();
      kinds.push(await cell.getAttribute('data-kind'));
    }
    assert(kinds.join() === 'home,energy,empty', `cycle gave ${kinds.join()}`);
    await page.fill('#layout-cols', '5');
    await page.dispatchEvent('#layout-cols', 'change');
    assert(await page.locator('#layout-grid .cell').count() === 20, 'resize to 4x5 failed');
    await page.fill('#layout-cols', '4');
    await page.dispatchEvent('#layout-cols', 'change');
    assert(await page.locator('#layout-grid .cell').count() === 16, 'resize back to 4x4 failed');
  }, page);

  await step('a small job submitted through the form lands on its page', async () => {
    await page.fill('[data-field="name"] input', 'e2e-watch');
    await page.fill('[data-field="runs"] input', String(JOB.runs));
    if (JOB.seed !== undefined) await page.fill('[data-field="seed"] input', String(JOB.seed));
    await page.fill('[data-field="ga.population"] input', String(JOB.population));
    await page.fill('[data-field="ga.max_generations"] input', String(JOB.max_generations));
    await page.click('#submit-job');
    await page.waitForURL(/#\/jobs\/\d+$/);
    state.jobId = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    await page.locator('#job-title', { hasText: 'e2e-watch' }).waitFor();
  }, page);

  await step('the best-age chart gains points while the job runs', async () => {
    // Sample the chart and the status badge in the page, so no update between polls is missed.
    await page.evaluate(() => {
      window.__samples = [];
      window.__sampler = setInterval(() => {
        const chart = document.getElementById('chart-best');
        const status = document.querySelector('#job-status .badge');
        if (chart) window.__samples.push({ points: Number(chart.dataset.points || 0), status: status ? status.textContent : '' });
      }, 50);
    });
    let shotTaken = false;
    await until('two growing point counts while running, then the job done', async () => {
      const samples = await page.evaluate(() => window.__samples);
      const running = samples.filter((s) => s.status === 'running' && s.points > 0);
      if (!shotTaken && running.length) { shotTaken = true; await shot(page, '03-job-running'); }
      const done = samples.some((s) => ['completed', 'cancelled', 'failed'].includes(s.status));
      if (done && !(running.length >= 2 && running[running.length - 1].points > running[0].points)) {
        throw new Error(`the job ended before the chart was seen growing: ${JSON.stringify(running.slice(0, 5))}`);
      }
      return running.length >= 2 && running[running.length - 1].points > running[0].points;
    }, 60000, 100);
    const samples = await page.evaluate(() => window.__samples);
    const running = samples.filter((s) => s.status === 'running' && s.points > 0);
    console.log(`  chart points seen while running: ${running[0].points} -> ${running[running.length - 1].points}`);
  }, page);

  await step('the job completes and the charts and summary show every generation', async () => {
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 120000 });
    await page.evaluate(() => clearInterval(window.__sampler));
    const job = (await api('GET', `/api/v1/jobs/${state.jobId}`)).body;
    state.job = job;
    const gens = job.runs.reduce((s, r) => s + r.generation, 0);
    await until('all points drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === gens, 10000);
    assert(Number(await page.getAttribute('#chart-mean', 'data-points')) === gens, 'mean chart incomplete');
    const rows = page.locator('#summary-table tbody tr');
    assert(await rows.count() === JOB.runs, `summary has ${await rows.count()} rows`);
    for (const r of job.runs) {
      const row = page.locator(`#summary-table tbody tr[data-run="${r.run}"]`);
      const text = await row.innerText();
      assert(text.includes(String(r.generation)) && text.includes(String(r.best)), `summary row ${r.run} "${text}" lacks ${r.generation} / ${r.best}`);
    }
    await shot(page, '04-job-completed');
  }, page);

  await step('the stats download (CSV) holds every generation', async () => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#dl-csv')]);
    const file = path.join(ART, 'stats.csv');
    await dl.saveAs(file);
    const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
    const gens = state.job.runs.reduce((s, r) => s + r.generation, 0);
    assert(lines[0] === 'run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms', `header ${lines[0]}`);
    assert(lines.length === gens + 1, `${lines.length - 1} records, expected ${gens}`);
    const [dl2] = await Promise.all([page.waitForEvent('download'), page.click('#dl-genome')]);
    await dl2.saveAs(path.join(ART, 'best-genome.json'));
    const genome = JSON.parse(fs.readFileSync(path.join(ART, 'best-genome.json'), 'utf8'));
    assert(genome.format === 'ala-genome' && Array.isArray(genome.genes), 'best genome download is not a genome file');
    state.genome = genome;
  }, page);

  await step('the replay of the best agent advances its step counter', async () => {
    await page.click('#replay-best');
    await page.locator('#replay-grid .agent').waitFor();
    const age = Number(await page.textContent('#replay-age'));
    assert(age > 0, 'life has no steps');
    await page.selectOption('#replay-speed', '10');
    const first = Number(await page.textContent('#replay-step'));
    await until('the step counter to advance', async () => Number(await page.textContent('#replay-step')) > first, 5000, 50);
    await shot(page, '05-replay-playing');
    await page.click('#replay-play'); // pause
    await page.click('#replay-first');
    assert(Number(await page.textContent('#replay-step')) === 0, 'first step is not 0');
    await page.click('#replay-forward');
    await page.click('#replay-forward');
    assert(Number(await page.textContent('#replay-step')) === 2, 'forward twice is not step 2');
    await page.click('#replay-back');
    assert(Number(await page.textContent('#replay-step')) === 1, 'back is not step 1');
    await page.click('#replay-last');
    assert(Number(await page.textContent('#replay-step')) === age, 'last step is not the age');
    assert(age === state.job.runs.reduce((m, r) => Math.max(m, r.best), 0), `replayed age ${age} is not the job's best`);
    // Each run's best agent replays from the summary, living that run's best age.
    for (const r of state.job.runs) {
      await page.locator(`#summary-table tbody tr[data-run="${r.run}"] button`, { hasText: 'replay' }).click();
      await page.locator('#replay-title', { hasText: `run ${r.run}` }).waitFor();
      const runAge = Number(await page.textContent('#replay-age'));
      assert(runAge === r.best, `run ${r.run}'s best agent lived ${runAge}, its best is ${r.best}`);
    }
    await page.click('#replay-best');
    await page.locator('#replay-title', { hasText: 'Best agent of the job' }).waitFor();
    await page.click('#replay-play');
    // A life longer than initial_energy / energy_cost steps ate at least once: some frame shows
    // an energy cell regrowing.
    const cfg = state.job.config;
    if (age > Math.round(cfg.agent.initial_energy / cfg.agent.energy_cost) && cfg.world.energy_regrowth_delay > 0) {
      await page.click('#replay-first');
      await page.focus('.replay');
      let seen = false;
      for (let i = 0; i < Math.min(age, 200) && !seen; i++) {
        await page.keyboard.press('ArrowRight');
        seen = (await page.locator('#replay-grid .cell.energy.empty-now').count()) > 0;
      }
      assert(seen, 'no frame shows an energy cell regrowing');
      const left = Number(await page.locator('#replay-grid .cell.energy.empty-now').first().innerText());
      assert(left === cfg.world.energy_regrowth_delay, `a cell just taken shows ${left} steps left, not the delay`);
      await page.locator('#replay-card').screenshot({ path: path.join(ART, '06-replay-regrowing.png') });
    }
  }, page);

  await step('the replay\'s regrowth model agrees with the daemon\'s energy, step by step', async () => {
    // The page infers when a cell is taken (a stay on a full energy cell) from the world's
    // regrowth rule; the core's energy after each step must agree with every such inference.
    const life = (await api('GET', `/api/v1/jobs/${state.jobId}/best/life`)).body;
    const { agent, world } = state.job.config;
    const { frames } = buildFrames(life, state.job.config);
    let meals = 0;
    for (let k = 1; k < frames.length; k++) {
      const paid = frames[k - 1].energy - agent.energy_cost;
      const expected = frames[k].ate ? Math.min(agent.max_energy, paid + world.energy_per_cell) : paid;
      if (frames[k].ate) meals++;
      assert(Math.abs(frames[k].energy - expected) < 1e-9,
        `step ${k}: the daemon says energy ${frames[k].energy}, the replay model expects ${expected} (ate: ${frames[k].ate})`);
    }
    console.log(`  ${frames.length - 1} steps, ${meals} meals, all consistent`);
  }, page);

  await step('a genome (pasted, or uploaded) is evaluated and replayed in the job world', async () => {
    await page.click('details.genome-input summary');
    // A broken genome: the API's error shows under the genome box.
    allowed = [{ status: 400, url: '/api/v1/evaluate' }];
    await page.fill('#genome-text', JSON.stringify({ ...state.genome, genes: state.genome.genes.slice(1) }));
    await page.click('#genome-evaluate');
    await until('the evaluate error', async () => (await page.innerText('#genome-error')).trim().length > 0, 10000);
    // An uploaded file fills the box.
    await page.fill('#genome-text', '');
    await page.setInputFiles('#genome-file', path.join(ART, 'best-genome.json'));
    await until('the file in the box', async () => (await page.inputValue('#genome-text')).includes('ala-genome'), 5000);
    await page.fill('#genome-text', JSON.stringify(state.genome));
    await page.click('#genome-evaluate');
    await page.locator('#replay-title', { hasText: 'Your genome' }).waitFor();
    const age = Number(await page.textContent('#replay-age'));
    assert(age === state.genome.fitness, `evaluated age ${age}, genome fitness ${state.genome.fitness}`);
    await page.click('#replay-play');
    await page.click('#replay-first');
    for (let i = 0; i < 9; i++) await page.click('#replay-forward');
    await page.locator('#replay-card').screenshot({ path: path.join(ART, '07-replay-genome.png') });
  }, page);

  await step('the jobs list shows the finished job', async () => {
    await page.click('a[data-nav="jobs"]');
    const row = page.locator(`#jobs-table tr[data-job-id="${state.jobId}"]`);
    await row.waitFor();
    assert((await row.getAttribute('data-status')) === 'completed', 'job not completed in the list');
    const text = await row.innerText();
    assert(text.includes('e2e-watch'), 'job name missing in the list');
    await shot(page, '08-jobs-list');
  }, page);

  await step('"vary this job" refuses a bad variant with the study field named', async () => {
    allowed = [{ status: 400, url: '/api/v1/studies' }];
    await page.goto(`${BASE}/#/jobs/${state.jobId}`);
    // Opened, not toggled: going to the same #/jobs/N again does not reload the page.
    await page.locator('#vary summary').waitFor();
    await page.locator('#vary').evaluate((d) => { d.open = true; });
    await page.fill('#vary-variants', '{"x": {"ga": {"populaton": 3}}}');
    await page.click('#vary-submit');
    const err = page.locator('#vary-error');
    await until('the study error', async () => (await err.innerText()).trim().length > 0, 10000);
    const text = await err.innerText();
    assert(text.includes('variants.x.ga.populaton'), `error text "${text}"`);
    assert((await err.getAttribute('data-field')) === 'variants.x.ga.populaton', 'field not named');
    assert(/#\/jobs\//.test(page.url()), 'left the job page on a refused study');
  }, page);

  await step('"vary this job" starts a study and lands on its page', async () => {
    await page.goto(`${BASE}/#/jobs/${state.jobId}`);
    // Opened, not toggled: going to the same #/jobs/N again does not reload the page.
    await page.locator('#vary summary').waitFor();
    await page.locator('#vary').evaluate((d) => { d.open = true; });
    await page.fill('#vary-seeds', '2');
    await page.fill('#vary-variants', JSON.stringify({
      // A short life to reach (max_age 40), so that some runs solve and show as dots.
      torus: { agent: { max_age: 40 }, ga: { population: 100, max_generations: 60 } },
      bounded: { agent: { max_age: 40 }, ga: { population: 100, max_generations: 60 }, world: { topology: 'bounded' } },
    }));
    await page.click('#vary-submit');
    await page.waitForURL(/#\/studies\/\d+$/);
    state.studyId = Number(page.url().match(/studies\/(\d+)$/)[1]);
    const s = await api('GET', `/api/v1/studies/${state.studyId}`);
    assert(s.status === 200, `study answered ${s.status}`);
    const job = (await api('GET', `/api/v1/jobs/${state.jobId}`)).body;
    assert(JSON.stringify(s.body.definition.base.world) === JSON.stringify(job.config.world), 'the base is not the job');
    assert(s.body.definition.base.ga.population === job.config.ga.population, 'the base is not the job');
    assert(s.body.jobs.length === 2, `${s.body.jobs.length} jobs`);
  }, page);

  await step('the study page shows rates with intervals, generations to solution and every run', async () => {
    await page.locator('#study-status .badge', { hasText: 'completed' }).waitFor({ timeout: 120000 });
    await until('both arms and all four runs', async () =>
      (await page.locator('#study-bars .study-bar-row').count()) === 2 &&
      (await page.locator('#study-runs tr').count()) === 4, 20000);
    const s = (await api('GET', `/api/v1/studies/${state.studyId}`)).body;
    const first = page.locator('#study-bars .study-bar-row[data-arm="torus"]');
    const text = await first.innerText();
    const a = s.result.arms[0];
    assert(text.includes(`${a.solved}/${a.finished}`), `bar text "${text}"`);
    const ci = await first.locator('.study-bar-ci').getAttribute('style');
    assert(ci.includes(`left: ${(a.wilson_95[0] * 100).toFixed(2)}%`), `interval style "${ci}"`);
    assert((await page.locator('#study-generations .study-bar-row').count()) === 2, 'no generation rows');
    const solved = s.result.arms.reduce((n, arm) => n + arm.solved, 0);
    assert((await page.locator('#study-generations .study-dot').count()) === solved, `not one dot per solved run (${solved})`);
    assert((await page.locator('#study-runs tr.solved').count()) === solved, 'solved rows');
    const link = page.locator('#study-runs tr a').first();
    assert((await link.getAttribute('href')) === `#/jobs/${s.jobs[0].id}`, 'run row does not link its job');
    await shot(page, '08b-study');
    await link.click();
    await page.locator('#job-study a', { hasText: `study #${state.studyId}` }).waitFor();
  }, page);

  await step('an invalid field shows the API error beside it', async () => {
    allowed = [{ status: 400, url: '/api/v1/jobs' }];
    await page.goto(BASE + '/#/new');
    await page.locator('[data-field="ga.population"] input').waitFor();
    await page.fill('[data-field="ga.population"] input', '1');
    await page.click('#submit-job');
    const err = page.locator('[data-field="ga.population"] .field-error');
    await until('the error beside ga.population', async () => (await err.innerText()).trim().length > 0, 10000);
    const text = await err.innerText();
    assert(/population/i.test(text), `error text "${text}"`);
    assert(await page.locator('[data-field="ga.population"].invalid').count() === 1, 'field not marked invalid');
    assert((await page.locator('#form-error').innerText()).trim() === '', 'error shown at the form, not the field');
    assert(/#\/new/.test(page.url()), 'left the form on an invalid job');
    await page.locator('[data-field="ga.population"]').scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(ART, '10-invalid-field.png') });
  }, page);

  await step('the jobs list follows a running job live', async () => {
    // No energy cell: no agent lives past initial_energy / energy_cost steps, so no run is ever
    // solved and the job runs until it is cancelled.
    const { status, body } = await api('POST', '/api/v1/jobs', {
      name: 'e2e-cancel', runs: 1, world: { layout: ['H000', '0000', '0000', '0000'] },
      ga: { population: 300, max_generations: 1000000 },
    });
    assert(status === 201, `submit answered ${status}`);
    state.cancelId = body.id;
    await page.goto(`${BASE}/#/`);
    const row = page.locator(`#jobs-table tr[data-job-id="${body.id}"]`);
    await until('the new job running in the list', async () => (await row.getAttribute('data-status')) === 'running', 20000);
    const gen = async () => Number((await row.locator('.runbars small').innerText()).split('/')[0]);
    const g0 = await gen();
    await until('its generation to move on without a reload', async () => (await gen()) > g0, 10000, 200);
    await shot(page, '09-jobs-running');
  }, page);

  await step('cancel stops a running job and delete removes it', async () => {
    const body = { id: state.cancelId };
    await page.goto(`${BASE}/#/jobs/${body.id}`);
    await page.locator('#job-status .badge', { hasText: 'running' }).waitFor({ timeout: 30000 });
    await page.click('#job-cancel');
    await page.locator('#job-status .badge', { hasText: 'cancelled' }).waitFor({ timeout: 30000 });
    await page.locator('#job-delete').waitFor();
    await page.click('#job-delete'); // the confirm() is accepted
    await page.waitForURL(/#\/$/);
    assert((await api('GET', `/api/v1/jobs/${body.id}`)).status === 404, 'the job still exists');
  }, page);

  await step('phone width and dark theme stay readable', async () => {
    await page.setViewportSize({ width: 390, height: 844 });
    await page.goto(`${BASE}/#/jobs/${state.jobId}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor();
    await until('charts drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > 0);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert(overflow <= 1, `the page is ${overflow}px wider than a phone`);
    await shot(page, '11-phone-job');
    await page.goto(`${BASE}/#/new`);
    await page.locator('#layout-grid').waitFor();
    assert(await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth) <= 1, 'the form is wider than a phone');
    await page.screenshot({ path: path.join(ART, '12-phone-form.png') });
    await page.emulateMedia({ colorScheme: 'dark' });
    await page.setViewportSize({ width: 1280, height: 900 });
    await page.goto(`${BASE}/#/jobs/${state.jobId}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor();
    await until('charts drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > 0);
    const bg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
    assert(bg !== 'rgb(244, 246, 249)', 'dark theme not applied');
    await page.click('#replay-best');
    await page.locator('#replay-grid .agent').waitFor();
    await page.click('#replay-play');
    await page.focus('.replay');
    for (let i = 0; i < 12; i++) await page.keyboard.press('ArrowRight');
    await shot(page, '13-dark-job');
    await page.emulateMedia({ colorScheme: 'light' });
  }, page);

  if (TOKEN_BASE && TOKEN) {
    const tokenPage = await ctx.newPage();
    watch(tokenPage, 'token');
    await step('with a token: asked once, kept for the session, sent to the API and the stream', async () => {
      allowed = [{ status: 401, url: '/api/v1/' }];
      await tokenPage.goto(TOKEN_BASE + '/');
      await tokenPage.locator('#token-dialog[open]').waitFor();
      await tokenPage.screenshot({ path: path.join(ART, '15-token-dialog.png') });
      await tokenPage.fill('#token-input', TOKEN);
      await tokenPage.click('#token-form button[type=submit]');
      await tokenPage.locator('#jobs-status').filter({ hasNotText: 'Loading' }).filter({ hasNotText: 'Could not' }).waitFor();
      assert(await tokenPage.evaluate(() => sessionStorage.getItem('ala.token')) === TOKEN, 'token not kept');
      allowed = [];
      const { status, body } = await api('POST', '/api/v1/jobs', { name: 'e2e-token', runs: 1, ga: { population: 20, max_generations: 5 } }, TOKEN_BASE, TOKEN);
      assert(status === 201, `submit with token answered ${status}`);
      await tokenPage.goto(`${TOKEN_BASE}/#/jobs/${body.id}`);
      await tokenPage.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 30000 });
      await until('points from the stream', async () => Number(await tokenPage.getAttribute('#chart-best', 'data-points')) > 0, 10000);
      assert(await tokenPage.locator('#token-dialog[open]').count() === 0, 'asked for the token again');
      await shot(tokenPage, '16-token-job');
    }, tokenPage);
  }

  await ctx.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}

try {
  await main();
} catch (e) {
  results.push({ name: 'the test itself', ok: false });
  console.log(`not ok - the test itself: ${e.stack || e}`);
}
const passed = results.filter((r) => r.ok).length;
const failed = results.length - passed;
console.log(`screenshots in ${ART}`);
console.log(`e2e: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);

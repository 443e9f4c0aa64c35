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
import { spawn } from 'node:child_process';
import net from 'node:net';
import { deepStrictEqual } from 'node:assert/strict';
import { buildFrames } from '../../web/src/replay-model.js';
import { simulate, compareLives, shapeOf } from '../../web/src/agent-mind.js';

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
let allowedText = []; // regexes of console errors a step provokes on purpose (the daemon stopped)
const timings = []; // what the browser measured, reported (never asserted on)
let stepErrors = [];

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function assert(cond, message) {
  if (!cond) throw new Error(message);
}
function deepEqual(actual, expected, message) {
  try {
    deepStrictEqual(actual, expected);
  } catch (e) {
    throw new Error(`${message}: ${e.message.split('\n').slice(0, 30).join('\n')}`);
  }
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
    if (allowedText.some((re) => re.test(text))) return;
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
  allowedText = [];
  if (!error && stepErrors.length) error = new Error(stepErrors.join('\n'));
  else if (error && stepErrors.length) error = new Error(`${error.message}\n${stepErrors.join('\n')}`);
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

// axe-core (from npm) on the page as it is: every violation fails the step, listed with where.
const AXE = path.join(here, 'node_modules', 'axe-core', 'axe.min.js');
const axed = [];
async function axe(page, what) {
  if (!(await page.evaluate(() => Boolean(window.axe)))) await page.addScriptTag({ path: AXE });
  const found = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
    .map((v) => `${v.id} (${v.impact}): ${v.help}; ${v.nodes.length} element${v.nodes.length > 1 ? 's' : ''}: `
      + v.nodes.slice(0, 4).map((n) => `${n.target.join(' ')} [${(n.failureSummary || '').replace(/\s+/g, ' ').slice(0, 160)}]`).join(' | ')));
  axed.push({ what, violations: found.length });
  assert(found.length === 0, `axe on ${what}: ${found.length} violation${found.length > 1 ? 's' : ''}\n  ${found.join('\n  ')}`);
}
/** A screenshot, then axe on the page. */
const shotAxe = async (page, name) => { await shot(page, name); await axe(page, name); };

async function api(method, route, body, base = BASE, token = '') {
  const headers = { Accept: 'application/json' };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  if (token) headers.Authorization = `Bearer ${token}`;
  const res = await fetch(base + route, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  return { status: res.status, body: text ? JSON.parse(text) : null };
}

function freePort() {
  return new Promise((resolve) => {
    const srv = net.createServer();
    srv.listen(0, '127.0.0.1', () => { const { port } = srv.address(); srv.close(() => resolve(port)); });
  });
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
  const dialogs = []; // the messages of confirm() and alert(), accepted
  page.on('dialog', (d) => { dialogs.push(d.message()); d.accept(); });
  page.setDefaultTimeout(15000);
  const state = {};

  await step('the jobs page opens at /', async () => {
    await page.goto(BASE + '/');
    await page.locator('h1', { hasText: 'Jobs' }).waitFor();
    await page.locator('#jobs-status').filter({ hasNotText: 'Loading' }).waitFor();
    await shotAxe(page, '01-jobs-empty');
  }, page);

  await step('the new-job form shows every default as a placeholder, no field prefilled', async () => {
    const defaults = (await api('GET', '/api/v1/defaults')).body;
    state.defaults = defaults;
    await page.click('a[data-nav="new"]');
    await page.locator('#new-job-form [data-field="ga.population"] input').waitFor();
    const input = (f) => page.locator(`[data-field="${f}"] input, [data-field="${f}"] select`).first();
    for (const f of ['ga.population', 'ga.max_generations', 'runs', 'seed', 'agent.max_age', 'ga.crossover_rate']) {
      const [k1, k2] = f.includes('.') ? f.split('.') : [f];
      const def = k2 ? defaults[k1][k2] : defaults[k1];
      assert(await input(f).inputValue() === '', `${f} is prefilled`);
      assert(await input(f).getAttribute('placeholder') === `${def} (default)`, `${f} placeholder "${await input(f).getAttribute('placeholder')}"`);
    }
    for (const f of ['world.topology']) {
      const def = defaults[f.split('.')[0]][f.split('.')[1]];
      assert(await input(f).inputValue() === '', `${f} does not start at "default"`);
      assert((await input(f).locator('option').first().innerText()) === `${def} (default)`, `${f} default option`);
    }
    // The activation is typed: one name, or one per layer (docs/brains.md).
    assert(await input('network.activation').inputValue() === '', 'network.activation is prefilled');
    assert(await input('network.activation').getAttribute('placeholder') === `${defaults.network.activation} (default)`, 'network.activation placeholder');
    const cells = await page.locator('#layout-grid .cell').count();
    assert(cells === defaults.world.layout.length * defaults.world.layout[0].length, `layout grid has ${cells} cells`);
    assert((await page.innerText('#rates-sum')).startsWith('1 ✓'), `rates sum shows ${await page.innerText('#rates-sum')}`);
    // Every leaf of the defaults has a field.
    const leaves = [];
    const walk = (o, p) => { for (const [k, v] of Object.entries(o)) { const q = p ? `${p}.${k}` : k; if (v && typeof v === 'object' && !Array.isArray(v)) walk(v, q); else leaves.push(q); } };
    walk(defaults, '');
    for (const f of leaves) assert(await page.locator(`[data-field="${f}"]`).count() === 1, `no field for ${f}`);
    await shotAxe(page, '02-new-job-form');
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
    await shotAxe(page, '04-job-completed');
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
    await shotAxe(page, '05-replay-playing');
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

  await step('the replay shows the network: hidden and context activations, the same actions as the daemon', async () => {
    await page.click('#replay-best');
    await page.locator('#replay-title', { hasText: 'Best agent of the job' }).waitFor();
    await page.locator('#mind[data-agree]').waitFor();
    await page.click('#replay-play');
    const mind = page.locator('#mind');
    assert(await mind.getAttribute('data-agree') === 'true', `the mind disagrees: ${await page.innerText('#mind-status')}`);
    const age = Number(await page.textContent('#replay-age'));
    assert(Number(await mind.getAttribute('data-steps')) === age, 'the strip does not cover the life');
    assert(Number(await mind.getAttribute('data-hidden')) === state.job.config.network.hidden, 'hidden rows');
    assert(Number(await mind.getAttribute('data-context')) === state.job.config.network.context, 'context rows');
    await page.click('#replay-first');
    for (let i = 0; i < 5; i++) await page.click('#replay-forward');
    assert(await mind.getAttribute('data-step') === '5', `the strip's marker is at ${await mind.getAttribute('data-step')}`);
    // A click on the strip moves the replay there.
    await page.locator('#mind-strip').scrollIntoViewIfNeeded();
    const box = await page.locator('#mind-strip').boundingBox();
    const cw = box.width / age;
    await page.mouse.click(box.x + cw * 11.5, box.y + 3);
    assert(Number(await page.textContent('#replay-step')) === 12, `a click on column 12 shows step ${await page.textContent('#replay-step')}`);
    assert(/step 12 · hidden 0: /.test(await page.innerText('#mind-caption')), `caption "${await page.innerText('#mind-caption')}"`);
    await page.locator('#replay-card').screenshot({ path: path.join(ART, '07b-replay-mind.png') });
    // The same forward pass, run here in node, against the daemon's /best/life.
    const life = (await api('GET', `/api/v1/jobs/${state.jobId}/best/life`)).body;
    const genome = (await api('GET', `/api/v1/jobs/${state.jobId}/best`)).body;
    const cmp = compareLives(simulate(genome, state.job.config), life);
    assert(cmp.agree && cmp.steps === life.age, `node's forward pass and /best/life differ at step ${cmp.firstDifference}`);
  }, page);

  await step('the forward pass agrees with the daemon for every activation', async () => {
    // Random genomes of each activation (and a world with a second home, bounded), lived by
    // POST /api/v1/evaluate and by the browser's code: the same actions, positions and levels.
    let rng = 12345;
    const rand = () => { rng = (rng * 1103515245 + 12345) % 2147483648; return rng / 2147483648 * 2 - 1; };
    let steps = 0;
    for (const activation of ['linear', 'tanh', 'sigmoid', 'relu']) {
      for (const [hidden, context] of [[20, 15], [3, 0], [6, 6]]) {
        const network = { inputs: 5, hidden, context, outputs: 5, activation };
        const n = shapeOf(network);
        for (let trial = 0; trial < 5; trial++) {
          const genome = { format: 'ala-genome', version: 1, network, layout: ['w_in', 'w_ctx', 'b_hidden', 'w_out', 'b_out', 'context_init'],
            genes: Array.from({ length: n.length }, () => rand() * (trial + 1)) };
          const config = { world: { layout: ['H00E', '0000', '00H0', 'E000'], topology: trial % 2 ? 'bounded' : 'torus' }, network: { hidden, context, activation } };
          const res = await api('POST', '/api/v1/evaluate', { genome, config });
          assert(res.status === 200, `evaluate answered ${res.status}: ${JSON.stringify(res.body)}`);
          const mine = simulate(genome, config);
          const cmp = compareLives(mine, res.body);
          assert(cmp.agree, `${activation} ${hidden}/${context} trial ${trial}: differs at step ${cmp.firstDifference}`);
          for (let k = 0; k < mine.steps.length; k++) {
            assert(mine.steps[k].energy === res.body.steps[k].energy && mine.steps[k].maintenance === res.body.steps[k].maintenance, `${activation}: levels differ at step ${k + 1}`);
          }
          steps += mine.steps.length;
        }
      }
    }
    console.log(`  60 random genomes, ${steps} steps, all alike`);
  }, page);

  await step('the jobs list shows the finished job', async () => {
    await page.click('a[data-nav="jobs"]');
    const row = page.locator(`#jobs-table tr[data-job-id="${state.jobId}"]`);
    await row.waitFor();
    assert((await row.getAttribute('data-status')) === 'completed', 'job not completed in the list');
    const text = await row.innerText();
    assert(text.includes('e2e-watch'), 'job name missing in the list');
    await shotAxe(page, '08-jobs-list');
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
    // No arm has test worlds: no test-world card and no test columns, not zeros.
    assert(await page.locator('#study-test-card').isHidden(), 'a test-world card without test worlds');
    assert(!(await page.locator('table').last().innerText()).includes('Test mean age'), 'test columns without test worlds');
    await shotAxe(page, '08b-study');
    await link.click();
    await page.locator('#job-study a', { hasText: `study #${state.studyId}` }).waitFor();
  }, page);

  await step('a study with held-out test worlds shows their figures for that arm only (issue 16)', async () => {
    const layout = ['H000', '0000', '000E', '0E00'];
    const posted = await api('POST', '/api/v1/studies', {
      name: 'tested', seed: 3, seeds: 3,
      base: { agent: { max_age: 15 }, ga: { population: 60, max_generations: 40 } },
      variants: {
        'held-out': { test_worlds: [{ layout }, { layout, topology: 'bounded' }, { generate: { rows: 4, cols: 4, count: 2, seed: 9 } }] },
        plain: {},
      },
    });
    assert(posted.status === 201, `study answered ${posted.status}`);
    await page.goto(`${BASE}/#/studies/${posted.body.id}`);
    await page.locator('#study-status .badge', { hasText: 'completed' }).waitFor({ timeout: 60000 });
    await until('the test-world table and all six runs', async () =>
      (await page.locator('#study-test tbody tr').count()) === 1 && (await page.locator('#study-runs tr').count()) === 6, 20000);
    const s = (await api('GET', `/api/v1/studies/${posted.body.id}`)).body;
    const t = s.result.arms[0].test;
    assert(t && s.result.arms[1].test === null, 'the API has test figures for the wrong arms');
    const row = page.locator('#study-test tbody tr[data-arm="held-out"]');
    const cells = await row.locator('td').allInnerTexts();
    const pct = (x) => `${(100 * x).toFixed(1)}%`;
    assert(cells[2] === String(t.lives), `lives cell "${cells[2]}"`);
    assert(cells[4] === `${pct(t.survived.min)} / ${pct(t.survived.median)} / ${pct(t.survived.max)}`, `survived cell "${cells[4]}"`);
    assert(cells[5] === `${t.all_survived} of ${t.runs}`, `all-survived cell "${cells[5]}"`);
    assert((await page.locator('#study-test tbody tr[data-arm="plain"]').count()) === 0, 'a row for the arm without test worlds');
    const survived = await page.locator('#study-runs td.test-survived').allInnerTexts();
    assert(survived.length === 6, `${survived.length} test-survived cells`);
    assert(survived.slice(3).every((c) => c === '–'), `the plain arm's runs show "${survived.slice(3)}"`);
    assert(survived.slice(0, 3).every((c) => /%$/.test(c)), `the held-out arm's runs show "${survived.slice(0, 3)}"`);
    await shotAxe(page, '08c-study-test-worlds');
  }, page);

  await step('the studies list: reached from the navigation, filtered by tag and name, sortable (issue 29, point 3)', async () => {
    const tagged = {
      name: 'e2e-tagged', seed: 4, seeds: 2, tags: ['e2e', 'paper'], metadata: { by: 'e2e' },
      base: { agent: { max_age: 15 }, ga: { population: 40, max_generations: 20 } },
      variants: { a: {}, b: { world: { topology: 'bounded' } } },
    };
    const posted = await api('POST', '/api/v1/studies', tagged);
    assert(posted.status === 201, `study answered ${posted.status} ${JSON.stringify(posted.body)}`);
    state.taggedStudy = posted.body.id;
    const all = (await api('GET', '/api/v1/studies')).body.studies;
    assert(JSON.stringify(all.find((x) => x.id === state.taggedStudy).tags) === '["e2e","paper"]', 'the list does not carry the study\'s tags');
    // The jobs list marks a study's jobs, linking to the study.
    await page.goto(`${BASE}/#/`);
    const studyJob = posted.body.jobs[0].id;
    await page.locator(`#jobs-table tr[data-job-id="${studyJob}"] a.study-link`).waitFor();
    assert(await page.getAttribute(`#jobs-table tr[data-job-id="${studyJob}"] a.study-link`, 'href') === `#/studies/${state.taggedStudy}`, 'the study job does not link its study');
    await page.click('a[data-nav="studies"]');
    await page.waitForURL(/#\/studies$/);
    // The view marks its entry once it has drawn (the URL changes first).
    await until('the navigation marks Studies', async () => (await page.getAttribute('a[data-nav="studies"]', 'aria-current')) === 'page', 10000);
    await until('every study listed', async () => (await page.locator('#studies-table tbody tr').count()) === all.length, 10000);
    const row = page.locator(`#studies-table tr[data-study-id="${state.taggedStudy}"]`);
    const cells = await row.locator('td').allInnerTexts();
    assert(cells.some((c) => c.includes('e2e') && c.includes('paper')), `no tags in the row: ${cells}`);
    assert(cells[3] === '2', `arms cell "${cells[3]}"`);
    // Sorted by name, then the other way.
    await page.click('#studies-table th[data-key="name"] button');
    const names = await page.locator('#studies-table tbody td[data-label="Name"]').allInnerTexts();
    assert(names.join() === names.slice().sort((x, y) => x.localeCompare(y, undefined, { numeric: true })).join(), `names not sorted: ${names}`);
    assert(await page.getAttribute('#studies-table th[data-key="name"]', 'aria-sort') === 'ascending', 'aria-sort');
    // The tag filter (the daemon's tag=), kept in the URL.
    await page.fill('#studies-tag', 'paper');
    await page.click('#studies-apply');
    await until('only the tagged study', async () => (await page.locator('#studies-table tbody tr').count()) === 1
      && (await page.locator(`#studies-table tr[data-study-id="${state.taggedStudy}"]`).count()) === 1
      && (await page.innerText('#studies-status')) === '1 study tagged paper', 10000);
    assert(page.url().endsWith('#/studies?tag=paper'), `the filter is not in the URL: ${page.url()}`);
    await shotAxe(page, '08d-studies-tagged');
    await page.fill('#studies-tag', '');
    await page.fill('#studies-name', 'tested');
    await page.click('#studies-apply');
    await until('only the study named "tested"', async () => {
      const rows = await page.locator('#studies-table tbody td[data-label="Name"]').allInnerTexts();
      return rows.length === 1 && rows[0] === 'tested';
    }, 10000);
    await page.fill('#studies-name', 'no such study');
    await page.click('#studies-apply');
    await until('none', async () => (await page.innerText('#studies-status')).startsWith('No studies named'), 10000);
    // A tag in a row filters by it; a name opens the study.
    await page.goto(`${BASE}/#/studies`);
    await page.locator(`#studies-table tr[data-study-id="${state.taggedStudy}"] a.tag`, { hasText: 'e2e' }).click();
    await until('filtered by the clicked tag', async () => page.url().endsWith('#/studies?tag=e2e') && (await page.locator('#studies-table tbody tr').count()) === 1, 10000);
    await page.locator(`#studies-table tr[data-study-id="${state.taggedStudy}"] td[data-label="Name"] a`).click();
    await page.waitForURL(new RegExp(`#/studies/${state.taggedStudy}$`));
    await page.locator('#study-title', { hasText: 'e2e-tagged' }).waitFor();
    assert(await page.getAttribute('#study-meta', 'data-tags') === 'e2e,paper', 'the study page does not show its tags');
    await until('its metadata', async () => JSON.stringify(JSON.parse(await page.locator('#study-metadata-json').textContent())) === '{"by":"e2e"}', 5000);
  }, page);

  await step('a study page: learning curves per arm (the median of its runs present), a link comparing the arms, a sortable run table', async () => {
    const s = (await api('GET', `/api/v1/studies/${state.studyId}`)).body;
    await page.goto(`${BASE}/#/studies/${state.studyId}`);
    await page.locator('#study-status .badge', { hasText: 'completed' }).waitFor({ timeout: 60000 });
    const arms = [...new Set(s.jobs.map((j) => j.arm))];
    // Every run's records of each arm, from the API.
    const byArm = {};
    for (const j of s.jobs) {
      const recs = (await api('GET', `/api/v1/jobs/${j.id}/stats?limit=10000`)).body.stats;
      (byArm[j.arm] = byArm[j.arm] || []).push(...recs);
    }
    const total = Object.values(byArm).reduce((n, r) => n + r.length, 0);
    const gens = Object.values(byArm).map((recs) => Math.max(...recs.map((r) => r.generation)));
    await until('one curve per arm', async () => Number(await page.getAttribute('#study-curves #chart-best', 'data-series')) === arms.length
      && Number(await page.getAttribute('#study-curves #chart-best', 'data-points')) === gens.reduce((a, b) => a + b, 0), 20000);
    assert(total >= Number(await page.getAttribute('#study-curves #chart-best', 'data-points')), 'more points than records');
    const data = await page.evaluate(() => document.querySelector('#study-curves #chart-best').__uplot.data.map((c) => Array.from(c)));
    const median = (v) => { const x = v.slice().sort((a, b) => a - b); const m = x.length >> 1; return x.length % 2 ? x[m] : (x[m - 1] + x[m]) / 2; };
    arms.forEach((arm, k) => {
      for (let i = 0; i < data[0].length; i++) {
        const present = byArm[arm].filter((r) => r.generation === i + 1).map((r) => r.best);
        const want = present.length ? median(present) : null;
        assert(data[1 + k][i] === want, `arm ${arm}, generation ${i + 1}: curve ${data[1 + k][i]}, the median of its ${present.length} runs there ${want}`);
      }
    });
    const armRows = await page.locator('#study-arm-links li').count();
    assert(armRows === arms.length, `${armRows} arm rows`);
    await shotAxe(page, '08e-study-curves');
    // The run table sorts by any column.
    await page.click('#study-runs-table th[data-key="generations"] button');
    const g = (await page.locator('#study-runs td[data-label="Generations"]').allInnerTexts()).map(Number);
    assert(g.every((v, i) => i === 0 || g[i - 1] >= v), `runs not sorted by generations: ${g}`);
    assert(await page.getAttribute('#study-runs-table th[data-key="generations"]', 'aria-sort') === 'descending', 'aria-sort');
    await page.click('#study-runs-table th[data-key="arm"] button');
    const a = await page.locator('#study-runs td[data-label="Arm"]').allInnerTexts();
    assert(a.join() === a.slice().sort().join(), `runs not sorted by arm: ${a}`);
    // Compare the arms: every run of the study's jobs on one chart.
    const href = await page.getAttribute('#study-compare', 'href');
    assert(href === `#/compare?runs=${s.jobs.map((j) => j.id).join(',')}`, `compare link ${href}`);
    await page.click('#study-compare');
    await page.waitForURL(/#\/compare\?runs=/);
    const runs = s.jobs.length * s.definition.runs_per_job;
    await until('every run of the study compared', async () => Number(await page.getAttribute('#chart-best', 'data-series')) === runs
      && Number(await page.getAttribute('#chart-best', 'data-points')) === total, 20000);
  }, page);

  await step('the form: every error at once beside its field, in plain words; nothing silently defaulted', async () => {
    await page.goto(BASE + '/#/new');
    await page.locator('[data-field="ga.population"] input').waitFor();
    let posted = 0;
    const onReq = (req) => { if (req.method() === 'POST' && req.url().endsWith('/api/v1/jobs')) posted++; };
    page.on('request', onReq);
    await page.fill('[data-field="ga.population"] input', 'abc');
    await page.fill('[data-field="runs"] input', '2.5');
    await page.fill('[data-field="agent.max_age"] input', '0');
    await page.fill('[data-field="ga.crossover_rate"] input', '0.4');
    await until('the live sum of the rates', async () => (await page.innerText('#rates-sum')).startsWith('0.9'), 5000);
    assert(await page.locator('#rates-sum.bad').count() === 1, 'a wrong sum is not marked');
    await page.click('#submit-job');
    const err = (f) => page.locator(`[data-field="${f}"] .field-error`).innerText();
    await until('the errors', async () => (await err('ga.population')).length > 0, 5000);
    const want = {
      'ga.population': '“abc” is not a number',
      runs: 'must be a whole number (got 2.5)',
      'agent.max_age': 'must be between 1 and 100000 (got 0)',
      'ga.rates': 'the three rates add up to 0.9; they must add up to 1',
    };
    for (const [f, text] of Object.entries(want)) assert((await err(f)) === text, `${f}: "${await err(f)}", expected "${text}"`);
    assert(await page.locator('.field.invalid').count() === 4, `${await page.locator('.field.invalid').count()} fields marked invalid`);
    assert((await err('ga.reproduction_rate')) === '', 'the sum error sits under reproduction_rate');
    assert(/4 fields need a change/.test(await page.innerText('#form-errors-head')), 'no count of the errors');
    assert(posted === 0, 'a job was submitted with errors in the form');
    assert(/#\/new/.test(page.url()), 'left the form with errors');
    await page.locator('[data-field="ga.population"]').scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(ART, '10-form-errors.png') });
    await axe(page, '10-form-errors');

    // A world without a home cell (and then without energy) gets a warning, in words.
    await page.locator('#layout-grid .cell[data-row="0"][data-col="0"]').click(); // H -> E
    await until('the no-home warning', async () => (await page.locator('#world-warnings li[data-warning="no-home"]').count()) === 1, 5000);
    const warn = await page.innerText('#world-warnings');
    assert(/no home cell.*within 10 steps.*max age \(500\)/.test(warn), `warning "${warn}"`);
    for (const [r, c] of [[0, 0], [2, 3], [3, 1]]) { // every E -> empty
      const cell = page.locator(`#layout-grid .cell[data-row="${r}"][data-col="${c}"]`);
      await cell.click();
      if ((await cell.getAttribute('data-kind')) === 'home') await cell.click();
    }
    await until('the no-energy warning', async () => (await page.locator('#world-warnings li[data-warning="no-energy"]').count()) === 1, 5000);
    await page.locator('[data-field="world.layout"]').screenshot({ path: path.join(ART, '10b-form-world-warning.png') });
    await page.click('#reset-defaults');
    await until('the reset form', async () => (await page.locator('#world-warnings li').count()) === 0 && (await page.inputValue('[data-field="ga.population"] input')) === '', 5000);

    // The daemon's own error (the job's memory cap) lands beside the field it names, without its path.
    allowed = [{ status: 400, url: '/api/v1/jobs' }];
    await page.fill('[data-field="runs"] input', '100');
    await page.fill('[data-field="ga.population"] input', '100000');
    await page.click('#submit-job');
    await until('the daemon error', async () => (await err('ga.population')).length > 0, 10000);
    const dtext = await err('ga.population');
    assert(/MiB/.test(dtext) && !/ga\.population/.test(dtext), `daemon error "${dtext}"`);
    assert(posted === 1, `${posted} requests`);

    // A cleared field means the default, and the placeholder says so.
    await page.fill('[data-field="runs"] input', '1');
    await page.fill('[data-field="ga.population"] input', '');
    await page.fill('[data-field="ga.max_generations"] input', '3');
    await page.fill('[data-field="name"] input', 'e2e-defaults');
    await page.click('#submit-job');
    await page.waitForURL(/#\/jobs\/\d+$/);
    const id = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
    assert(job.config.ga.population === state.defaults.ga.population && job.config.ga.max_generations === 3 && job.config.runs === 1,
      `the job runs with population ${job.config.ga.population}, ${job.config.ga.max_generations} generations, ${job.config.runs} runs`);
    page.off('request', onReq);
    // A small job gets whole-number generation ticks.
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 30000 });
    await until('the chart', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === 3, 10000);
    const ticks = (await page.getAttribute('#chart-best', 'data-xticks')).split(',');
    assert(ticks.length >= 2 && ticks.every((t) => /^\d+$/.test(t)), `x ticks ${ticks}`);
    console.log(`  x ticks of a 3-generation job: ${ticks.join(', ')}`);
    state.smallId = id;
  }, page);

  await step('a job with test worlds: test-age charts beside best and mean, and a world picker for the replay', async () => {
    // A job without test worlds has no test chart.
    await page.evaluate((id) => { location.hash = `#/jobs/${id}`; }, state.smallId);
    await until('the small job\'s charts', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === 3, 10000);
    assert(await page.locator('#chart-test_mean-box').isHidden(), 'a job without test worlds shows a test chart');
    assert(await page.locator('#replay-world').isHidden(), 'a job with one world offers a world picker');

    const cfg = { runs: 1, name: 'e2e-test-worlds', test_worlds: [{ generate: { rows: 4, cols: 4, count: 2, seed: 3 } }], ga: { population: 50, max_generations: 5 } };
    const made = await api('POST', '/api/v1/jobs', cfg);
    assert(made.status === 201 || made.status === 200, `create: ${made.status} ${JSON.stringify(made.body)}`);
    const id = made.body.id;
    await until('the test-worlds job to complete', async () => (await api('GET', `/api/v1/jobs/${id}`)).body.status === 'completed', 30000, 200);
    const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
    const tests = job.config.test_worlds;
    assert(Array.isArray(tests) && tests.length === 2 && tests.every((w) => Array.isArray(w.layout) && w.layout.length === 4), `stored test worlds ${JSON.stringify(tests)}`);
    const stats = (await api('GET', `/api/v1/jobs/${id}/stats`)).body;
    const recs = Array.isArray(stats) ? stats : stats.stats;
    assert(recs.length === 5 && recs.every((r) => Number.isFinite(r.test_mean) && r.test_survived >= 0 && r.test_survived <= 1), `stats records ${JSON.stringify(recs[0])}`);

    await page.evaluate((jid) => { location.hash = `#/jobs/${jid}`; }, id);
    await page.locator('#job-title', { hasText: 'e2e-test-worlds' }).waitFor();
    await until('the test-age chart', async () => Number(await page.getAttribute('#chart-test_mean', 'data-points')) === 5, 10000);
    assert(await page.locator('#chart-test_mean-box').isVisible(), 'the test-age chart is hidden');
    assert(await page.locator('#chart-test_survived-box').isVisible(), 'the test-survival chart is hidden');
    const title = await page.locator('#chart-test_mean .u-title').innerText();
    assert(title === 'Test age (held-out worlds)', `chart title "${title}"`);
    // The drawn values are the records' test_mean, generation by generation.
    const drawn = await page.evaluate(() => Array.from(document.getElementById('chart-test_mean').__uplot.data[1]));
    assert(JSON.stringify(drawn) === JSON.stringify(recs.map((r) => r.test_mean)), `drawn ${drawn}, records ${recs.map((r) => r.test_mean)}`);

    // The world picker: one training world, two test worlds; test world 1 is drawn as stored.
    const opts = await page.locator('#replay-world option').allInnerTexts();
    assert(JSON.stringify(opts) === JSON.stringify(['training world 0 (4×4)', 'test world 0 (4×4)', 'test world 1 (4×4)']), `options ${JSON.stringify(opts)}`);
    await page.selectOption('#replay-world', 'test-1');
    await page.click('#replay-best');
    await page.locator('#replay-title', { hasText: 'test world 1' }).waitFor();
    const life = (await api('GET', `/api/v1/jobs/${id}/best/life?test=1&world=1`)).body;
    assert(Number(await page.textContent('#replay-age')) === life.age, `replay age ${await page.textContent('#replay-age')}, daemon ${life.age}`);
    const kinds = await page.locator('#replay-grid .cell').evaluateAll((els) => els.map((e) => (e.classList.contains('home') ? 'H' : e.classList.contains('energy') ? 'E' : '0')).join(''));
    const want = tests[1].layout.join('').toUpperCase().replace(/[^HE]/g, '0');
    assert(kinds === want, `drawn layout ${kinds}, stored ${want}`);
    await page.click('#replay-play').catch(() => {});
    await page.click('#replay-first');
    const start = tests[1].start || job.config.agent.start;
    const at = await page.locator('#replay-grid .agent').evaluate((el) => el.parentElement && [Number(el.parentElement.dataset.row), Number(el.parentElement.dataset.col)]);
    assert(at && at[0] === start[0] && at[1] === start[1], `agent drawn at ${at}, start ${start}`);
    await shotAxe(page, '10c-test-worlds');

    // The summary's per-run replay lives that run's best genome in the picked world too: the
    // one run's best is the job's best, so it is /best/life's life there, drawn in that layout.
    await page.click('#replay-play').catch(() => {});
    await page.locator('#summary-table tbody tr[data-run="0"] button', { hasText: 'replay' }).click();
    await page.locator('#replay-title', { hasText: 'run 0, test world 1' }).waitFor();
    assert(Number(await page.textContent('#replay-age')) === life.age, `run 0's replay age ${await page.textContent('#replay-age')} in test world 1, daemon ${life.age}`);
    const runKinds = await page.locator('#replay-grid .cell').evaluateAll((els) => els.map((e) => (e.classList.contains('home') ? 'H' : e.classList.contains('energy') ? 'E' : '0')).join(''));
    assert(runKinds === want, `run 0 drawn in layout ${runKinds}, test world 1 is ${want}`);
    // Picking another world while a run's agent is shown replays that run there.
    await page.selectOption('#replay-world', 'train-0');
    await page.locator('#replay-title', { hasText: 'run 0, training world 0' }).waitFor();
    const trainLife = (await api('GET', `/api/v1/jobs/${id}/best/life?world=0`)).body;
    assert(Number(await page.textContent('#replay-age')) === trainLife.age, `run 0's replay age ${await page.textContent('#replay-age')} in training world 0, daemon ${trainLife.age}`);
  }, page);

  await step('the form sends several hidden layers and an optimiser preset, only its own fields; the replay computes both layers', async () => {
    await page.evaluate(() => { location.hash = '#/new'; });
    await page.locator('#new-job-form [data-field="network.hidden"] input').waitFor();
    const box = (f) => page.locator(`[data-field="${f}"]`);
    // Only the fields the kind reads are shown.
    assert(await box('optimiser.sigma').isHidden() && await box('optimiser.population').isHidden() && await box('optimiser.mutation').isHidden(), 'ga shows optimiser fields');
    await page.selectOption('#f-optimiser-kind', 'ga_plus');
    assert(await box('optimiser.mutation').isVisible() && await box('optimiser.sigma').isVisible() && await box('optimiser.population').isHidden(), 'ga_plus fields');
    await page.selectOption('#f-optimiser-mutation', 'replace');
    assert(await box('optimiser.sigma').isHidden(), 'ga_plus with replace shows sigma');
    await page.selectOption('#f-optimiser-kind', 'snes');
    assert(await box('optimiser.mutation').isHidden() && await box('optimiser.sigma').isVisible() && await box('optimiser.population').isVisible(), 'snes fields');
    // Errors in words, nothing sent.
    await page.fill('[data-field="network.hidden"] input', '6, 0');
    await page.fill('#f-optimiser-sigma', '-1');
    await page.fill('#f-optimiser-population', '3');
    await page.click('#submit-job');
    const err = (f) => page.locator(`[data-field="${f}"] .field-error`).innerText();
    await until('the errors', async () => (await err('network.hidden')).length > 0, 5000);
    assert((await err('network.hidden')) === 'layer 2 must be between 1 and 1000 (got 0)', `hidden: "${await err('network.hidden')}"`);
    assert((await err('optimiser.sigma')) === 'must be greater than 0 and at most 1000000 (got -1)', `sigma: "${await err('optimiser.sigma')}"`);
    assert((await err('optimiser.population')) === 'must be between 4 and 100000 (got 3)', `population: "${await err('optimiser.population')}"`);
    assert(/#\/new/.test(page.url()), 'left the form with errors');
    await page.fill('[data-field="network.hidden"] input', '6, 4');
    await page.fill('[data-field="network.context"] input', '6');
    await page.fill('#f-optimiser-sigma', '0.3');
    await page.fill('#f-optimiser-population', '20');
    await page.fill('[data-field="runs"] input', '1');
    await page.fill('[data-field="ga.max_generations"] input', '3');
    await page.fill('[data-field="name"] input', 'e2e-layers-snes');
    await page.click('#submit-job');
    await page.waitForURL(/#\/jobs\/\d+$/);
    const id = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
    assert(JSON.stringify(job.config.network.hidden) === '[6,4]' && job.config.network.context === 6, `network ${JSON.stringify(job.config.network)}`);
    const o = job.config.optimiser || {};
    assert(o.kind === 'snes' && o.sigma === 0.3 && o.population === 20 && !('mutation' in o), `optimiser ${JSON.stringify(o)}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 30000 });
    // The two-layer best agent in the replay: the browser's forward pass takes the daemon's
    // actions, and the strip says it draws the first layer.
    await page.click('#replay-best');
    await page.locator('#mind[data-agree]').waitFor();
    await page.click('#replay-play');
    const mind = page.locator('#mind');
    assert(await mind.getAttribute('data-agree') === 'true', `the mind disagrees: ${await page.innerText('#mind-status')}`);
    assert(await mind.getAttribute('data-hidden') === '6', `hidden rows ${await mind.getAttribute('data-hidden')}`);
    assert(/hidden layers \[6, 4\], the strip shows layer 1/.test(await page.innerText('#mind-status')), `status "${await page.innerText('#mind-status')}"`);
    const life = (await api('GET', `/api/v1/jobs/${id}/best/life`)).body;
    const genome = (await api('GET', `/api/v1/jobs/${id}/best`)).body;
    assert(JSON.stringify(genome.network.hidden) === '[6,4]', `genome network ${JSON.stringify(genome.network)}`);
    const cmp = compareLives(simulate(genome, job.config), life);
    assert(cmp.agree && cmp.steps === life.age, `node's forward pass and /best/life differ at step ${cmp.firstDifference}`);
    console.log(`  two-layer best agent: ${life.age} steps, the same actions in the browser and the daemon`);
    // "Run again" refills the layer list and the preset.
    await page.evaluate((jid) => { location.hash = `#/new?from=${jid}`; }, id);
    await until('the refilled form', async () => (await page.inputValue('[data-field="network.hidden"] input')) === '6, 4', 10000);
    assert((await page.inputValue('#f-optimiser-kind')) === 'snes' && (await page.inputValue('#f-optimiser-sigma')) === '0.3' && (await page.inputValue('#f-optimiser-population')) === '20', 'the preset is not refilled');
  }, page);

  await step('the form offers further variables; the grid cycles their letter; the replay shows a bar for each', async () => {
    await page.evaluate(() => { location.hash = '#/new'; });
    await page.locator('#add-variable').waitFor();
    // A bad variable is refused beside the table, nothing sent.
    await page.click('#add-variable');
    const row = page.locator('#variables-table .variable-row').first();
    await row.locator('input[aria-label="Name"]').fill('water');
    await row.locator('input[aria-label="Cell"]').fill('E');
    await page.click('#submit-job');
    const err = () => page.locator('[data-field="agent.variables"] .field-error').innerText();
    await until('the variable error', async () => (await err()).length > 0, 5000);
    assert(/variable 1: the cell E is taken by energy/.test(await err()), `variables: "${await err()}"`);
    await row.locator('input[aria-label="Cell"]').fill('W');
    await row.locator('input[aria-label="Cost per step"]').fill('0.05');
    // Cycling the cell at row 1, col 1: empty -> home -> energy -> W.
    const cell = page.locator('#layout-grid [data-row="1"][data-col="1"]');
    for (let k = 0; k < 3; k++) await cell.click();
    assert((await cell.getAttribute('data-kind')) === 'variable' && (await cell.innerText()) === 'W', `cell ${await cell.getAttribute('data-kind')}`);
    assert(/1 W/.test(await page.innerText('#layout-counts')), `counts "${await page.innerText('#layout-counts')}"`);
    await page.fill('[data-field="runs"] input', '1');
    await page.fill('[data-field="ga.max_generations"] input', '5');
    await page.fill('[data-field="name"] input', 'e2e-water');
    await page.click('#submit-job');
    await page.waitForURL(/#\/jobs\/\d+$/);
    const id = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
    const v = job.config.agent.variables;
    assert(v && v.length === 1 && v[0].name === 'water' && v[0].cell === 'W' && v[0].cost === 0.05, `variables ${JSON.stringify(v)}`);
    assert(job.config.world.layout[1][1] === 'W', `layout ${JSON.stringify(job.config.world.layout)}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 30000 });
    await page.click('#replay-best');
    await page.locator('#replay-variables [data-meter="water"]').waitFor();
    await page.locator('#mind[data-agree]').waitFor();
    assert(await page.locator('#mind').getAttribute('data-agree') === 'true', `the mind disagrees: ${await page.innerText('#mind-status')}`);
    assert((await page.locator('#replay-grid .cell.variable').count()) === 1, 'no water cell in the replay');
    await page.click('#replay-last');
    const life = (await api('GET', `/api/v1/jobs/${id}/best/life`)).body;
    const last = life.steps[life.steps.length - 1];
    const shown = await page.innerText('#replay-water');
    assert(Math.abs(Number(shown) - last.variables.water) < 0.006, `water bar ${shown} against ${last.variables.water}`);
    console.log(`  water best agent: ${life.age} steps, ended by ${life.cause}; water bar ${shown}`);
  }, page);

  await step('the form sends the senses and "Run again" keeps them; the replay shows what the agent sensed each step', async () => {
    await page.evaluate(() => { location.hash = '#/new'; });
    await page.locator('#senses').waitFor();
    // "cell" (the paper's five inputs) is always on; the others start off.
    assert(await page.isChecked('#sense-cell') && await page.isDisabled('#sense-cell'), 'cell is not always on');
    for (const s of ['neighbours', 'smell', 'drive', 'last_action']) assert(!(await page.isChecked(`#sense-${s}`)), `${s} starts ticked`);
    await page.check('#sense-last_action');
    await page.check('#sense-drive');
    await page.check('#sense-neighbours');
    await page.check('#sense-smell');
    await page.fill('[data-field="runs"] input', '1');
    await page.fill('[data-field="ga.max_generations"] input', '5');
    await page.fill('[data-field="name"] input', 'e2e-senses');
    await page.click('#submit-job');
    await page.waitForURL(/#\/jobs\/\d+$/);
    const id = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    state.sensesId = id;
    const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
    assert(JSON.stringify(job.config.agent.senses) === '["cell","neighbours","smell","drive","last_action"]', `senses ${JSON.stringify(job.config.agent.senses)}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 30000 });
    // A job without test worlds has no ceiling line.
    assert(await page.locator('#job-ceiling').isHidden(), 'a job without test worlds shows a ceiling');

    await page.click('#replay-best');
    await page.locator('#replay-senses').waitFor();
    await page.click('#replay-play').catch(() => {});
    const life = (await api('GET', `/api/v1/jobs/${id}/best/life`)).body;
    assert(Array.isArray(life.inputs) && life.inputs.length === 5 + 12 + 15 + 5 + 5, `inputs ${JSON.stringify(life.inputs)}`);
    const sensed = (k, name) => life.steps[k].inputs[life.inputs.indexOf(name)];
    // Frame k shows the inputs of step k + 1, each read off the page against the record.
    const check = async (k) => {
      await until(`the readout of step ${k + 1}`, async () => (await page.getAttribute('#replay-senses', 'data-step')) === String(k + 1), 5000);
      const ways = await page.locator('#senses-neighbours [data-way]:not([data-way="here"])').evaluateAll((els) => els.map((e) => ({ way: e.dataset.way, home: Number(e.dataset.home), energy: Number(e.dataset.energy), full: Number(e.dataset.full) })));
      assert(ways.length === 4, `${ways.length} neighbours drawn`);
      for (const w of ways) {
        const want = { way: w.way, home: sensed(k, `${w.way}_home`), energy: sensed(k, `${w.way}_energy_cell`), full: sensed(k, `${w.way}_full_energy_cell`) };
        assert(JSON.stringify(w) === JSON.stringify(want), `step ${k + 1}: drawn ${JSON.stringify(w)}, sensed ${JSON.stringify(want)}`);
      }
      const scents = await page.locator('#senses-scents td').evaluateAll((els) => els.map((e) => [e.closest('tr').dataset.scent, e.dataset.way, Number(e.dataset.value)]));
      assert(scents.length === 15, `${scents.length} scents shown`);
      for (const [kind, way, v] of scents) assert(v === sensed(k, `scent_${kind}_${way}`), `step ${k + 1}: scent ${kind} ${way} shown ${v}, sensed ${sensed(k, `scent_${kind}_${way}`)}`);
      const drive = await page.getAttribute('#senses-drive', 'data-ways');
      const wantDrive = ['here', 'north', 'east', 'south', 'west'].filter((w) => sensed(k, `drive_${w}`) === 1).join(',');
      assert(drive === wantDrive, `step ${k + 1}: drive shown toward "${drive}", sensed "${wantDrive}"`);
      const last = await page.getAttribute('#senses-last', 'data-action');
      const wantLast = k === 0 ? 'none' : life.steps[k - 1].action;
      assert(last === wantLast && ['stay', 'north', 'east', 'south', 'west'].filter((a) => sensed(k, `last_${a}`) === 1).join() === (k === 0 ? '' : wantLast), `step ${k + 1}: last action shown ${last}, sensed ${wantLast}`);
    };
    await page.click('#replay-first');
    await check(0);
    if (life.age > 1) {
      await page.click('#replay-forward');
      await check(1);
    }
    await shotAxe(page, '10f-senses');
    // The page's forward pass senses what the daemon's agent sensed: it takes the same actions.
    await page.locator('#mind[data-agree]').waitFor();
    assert(await page.locator('#mind').getAttribute('data-agree') === 'true', `the mind disagrees: ${await page.innerText('#mind-status')}`);
    const mine = simulate((await api('GET', `/api/v1/jobs/${id}/best`)).body, job.config);
    assert(mine.steps.every((st, k) => JSON.stringify(st.inputs) === JSON.stringify(life.steps[k].inputs)), 'node\'s forward pass senses other inputs than /best/life records');
    await page.click('#replay-last');
    await until('the readout after the last step', async () => /nothing \(the life has ended\)/.test(await page.innerText('#replay-senses')), 5000);
    console.log(`  senses best agent: ${life.age} steps, ${life.inputs.length} inputs; first sensed ${life.steps[0].inputs.slice(5, 17).join('')}`);

    // "Run again" ticks the job's senses.
    await page.evaluate((jid) => { location.hash = `#/new?from=${jid}`; }, id);
    await until('the refilled senses', async () => (await page.inputValue('[data-field="name"] input')) === 'e2e-senses', 10000);
    for (const s of ['neighbours', 'smell', 'drive', 'last_action']) assert(await page.isChecked(`#sense-${s}`), `Run again lost ${s}`);
    // A job of the paper's senses: nothing ticked, no senses readout in its replay.
    await page.evaluate((jid) => { location.hash = `#/new?from=${jid}`; }, state.smallId);
    await until('the small job\'s form', async () => (await page.locator('#senses').count()) === 1 && (await page.inputValue('[data-field="runs"] input')) !== '', 10000);
    for (const s of ['neighbours', 'smell', 'drive', 'last_action']) assert(!(await page.isChecked(`#sense-${s}`)), `the paper's agent has ${s}`);
  }, page);

  await step('"Run again…" of a job with several worlds submits its exact configuration; the JSON editor names a bad field (issue 29, point 1)', async () => {
    const cfg = {
      name: 'e2e-multi', runs: 2, seed: 11, tags: ['e2e', 'multi'], metadata: { purpose: 'run again', n: 1 },
      episodes: 2, fitness: { aggregate: 'min' },
      agent: { senses: ['cell', 'smell'], variables: [{ name: 'water', cell: 'W', initial: 1, max: 1, cost: 0.1, refill: 1, regrowth_delay: 0 }] },
      ga: { population: 30, max_generations: 5 },
      worlds: [{ layout: ['H0W0', '000E'] }, { layout: ['HW00', '0E00'], topology: 'bounded' }],
      test_worlds: [{ layout: ['H00E', 'W000'] }, { generate: { rows: 4, cols: 4, count: 1, seed: 3, variables: { water: 1 } } }],
    };
    const made = await api('POST', '/api/v1/jobs', cfg);
    assert(made.status === 201, `create: ${made.status} ${JSON.stringify(made.body)}`);
    const orig = made.body.config;
    await page.goto(`${BASE}/#/jobs/${made.body.id}`);
    await page.locator('#job-title', { hasText: 'e2e-multi' }).waitFor();
    await page.click('#job-again');
    await until('the JSON editor prefilled', async () => (await page.inputValue('#config-json')).trim().length > 0, 10000);
    deepEqual(JSON.parse(await page.inputValue('#config-json')), orig, 'the JSON editor does not hold the job\'s configuration');
    assert(await page.locator('#config-json-box').evaluate((d) => d.open), 'the JSON editor is closed on Run again');
    assert((await page.innerText('#config-json-note')).includes(`job #${made.body.id}`), 'no Run again note');
    // The World fields are not this job's worlds: said so, and no warning about their world.
    assert((await page.innerText('#world-note')).startsWith('This job trains in the 2 worlds of its “worlds” (and is tested in the 2 of its “test_worlds”)'), 'no note on the World fields');
    assert(await page.locator('#world-warnings li').count() === 0, 'warnings about a world the job does not have');
    await shotAxe(page, '12b-run-again-json');
    const posted = async () => {
      const [req] = await Promise.all([
        page.waitForRequest((r) => r.method() === 'POST' && /\/api\/v1\/jobs$/.test(new URL(r.url()).pathname)),
        page.click('#submit-job'),
      ]);
      return req.postDataJSON();
    };
    deepEqual(await posted(), orig, 'Run again did not submit the configuration unchanged');
    await page.waitForURL(/#\/jobs\/\d+$/);
    const againId = Number(page.url().match(/#\/jobs\/(\d+)$/)[1]);
    assert(againId !== made.body.id, 'no new job');
    deepEqual((await api('GET', `/api/v1/jobs/${againId}`)).body.config, orig, 'the new job\'s stored configuration differs');
    // A field changed in the form is laid over the configuration; everything else stays.
    await page.evaluate((jid) => { location.hash = `#/new?from=${jid}`; }, made.body.id);
    await until('the JSON editor prefilled again', async () => (await page.inputValue('#config-json')).includes('e2e-multi') && (await page.inputValue('[data-field="ga.population"] input')) === '30', 10000);
    await page.fill('[data-field="ga.population"] input', '31');
    const changed = structuredClone(orig);
    changed.ga.population = 31;
    deepEqual(await posted(), changed, 'a changed field is not laid over the configuration alone');
    await page.waitForURL(/#\/jobs\/\d+$/);
    // A bad member of the JSON: the daemon's problem details name the field, shown at the editor.
    await page.evaluate((jid) => { location.hash = `#/new?from=${jid}`; }, made.body.id);
    await until('the JSON editor prefilled once more', async () => (await page.inputValue('#config-json')).includes('e2e-multi'), 10000);
    const bad = structuredClone(orig);
    bad.worlds[1].layout[1] = '0X00';
    await page.fill('#config-json', JSON.stringify(bad, null, 2));
    allowed = [{ status: 400, url: '/api/v1/jobs' }];
    await page.click('#submit-job');
    await until('the JSON error', async () => (await page.innerText('#error-config-json')).length > 0, 10000);
    const said = await page.innerText('#error-config-json');
    assert(said.startsWith('worlds[1].layout[1]: ') && /X/.test(said), `JSON error "${said}"`);
    assert(await page.getAttribute('#error-config-json', 'data-field') === 'worlds[1].layout[1]', 'the field is not named');
    assert(/#\/new/.test(page.url()), 'left the form on a refused job');
    // Not JSON: said at once, nothing sent.
    await page.fill('#config-json', '{"runs": 2,');
    let sent = false;
    const onReq = (r) => { if (r.method() === 'POST' && /\/api\/v1\/jobs$/.test(new URL(r.url()).pathname)) sent = true; };
    page.on('request', onReq);
    await page.click('#submit-job');
    await until('the parse error', async () => (await page.innerText('#error-config-json')).startsWith('not valid JSON'), 5000);
    await sleep(300);
    page.off('request', onReq);
    assert(!sent, 'a configuration that is not JSON was sent');
    await shotAxe(page, '12c-json-error');
  }, page);

  await step('a job with test worlds shows held-out survival against the ceiling, dashed on the test chart', async () => {
    // Energy 4 steps east or 4 steps west of home on one ring of 11: an agent that knows its
    // world lives in both, one with the paper's senses in at most one (the black-box test).
    const cfg = { runs: 1, name: 'e2e-ceiling', ga: { population: 50, max_generations: 5 },
      test_worlds: [{ layout: ['H000E000000'] }, { layout: ['H000000E000'] }] };
    const made = await api('POST', '/api/v1/jobs', cfg);
    assert(made.status === 201, `create: ${made.status} ${JSON.stringify(made.body)}`);
    const id = made.body.id;
    await until('the ceiling job to complete', async () => (await api('GET', `/api/v1/jobs/${id}`)).body.status === 'completed', 30000, 200);
    const ceiling = (await api('GET', `/api/v1/jobs/${id}/ceiling`)).body;
    assert(ceiling.fraction === 1 && ceiling.blind && ceiling.blind.fraction === 0.5, `ceiling ${JSON.stringify(ceiling)}`);
    const recs = (await api('GET', `/api/v1/jobs/${id}/stats`)).body.stats;
    const survived = recs[recs.length - 1].test_survived;
    await page.evaluate((jid) => { location.hash = `#/jobs/${jid}`; }, id);
    await page.locator('#job-title', { hasText: 'e2e-ceiling' }).waitFor();
    await until('the ceiling line', async () => (await page.getAttribute('#job-ceiling', 'data-ceiling')) === '1' && (await page.getAttribute('#job-ceiling', 'data-survived')) !== '', 10000);
    const text = await page.innerText('#job-ceiling');
    const want = `held-out survival ${Math.round(survived * 1000) / 10}% · ceiling 100% (an agent that knew each world) · paper’s senses at most 50%`;
    assert(text === want, `ceiling line "${text}", want "${want}"`);
    assert(Number(await page.getAttribute('#job-ceiling', 'data-survived')) === survived, 'the survival shown is not the last record\'s');
    // The dashed lines on the test-survival chart: listed, and drawn on its canvas.
    await until('the chart\'s lines', async () => (await page.getAttribute('#chart-test_survived', 'data-lines')) === '1,0.5', 10000);
    const green = await page.evaluate(() => {
      const u = document.getElementById('chart-test_survived').__uplot;
      const ok = getComputedStyle(document.documentElement).getPropertyValue('--ok').trim();
      const m = ok.match(/^#(..)(..)(..)$/);
      const [r, g, b] = m.slice(1).map((x) => parseInt(x, 16));
      const y = Math.round(u.valToPos(1, 'y', true));
      const { left, width } = u.bbox;
      const px = u.ctx.getImageData(left, y - 1, width, 3).data;
      let n = 0;
      for (let i = 0; i < px.length; i += 4) if (Math.abs(px[i] - r) < 40 && Math.abs(px[i + 1] - g) < 40 && Math.abs(px[i + 2] - b) < 40 && px[i + 3] > 100) n++;
      return n;
    });
    assert(green > 50, `the ceiling line is not drawn (${green} pixels of its colour)`);
    await shotAxe(page, '10g-ceiling');
    console.log(`  ceiling job: "${text}"`);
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
    const gen = async () => Number(await row.locator('.progress').getAttribute('data-slowest'));
    const text = await row.locator('.progress-text').innerText();
    assert(/^0 of 1 run finished · slowest at generation \d+ of 1000000$/.test(text), `progress text "${text}"`);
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
    // A request of the page in flight while the job goes (a refresh after its status events)
    // may meet the 404 of the deleted job: Chromium logs it, and it is expected.
    allowed = [{ status: 404, url: `/api/v1/jobs/${body.id}` }];
    await page.click('#job-delete'); // the confirm() is accepted
    await page.waitForURL(/#\/$/);
    assert((await api('GET', `/api/v1/jobs/${body.id}`)).status === 404, 'the job still exists');
  }, page);

  // --- extend (issue 26): a finished job taken on to more generations while its page is open --
  // No energy cell: no run ever solves, so each stops at its limit and may be extended; 20
  // generations end in about a second, and an extension to hundreds of thousands runs until it
  // is cancelled.
  const EXT = { name: 'e2e-extend', runs: 1, seed: 4, world: { layout: ['H000', '0000', '0000', '0000'] }, ga: { population: 300, max_generations: 20 } };
  const points = async () => Number(await page.getAttribute('#chart-best', 'data-points'));

  await step('a job extended through the API while its page is open runs again, then shows the new generations', async () => {
    const { status, body } = await api('POST', '/api/v1/jobs', EXT);
    assert(status === 201, `submit answered ${status}`);
    state.extendId = body.id;
    await page.goto(`${BASE}/#/jobs/${body.id}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 60000 });
    await until('every generation drawn', async () => (await points()) === 20, 20000);
    assert(await page.locator('#job-extend').isVisible(), 'no Extend… on a job that stopped at its limit');
    await sleep(2500); // past the stream's reconnection (retry: 2000): the page waits past the end
    const extended = await api('POST', `/api/v1/jobs/${body.id}/extend`, { max_generations: 500000 });
    assert(extended.status === 200, `extend answered ${extended.status}`);
    await page.locator('#job-status .badge', { hasText: 'running' }).waitFor({ timeout: 20000 });
    await until('generations past the first 20 drawn without a reload', async () => (await points()) > 25, 20000, 200);
    await until('the live note', async () => (await page.innerText('#live-note')) === '● live', 10000);
    assert(/up to 500000 generations/.test(await page.innerText('#job-meta')), `meta "${await page.innerText('#job-meta')}"`);
    assert(await page.locator('#job-extend').isHidden(), 'Extend… offered on a running job');
    await shot(page, '09c-extended-running');
    // The list shows it running again too.
    await page.goto(`${BASE}/#/`);
    const row = page.locator(`#jobs-table tr[data-job-id="${body.id}"]`);
    await until('the extended job running in the list', async () => (await row.getAttribute('data-status')) === 'running', 10000);
    assert((await api('POST', `/api/v1/jobs/${body.id}/cancel`)).status === 200, 'cancel failed');
  }, page);

  await step('the Extend… button: a bad max_generations is named beside it, a good one runs the job again', async () => {
    const id = state.extendId;
    await page.goto(`${BASE}/#/jobs/${id}`);
    await page.locator('#job-status .badge', { hasText: 'cancelled' }).waitFor({ timeout: 30000 });
    const before = await until('the history drawn', async () => { const n = await points(); return n > 20 ? n : null; }, 20000);
    await page.click('#job-extend');
    allowed = [{ status: 400, url: `/api/v1/jobs/${id}/extend` }];
    await page.fill('#extend-max', '5');
    await page.click('#extend-submit');
    await until('the refusal named', async () => (await page.getAttribute('#extend-error', 'data-field')) === 'max_generations', 10000);
    const said = await page.innerText('#extend-error');
    assert(/^max_generations: /.test(said), `extend error "${said}"`);
    assert(await page.locator('#job-status .badge', { hasText: 'cancelled' }).count() === 1, 'a refused extend changed the job');
    await page.fill('#extend-max', '1000000');
    await page.click('#extend-submit');
    await page.locator('#job-status .badge', { hasText: 'running' }).waitFor({ timeout: 20000 });
    assert(await page.locator('#job-extend-form').isHidden(), 'the form stays open after an extend');
    await until('new generations drawn', async () => (await points()) > before + 5, 20000, 200);
    await shot(page, '09d-extended-by-button');
    assert((await api('POST', `/api/v1/jobs/${id}/cancel`)).status === 200, 'cancel failed');
    await page.locator('#job-status .badge', { hasText: 'cancelled' }).waitFor({ timeout: 30000 });
    await page.goto(`${BASE}/#/`);
    assert((await api('DELETE', `/api/v1/jobs/${id}`)).status === 204, 'delete failed');
  }, page);

  // --- the 4-run job where runs solve early beside a 20,000-generation run ----------------
  // Seed 16, population 500: runs 0, 2 and 3 solve at generations 75, 156 and 43; run 1 never
  // reaches age 500 and runs all 20,000 generations (about 15 s on two cores). A second job
  // in a world without energy cells dies in 10 steps a life: 20,000 cheap generations, for a
  // comparison of more than 40,000 points.
  const LONG = { name: 'e2e-long', seed: 16, runs: 4, ga: { population: 500, max_generations: 20000 } };
  const FLAT = { name: 'e2e-flat', seed: 1, runs: 1, world: { layout: ['H000', '0000', '0000', '0000'] }, ga: { population: 10, max_generations: 20000 } };

  await step('a 4-run job: runs that solve early, one that runs 20,000 generations; progress is honest', async () => {
    const a = await api('POST', '/api/v1/jobs', LONG);
    const b = await api('POST', '/api/v1/jobs', FLAT);
    assert(a.status === 201 && b.status === 201, `submit answered ${a.status}, ${b.status}`);
    state.longId = a.body.id;
    state.flatId = b.body.id;
    await page.goto(`${BASE}/#/jobs/${state.longId}`);
    // While it runs: "x of 4 runs finished · slowest at generation g of 20000", never the furthest run.
    const seen = await until('three runs finished while the fourth runs', async () => {
      const job = (await api('GET', `/api/v1/jobs/${state.longId}`)).body;
      if (job.status !== 'running') throw new Error(`the job is ${job.status} already`);
      const text = await page.locator('#job-progress .progress-text').innerText();
      const done = job.runs.filter((r) => r.status === 'completed').length;
      return done === 3 && /^3 of 4 runs finished · slowest at generation \d+ of 20000$/.test(text) ? text : null;
    }, 120000, 200);
    const slowest = Number(seen.match(/generation (\d+)/)[1]);
    assert(slowest < 20000, 'the slowest run is not the one still running');
    assert((await page.innerText('#live-note')) === '● live', `live note "${await page.innerText('#live-note')}"`);
    await shot(page, '20-long-job-running');
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 180000 });
    const job = (await api('GET', `/api/v1/jobs/${state.longId}`)).body;
    state.long = job;
    const gens = job.runs.map((r) => r.generation);
    console.log(`  generations per run: ${gens.join(', ')}; solved: ${job.runs.map((r) => r.solved).join(', ')}`);
    assert(job.runs.filter((r) => r.solved).length === 3 && gens.includes(20000), `expected 3 early solvers and a 20,000-generation run, got ${gens}`);
    await until('every point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === gens.reduce((x, y) => x + y, 0), 30000);
    assert((await page.locator('#job-progress .progress-text').innerText()) === '4 of 4 runs finished', 'final progress text');
    // The summary row: solved 3 of 4, median generations to solution.
    const solvedGens = job.runs.filter((r) => r.solved).map((r) => r.generation).sort((x, y) => x - y);
    const foot = await page.innerText('#summary-footer');
    assert(foot === `solved 3 of 4 · median generations to solution ${solvedGens[1]}`, `summary row "${foot}"`);
    await shotAxe(page, '21-long-job-done');
  }, page);

  await step('the summary and jobs tables sort by any column', async () => {
    const order = async (sel) => page.locator(`${sel} tbody tr`).evaluateAll((rows) => rows.map((r) => r.dataset.run ?? r.dataset.jobId));
    await page.click('#summary-table th[data-key="generations"] button');
    const byGen = state.long.runs.slice().sort((x, y) => y.generation - x.generation).map((r) => String(r.run));
    assert((await order('#summary-table')).join() === byGen.join(), `descending generations: ${await order('#summary-table')}`);
    assert(await page.getAttribute('#summary-table th[data-key="generations"]', 'aria-sort') === 'descending', 'aria-sort');
    await page.click('#summary-table th[data-key="generations"] button');
    assert((await order('#summary-table')).join() === byGen.slice().reverse().join(), 'ascending generations');
    await page.goto(`${BASE}/#/`);
    await page.locator(`#jobs-table tr[data-job-id="${state.longId}"]`).waitFor();
    await page.click('#jobs-table th[data-key="best"] button');
    const bests = await page.locator('#jobs-table tbody tr td[data-label="Best age"]').evaluateAll((tds) => tds.map((td) => Number(td.textContent)));
    assert(bests.every((v, i) => i === 0 || bests[i - 1] >= v || Number.isNaN(v)), `best ages not descending: ${bests}`);
    await page.click('#jobs-table th[data-key="name"] button');
    const names = await page.locator('#jobs-table tbody tr td[data-label="Name"] a.job-name').allInnerTexts();
    assert(names.join() === names.slice().sort((x, y) => x.localeCompare(y, undefined, { numeric: true })).join(), `names not sorted: ${names}`);
    await shot(page, '22-jobs-sorted');
  }, page);

  await step('the charts: fill time, linked cursor, readout with ended runs, zoom, legend', async () => {
    const total = state.long.runs.reduce((x, r) => x + r.generation, 0);
    await page.goto('about:blank');
    await page.goto(`${BASE}/#/jobs/${state.longId}`);
    await until('every point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === total, 30000, 20);
    const r = await page.evaluate((n) => (window.__alaChartRenders || []).find((x) => x.points === 2 * n), total);
    const l = await page.evaluate(() => window.__alaJobLoad);
    timings.push(`job page, ${total} points per chart (${2 * total} in both): drawn in ${r.ms.toFixed(1)} ms once the data was in; `
      + `history asked for ${l.job.toFixed(0)} ms after navigation, ${l.records} records in (${l.via}) ${(l.end - l.job).toFixed(0)} ms later, all drawn ${r.at.toFixed(0)} ms after navigation`);
    assert(l.via === 'fetch', `a finished job's history came by ${l.via}`);
    console.log(`  ${timings[timings.length - 1]}`);
    // The readout: the generation and each run's value; runs that ended show their last value.
    const over = page.locator('#chart-best .u-over');
    const ob = await over.boundingBox();
    await page.mouse.move(ob.x + ob.width * 0.5, ob.y + ob.height * 0.5);
    await until('the readout', async () => (await page.locator('#readout-generation').count()) === 1, 5000);
    const gen = Number(await page.getAttribute('#readout-generation', 'data-generation'));
    assert(gen > 1000, `generation ${gen} at mid-chart`);
    const readout = await page.innerText('#chart-readout');
    for (const run of state.long.runs.filter((x) => x.solved)) {
      assert(readout.includes(`ended at ${run.generation}`), `the readout lacks run ${run.run}'s last value: ${readout}`);
    }
    const idxBest = await page.getAttribute('#chart-best', 'data-cursor-idx');
    const idxMean = await page.getAttribute('#chart-mean', 'data-cursor-idx');
    assert(idxBest === String(gen - 1) && idxMean === idxBest, `cursors not linked: best ${idxBest}, mean ${idxMean}`);
    await page.locator('.chart-group').screenshot({ path: path.join(ART, '23-readout.png') });
    // Zoom: a drag on one chart zooms both; a double-click resets both.
    await page.mouse.move(ob.x + ob.width * 0.1, ob.y + ob.height * 0.5);
    await page.mouse.down();
    await page.mouse.move(ob.x + ob.width * 0.3, ob.y + ob.height * 0.5, { steps: 5 });
    await page.mouse.up();
    const scale = async (id) => [Number(await page.getAttribute(id, 'data-xmin')), Number(await page.getAttribute(id, 'data-xmax'))];
    await until('both charts zoomed', async () => { const [a, b] = [await scale('#chart-best'), await scale('#chart-mean')]; return a[1] < 10000 && a[0] === b[0] && a[1] === b[1]; }, 5000);
    console.log(`  zoomed both charts to generations ${(await scale('#chart-best')).map(Math.round).join('-')}`);
    await page.mouse.dblclick(ob.x + ob.width * 0.5, ob.y + ob.height * 0.5);
    await until('both charts reset', async () => (await scale('#chart-best'))[1] >= 20000 && (await scale('#chart-mean'))[1] >= 20000, 5000);
    // Legend: hiding run 1 in one chart hides it in both.
    await page.locator('#chart-best .u-legend .u-series', { hasText: 'run 1' }).click();
    await until('run 1 hidden in both', async () => (await page.locator('#chart-best .u-legend .u-series.u-off', { hasText: 'run 1' }).count()) === 1
      && (await page.locator('#chart-mean .u-legend .u-series.u-off', { hasText: 'run 1' }).count()) === 1, 5000);
    await page.locator('#chart-mean .u-legend .u-series', { hasText: 'run 1' }).click();
    await until('run 1 back in both', async () => (await page.locator('.u-legend .u-series.u-off', { hasText: 'run 1' }).count()) === 0, 5000);
  }, page);

  await step('the charts: log axes, smoothing, the band of the runs, PNG and CSV per chart', async () => {
    const series = state.long.runs.length;
    await page.check('#chart-logx');
    await until('a log generation axis', async () => (await page.locator('#chart-best.log-x').count()) === 1 && (await page.locator('#chart-mean.log-x').count()) === 1, 5000);
    const xt = (await page.getAttribute('#chart-best', 'data-xticks')).split(',');
    assert(xt.includes('1') && xt.includes('10') && xt.includes('10000') && xt.every((t) => /^[125]0*$/.test(t)), `log x ticks ${xt}`);
    await page.check('#chart-logy');
    await until('a log age axis', async () => (await page.locator('#chart-best.log-y').count()) === 1, 5000);
    const yt = (await page.getAttribute('#chart-mean', 'data-yticks')).split(',');
    assert(yt.length >= 2 && yt.every((t) => /^[125]0*$/.test(t)), `log y ticks ${yt}`);
    await page.locator('#charts-card').screenshot({ path: path.join(ART, '24-log-axes.png') });
    // The band: off by default; median, lowest and highest of the runs that reached each
    // generation, a run that ended early not carried forward (issue 29, point 2).
    assert(!(await page.isChecked('#chart-band')), 'the band is on by default');
    assert(await page.locator('#chart-best .u-legend .u-series.u-off', { hasText: 'median' }).count() === 1, 'the median drawn by default');
    await page.check('#chart-band');
    await until('the band shown', async () => (await page.locator('#chart-best .u-legend .u-series:not(.u-off)', { hasText: 'median' }).count()) === 1, 5000);
    const data = await page.evaluate(() => document.getElementById('chart-best').__uplot.data.map((c) => Array.from(c)));
    const i = 999; // generation 1000: runs 0, 2, 3 ended long before, run 1 still going
    assert(data[series + 1][i] === data[2][i] && data[series + 2][i] === data[2][i] && data[series + 3][i] === data[2][i],
      `band at generation 1000: ${data[series + 1][i]}, ${data[series + 2][i]}, ${data[series + 3][i]}; run 1 alone there at ${data[2][i]}`);
    const firstEnd = Math.min(...state.long.runs.map((r) => r.generation));
    const at0 = state.long.runs.map((r) => data[1 + r.run][firstEnd - 1]).sort((x, y) => x - y);
    assert(data[series + 1][firstEnd - 1] === (at0[1] + at0[2]) / 2, `median at generation ${firstEnd} (every run there): ${data[series + 1][firstEnd - 1]}, runs ${at0}`);
    await page.locator('#charts-card').screenshot({ path: path.join(ART, '24b-band.png') });
    await page.uncheck('#chart-band');
    await until('the band hidden', async () => (await page.locator('#chart-best .u-legend .u-series.u-off', { hasText: 'median' }).count()) === 1, 5000);
    // Smoothing: the drawn mean line is the EMA of the raw one.
    await page.uncheck('#chart-logx');
    await page.uncheck('#chart-logy');
    const raw = await page.evaluate(() => Array.from(document.getElementById('chart-mean').__uplot.data[2]));
    await page.fill('#chart-smooth', '0.9');
    await page.dispatchEvent('#chart-smooth', 'input');
    await until('the smoothed line', async () => (await page.innerText('#chart-smooth-value')) === '0.90', 5000);
    const sm = await page.evaluate(() => Array.from(document.getElementById('chart-mean').__uplot.data[2]));
    let acc = 0;
    let worst = 0;
    for (let k = 0; k < 200; k++) { acc = acc * 0.9 + 0.1 * raw[k]; worst = Math.max(worst, Math.abs(sm[k] - acc / (1 - 0.9 ** (k + 1)))); }
    assert(worst < 1e-9 && sm[0] === raw[0] && sm.some((v, k) => Math.abs(v - raw[k]) > 0.1), `smoothing is not the EMA (worst ${worst})`);
    // The raw values stay, faint, under the smoothed lines (point 5): one per run shown.
    await until('raw lines under the smoothed ones', async () => Number(await page.getAttribute('#chart-best', 'data-raw-lines')) === series
      && Number(await page.getAttribute('#chart-mean', 'data-raw-lines')) === series, 5000);
    await page.locator('#chart-best .u-legend .u-series', { hasText: 'run 1' }).click();
    await until('run 1 raw line hidden with it', async () => Number(await page.getAttribute('#chart-best', 'data-raw-lines')) === series - 1, 5000);
    await page.locator('#chart-best .u-legend .u-series', { hasText: 'run 1' }).click();
    await page.locator('#charts-card').screenshot({ path: path.join(ART, '25-smoothed.png') });
    await page.fill('#chart-smooth', '0');
    await page.dispatchEvent('#chart-smooth', 'input');
    await until('no raw lines without smoothing', async () => (await page.getAttribute('#chart-best', 'data-raw-lines')) === '0', 5000);
    // Per-chart downloads.
    const [png] = await Promise.all([page.waitForEvent('download'), page.click('#chart-best-png')]);
    const pngFile = path.join(ART, 'chart-best.png');
    await png.saveAs(pngFile);
    const bytes = fs.readFileSync(pngFile);
    assert(bytes.subarray(1, 4).toString() === 'PNG' && bytes.length > 5000, `not a PNG chart (${bytes.length} bytes)`);
    const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#chart-mean-csv')]);
    const csvFile = path.join(ART, 'chart-mean.csv');
    await csv.saveAs(csvFile);
    const lines = fs.readFileSync(csvFile, 'utf8').trim().split('\n');
    assert(lines[0] === 'generation,run 0,run 1,run 2,run 3,median,min,max', `CSV header ${lines[0]}`);
    assert(lines.length === 20001, `${lines.length - 1} CSV rows`);
    const stats = (await api('GET', `/api/v1/jobs/${state.longId}/stats?run=1&after=9999&limit=1`)).body.stats[0];
    assert(Number(lines[10000].split(',')[2]) === stats.mean, `CSV generation 10000 run 1: ${lines[10000]}, API ${stats.mean}`);
  }, page);

  await step('comparison: runs of several jobs overlaid, more than 40,000 points, summary row', async () => {
    await until('the flat job done', async () => (await api('GET', `/api/v1/jobs/${state.flatId}`)).body.status === 'completed', 120000, 500);
    await page.goto(`${BASE}/#/jobs/${state.longId}`);
    await page.click('#job-compare');
    await page.waitForURL(/#\/compare\?runs=/);
    await page.locator(`#compare-picker .picker-job[data-job-id="${state.flatId}"]`).waitFor();
    // Add the flat job's run and run 0 of the first watched job.
    await page.check(`#compare-picker input[data-key="${state.flatId}.0"]`);
    await page.check(`#compare-picker input[data-key="${state.jobId}.0"]`);
    const total = state.long.runs.reduce((x, r) => x + r.generation, 0) + 20000 + state.job.runs[0].generation;
    await until('every picked point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === total, 30000, 20);
    assert(Number(await page.getAttribute('#chart-best', 'data-series')) === 6, 'not 6 series');
    assert(/runs=/.test(page.url()) && page.url().includes(`${state.flatId}.0`), `the pick is not in the URL: ${page.url()}`);
    const foot = await page.innerText('#compare-footer');
    const solved = state.long.runs.filter((r) => r.solved).map((r) => r.generation).sort((x, y) => x - y);
    assert(foot === `solved 3 of 6 · median generations to solution ${solved[1]}`, `summary row "${foot}"`);
    // Fill time of a comparison of more than 40,000 points per chart, loaded fresh from its URL.
    const url = page.url();
    await page.goto('about:blank');
    await page.goto(url);
    await until('every picked point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === total, 30000, 20);
    const r = await page.evaluate((n) => (window.__alaChartRenders || []).find((x) => x.points === 2 * n), total);
    timings.push(`comparison, ${total} points per chart (${2 * total} in both): drawn ${r.ms.toFixed(1)} ms after the data; ${r.at.toFixed(0)} ms after navigation (fetch included)`);
    console.log(`  ${timings[timings.length - 1]}`);
    await page.click('#compare-table th[data-key="generations"] button');
    const gens = await page.locator('#compare-table tbody td[data-label="Generations"]').allInnerTexts();
    assert(gens.map(Number).every((v, i, a) => i === 0 || a[i - 1] >= v), `comparison not sorted: ${gens}`);
    await page.check('#chart-logx');
    await shotAxe(page, '26-compare');
  }, page);

  await step('a 10-run job, live and done: the median at each generation is that of the runs that reached it (issue 29, point 2)', async () => {
    const ten = await api('POST', '/api/v1/jobs', { name: 'e2e-ten', seed: 7, runs: 10, ga: { population: 300, max_generations: 1500 } });
    assert(ten.status === 201, `submit answered ${ten.status}`);
    state.tenId = ten.body.id;
    await page.goto(`${BASE}/#/jobs/${state.tenId}`);
    await page.locator('#chart-band').waitFor();
    assert(!(await page.isChecked('#chart-band')), 'the band is on by default');
    await page.check('#chart-band');
    const snapshot = () => page.evaluate(() => {
      const el = document.getElementById('chart-best');
      const u = el.__uplot;
      return u ? { series: Number(el.dataset.series), data: u.data.map((c) => Array.from(c)) } : null;
    });
    const median = (v) => { const x = v.slice().sort((a, b) => a - b); const m = x.length >> 1; return x.length % 2 ? x[m] : (x[m - 1] + x[m]) / 2; };
    // Every generation: the band is the median, lowest and highest of exactly the runs with a value there.
    const verify = (snap, when) => {
      const S = snap.series;
      const cols = snap.data.slice(1, 1 + S);
      const [med, lo, hi] = [snap.data[S + 1], snap.data[S + 2], snap.data[S + 3]];
      for (let i = 0; i < snap.data[0].length; i++) {
        const present = cols.map((c) => c[i]).filter((v) => v !== null && v !== undefined);
        const want = present.length ? [median(present), Math.min(...present), Math.max(...present)] : [null, null, null];
        assert(med[i] === want[0] && lo[i] === want[1] && hi[i] === want[2],
          `${when}, generation ${i + 1}: band ${med[i]} (${lo[i]}-${hi[i]}), the ${present.length} runs there give ${want[0]} (${want[1]}-${want[2]})`);
      }
    };
    // Live: runs 2 at a time (2 threads), so some runs are ahead, some behind, some not started.
    const live = await until('runs at different generations while the job runs', async () => {
      const snap = await snapshot();
      if (!snap || snap.series !== 10) return null;
      const lens = snap.data.slice(1, 11).map((c) => { let k = c.length; while (k > 0 && (c[k - 1] === null || c[k - 1] === undefined)) k--; return k; });
      const job = (await api('GET', `/api/v1/jobs/${state.tenId}`)).body;
      const started = lens.filter((l) => l > 0);
      return job.status === 'running' && started.length >= 2 && Math.min(...started) < Math.max(...lens) ? { snap, lens } : null;
    }, 90000, 150);
    verify(live.snap, `live (runs at ${live.lens.join(', ')})`);
    console.log(`  live check with runs at generations ${live.lens.join(', ')}`);
    await shotAxe(page, '27-ten-runs-live');
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor({ timeout: 180000 });
    const job = (await api('GET', `/api/v1/jobs/${state.tenId}`)).body;
    const total = job.runs.reduce((x, r) => x + r.generation, 0);
    await until('every point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === total, 30000);
    const done = await snapshot();
    verify(done, 'done');
    // The readout says how many runs the median is of, at the hovered generation.
    const ob = await page.locator('#chart-best .u-over').boundingBox();
    await page.mouse.move(ob.x + ob.width * 0.9, ob.y + ob.height * 0.5);
    await until('the readout', async () => (await page.locator('#chart-readout .band-row td').count()) >= 1, 5000);
    const gen = Number(await page.getAttribute('#readout-generation', 'data-generation'));
    const n = Number(await page.getAttribute('#chart-readout .band-row td', 'data-n'));
    const want = job.runs.filter((r) => r.generation >= gen).length;
    assert(n === want, `the readout's median at generation ${gen} is of ${n} runs, ${want} reached it (runs at ${job.runs.map((r) => r.generation)})`);
  }, page);

  await step('keyboard and screen readers: the list refresh keeps the focus, legend entries are buttons, canvases labelled (issue 29, point 8)', async () => {
    assert(await page.locator('#app').getAttribute('aria-live') === null, 'the whole <main> is aria-live');
    // The jobs list redraws every 2 s: a link focused in it stays focused across redraws.
    await page.goto(`${BASE}/#/`);
    await page.locator(`#jobs-table tr[data-job-id="${state.longId}"]`).waitFor();
    const link = `#jobs-table tr[data-job-id="${state.longId}"] td[data-label="Name"] a.job-name`;
    await page.focus(link);
    const updated = await page.innerText('#jobs-status');
    await until('two refreshes of the list', async () => (await page.innerText('#jobs-status')) !== updated, 10000);
    await sleep(2200);
    const focused = await page.evaluate(() => {
      const el = document.activeElement;
      const row = el && el.closest('tr');
      return { tag: el ? el.tagName : null, job: row ? row.dataset.jobId : null, connected: Boolean(el && el.isConnected) };
    });
    assert(focused.tag === 'A' && focused.job === String(state.longId) && focused.connected, `the focus moved to ${JSON.stringify(focused)}`);
    await page.keyboard.press('Tab');
    const next = await page.evaluate(() => document.activeElement && document.activeElement !== document.body);
    assert(next, 'Tab after a refresh went nowhere');
    // A job page: the canvases say what they draw; the legend is reached and pressed by keyboard.
    await page.goto(`${BASE}/#/jobs/${state.longId}`);
    const total = state.long.runs.reduce((x, r) => x + r.generation, 0);
    await until('every point drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) === total, 30000);
    const label = await page.getAttribute('#chart-best canvas', 'aria-label');
    assert(await page.getAttribute('#chart-best canvas', 'role') === 'img' && /^Best age per generation: 4 lines \(run 0, run 1, run 2, run 3\), generations 1 to 20000/.test(label), `canvas label "${label}"`);
    const entry = page.locator('#chart-best .u-legend th[role="button"]', { hasText: 'run 1' });
    await entry.focus();
    assert(await entry.getAttribute('aria-pressed') === 'true', 'run 1 not pressed while shown');
    await page.keyboard.press('Enter');
    await until('run 1 hidden in both by Enter', async () => (await page.locator('#chart-mean .u-legend .u-series.u-off', { hasText: 'run 1' }).count()) === 1
      && (await entry.getAttribute('aria-pressed')) === 'false', 5000);
    await page.keyboard.press(' ');
    await until('run 1 back by Space', async () => (await page.locator('.u-legend .u-series.u-off', { hasText: 'run 1' }).count()) === 0, 5000);
    const buttons = await page.locator('#chart-best .u-legend th[role="button"]').count();
    assert(buttons === 5, `${buttons} legend buttons (4 runs and the median)`);
  }, page);

  await step('run states told apart in the bars; Cancel asks first (issue 29, point 10)', async () => {
    // Solved (full, green) and completed at the limit (full, grey) on the 4-run job.
    await page.goto(`${BASE}/#/jobs/${state.longId}`);
    await page.locator('#job-progress .runbar').first().waitFor();
    const bars = await page.locator('#job-progress .runbar').evaluateAll((els) => els.map((e) => ({ state: e.dataset.state, bg: getComputedStyle(e.firstElementChild).backgroundColor })));
    const solved = bars.filter((b) => b.state === 'solved');
    const limit = bars.filter((b) => b.state === 'completed');
    assert(solved.length === 3 && limit.length === 1 && solved[0].bg !== limit[0].bg, `bars ${JSON.stringify(bars)}`);
    assert((await page.getAttribute('#job-progress .runbars', 'aria-label')).includes('run 1: completed'), 'the bars say nothing to a screen reader');
    // A cancelled run: an amber hatched track, the part done grey; Cancel asked first.
    const made = await api('POST', '/api/v1/jobs', { name: 'e2e-cancel-ask', runs: 1, world: { layout: ['H000', '0000', '0000', '0000'] }, ga: { population: 300, max_generations: 1000000 } });
    await page.goto(`${BASE}/#/jobs/${made.body.id}`);
    await page.locator('#job-status .badge', { hasText: 'running' }).waitFor({ timeout: 20000 });
    dialogs.length = 0;
    await page.click('#job-cancel');
    await page.locator('#job-status .badge', { hasText: 'cancelled' }).waitFor({ timeout: 20000 });
    assert(dialogs.length === 1 && dialogs[0].startsWith(`Cancel job ${made.body.id}?`), `dialogs ${JSON.stringify(dialogs)}`);
    const bar = page.locator('#job-progress .runbar').first();
    // Read once the bar is drawn as cancelled (a bar caught while the page redraws it has no
    // computed style yet).
    let look = null;
    await until('the cancelled bar', async () => {
      if ((await bar.getAttribute('data-state')) !== 'cancelled') return false;
      look = await bar.evaluate((e) => ({ img: getComputedStyle(e).backgroundImage, width: e.firstElementChild.style.width }));
      return look.img !== '';
    }, 10000);
    assert(look.img.includes('repeating-linear-gradient') && look.width !== '100%', `cancelled bar ${JSON.stringify(look)}`);
    await shotAxe(page, '28-cancelled-bar');
    // Leave the page first: its poll of a job deleted under it would log a 404.
    await page.goto('about:blank');
    assert((await api('DELETE', `/api/v1/jobs/${made.body.id}`)).status === 204, 'delete failed');
  }, page);

  // --- a daemon of this test's own: queued and deleted states, stopped and restarted ------
  if (process.env.E2E_ALAD && process.env.E2E_TMP) {
    const own = { port: await freePort(), db: path.join(process.env.E2E_TMP, 'restart.db'), proc: null };
    const OWN = `http://127.0.0.1:${own.port}`;
    const startOwn = async () => {
      const log = fs.openSync(path.join(process.env.E2E_TMP, 'restart.log'), 'a');
      own.proc = spawn(process.env.E2E_ALAD, ['serve', '--db', own.db, '--bind', '127.0.0.1', '--port', String(own.port), '--workers', '1',
        '--web', path.join(here, '..', '..', 'web', 'dist')], { stdio: ['ignore', log, log] });
      await until('the own daemon ready', async () => (await fetch(`${OWN}/readyz`)).ok, 30000, 100);
    };
    const stopOwn = async () => {
      const p = own.proc;
      const exited = new Promise((r) => p.once('exit', r));
      p.kill('SIGTERM');
      await exited;
    };
    // Runs that never end (no energy cell), one worker: the second job waits in the queue.
    const FOREVER = { runs: 1, world: { layout: ['H000', '0000', '0000', '0000'] }, ga: { population: 300, max_generations: 1000000 } };

    await step('a queued job says so (no "live" over an empty chart); a job deleted elsewhere offers nothing', async () => {
      await startOwn();
      const a = (await api('POST', '/api/v1/jobs', { ...FOREVER, name: 'e2e-forever' }, OWN)).body;
      await until('the first job running', async () => (await api('GET', `/api/v1/jobs/${a.id}`, undefined, OWN)).body.status === 'running', 20000);
      const b = (await api('POST', '/api/v1/jobs', { ...FOREVER, name: 'e2e-queued' }, OWN)).body;
      state.own = { a: a.id, b: b.id, OWN };
      await page.goto(`${OWN}/#/jobs/${b.id}`);
      await page.locator('#job-status .badge', { hasText: 'queued' }).waitFor();
      await until('the queued state', async () => /^Queued \(position 1\)/.test(await page.innerText('#chart-empty')), 10000);
      const note = await page.innerText('#live-note');
      assert(!/live/.test(note), `a queued job shows "${note}"`);
      assert(await page.locator('#job-downloads').isHidden(), 'downloads offered before the first generation');
      assert(await page.locator('#job-cancel').isVisible(), 'no Cancel for a queued job');
      await shotAxe(page, '30-queued');
      // Deleted while the page is open: cancel then delete it through the API.
      allowed = [{ status: 404, url: `/api/v1/jobs/${b.id}` }];
      await api('POST', `/api/v1/jobs/${b.id}/cancel`, undefined, OWN);
      assert((await api('DELETE', `/api/v1/jobs/${b.id}`, undefined, OWN)).status === 204, 'delete failed');
      await page.locator('#job-deleted').waitFor({ timeout: 15000 });
      assert(await page.locator('#job-status .badge', { hasText: 'deleted' }).count() === 1, 'no deleted badge');
      for (const sel of ['#job-cancel', '#job-delete', '#dl-genome', '#dl-csv', '#dl-json', '#replay-best', '#chart-best']) {
        assert(await page.locator(sel).count() === 0, `a deleted job still offers ${sel}`);
      }
      await shotAxe(page, '31-deleted');
    }, page);

    await step('the daemon stopped and restarted while the page is open: a neutral banner, then live again', async () => {
      const { a } = state.own;
      await page.goto(`${OWN}/#/`);
      await page.locator(`#jobs-table tr[data-job-id="${a}"][data-status="running"]`).waitFor({ timeout: 15000 });
      await page.evaluate((id) => { location.hash = `#/jobs/${id}`; }, a);
      await page.locator('#live-note', { hasText: 'live' }).waitFor({ timeout: 15000 });
      await until('points', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > 0, 15000);
      allowedText = [/ERR_CONNECTION_REFUSED|ERR_EMPTY_RESPONSE|ERR_CONNECTION_RESET|Failed to load resource|EventSource/];
      allowed = [{ status: 503, url: '/' }];
      await stopOwn();
      await page.locator('#daemon-banner').waitFor({ state: 'visible', timeout: 15000 });
      assert((await page.innerText('#daemon-banner')) === 'Daemon unreachable, retrying…', 'banner text');
      await until('the badge to drop "running"', async () => (await page.innerText('#job-status')) === 'status unknown', 10000);
      const colors = await page.evaluate(() => {
        const c = (el) => getComputedStyle(el).color;
        const ok = getComputedStyle(document.documentElement).getPropertyValue('--ok').trim();
        const probe = document.createElement('span');
        probe.style.color = ok;
        document.body.append(probe);
        const okColor = getComputedStyle(probe).color;
        probe.remove();
        return { banner: c(document.getElementById('daemon-banner')), note: c(document.getElementById('live-note')), ok: okColor, noteText: document.getElementById('live-note').textContent };
      });
      assert(colors.banner !== colors.ok && colors.note !== colors.ok, `the banner or note is green: ${JSON.stringify(colors)}`);
      assert(colors.noteText === 'daemon unreachable, retrying…', `live note "${colors.noteText}"`);
      // Nothing that needs the daemon can be pressed while it is down.
      for (const sel of ['#job-cancel', '#replay-best', '#dl-genome', '#dl-csv', '#dl-json']) {
        assert(await page.isDisabled(sel), `${sel} enabled while the daemon is down`);
      }
      await shotAxe(page, '32-daemon-down');
      // The jobs list (the page is already loaded: the router needs no daemon) says the same.
      await page.evaluate(() => { location.hash = '#/'; });
      await until('the list', async () => (await page.locator(`#jobs-table tr[data-job-id="${a}"]`).count()) === 1
        && (await page.locator(`#jobs-table tr[data-job-id="${a}"] td[data-label="Status"]`).innerText()) === 'status unknown', 10000);
      assert(await page.locator('#daemon-banner').isVisible(), 'no banner on the jobs list');
      await page.locator('#jobs-table').screenshot({ path: path.join(ART, '32b-jobs-daemon-down.png') });
      await page.evaluate((id) => { location.hash = `#/jobs/${id}`; }, a);
      await until('the job page, unknown', async () => (await page.innerText('#job-status')) === 'status unknown', 10000);
      const before = Number(await page.getAttribute('#chart-best', 'data-points'));
      await sleep(2500); // the page keeps retrying
      await startOwn();
      await page.locator('#daemon-banner').waitFor({ state: 'hidden', timeout: 20000 });
      await page.locator('#job-status .badge', { hasText: 'running' }).waitFor({ timeout: 20000 });
      await page.locator('#live-note', { hasText: 'live' }).waitFor({ timeout: 20000 });
      assert(!(await page.isDisabled('#job-cancel')) && !(await page.isDisabled('#dl-csv')), 'Cancel or a download still disabled with the daemon back');
      await until('the chart growing again', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > before + 5, 30000, 200);
      await shot(page, '33-daemon-back');
      await api('POST', `/api/v1/jobs/${a}/cancel`, undefined, OWN);
      await page.locator('#job-status .badge', { hasText: 'cancelled' }).waitFor({ timeout: 15000 });
      // Leave the page before the daemon goes: a poll still in flight would otherwise fail in
      // the next step, whose console must stay clean.
      await page.goto('about:blank');
      await stopOwn();
    }, page);
  }

  await step('phone width and dark theme stay readable', async () => {
    await page.setViewportSize({ width: 390, height: 844 });
    await page.goto(`${BASE}/#/jobs/${state.jobId}`);
    await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor();
    await until('charts drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > 0);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert(overflow <= 1, `the page is ${overflow}px wider than a phone`);
    await shotAxe(page, '11-phone-job');
    const wide = () => page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    if (state.longId) {
      await page.goto(`${BASE}/#/jobs/${state.longId}`);
      await until('the long job drawn', async () => Number(await page.getAttribute('#chart-best', 'data-points')) > 20000, 30000);
      await page.click('#replay-best');
      await page.locator('#mind[data-agree="true"]').waitFor();
      assert(await wide() <= 1, `the long job's page is ${await wide()}px wider than a phone`);
      assert(await page.locator('#chart-logx').isVisible() && await page.locator('#chart-best-png').isVisible(), 'chart tools hidden on a phone');
      await shot(page, '11b-phone-long-job');
      await page.goto(`${BASE}/#/compare?runs=${state.longId},${state.flatId}`);
      await until('the comparison drawn', async () => Number(await page.getAttribute('#chart-best', 'data-series')) === 5, 30000);
      assert(await wide() <= 1, `the comparison is ${await wide()}px wider than a phone`);
      await shotAxe(page, '11c-phone-compare');
    }
    await page.goto(`${BASE}/#/new`);
    await page.locator('#layout-grid').waitFor();
    assert(await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth) <= 1, 'the form is wider than a phone');
    await page.screenshot({ path: path.join(ART, '12-phone-form.png') });
    if (state.sensesId) {
      // The senses readout beside the replay fits a phone too.
      await page.goto(`${BASE}/#/jobs/${state.sensesId}`);
      await page.locator('#job-status .badge', { hasText: 'completed' }).waitFor();
      await page.click('#replay-best');
      await page.locator('#senses-scents').waitFor();
      await page.click('#replay-play').catch(() => {});
      assert(await wide() <= 1, `the senses job's replay is ${await wide()}px wider than a phone`);
      await shot(page, '12b-phone-senses');
    }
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
    await shotAxe(page, '13-dark-job');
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
fs.writeFileSync(path.join(ART, 'timings.txt'), timings.join('\n') + (timings.length ? '\n' : ''));
const passed = results.filter((r) => r.ok).length;
const failed = results.length - passed;
console.log(`screenshots in ${ART}`);
console.log(`axe-core: ${axed.length} page states checked, ${axed.reduce((n, x) => n + x.violations, 0)} violations (${axed.filter((x) => x.violations).map((x) => x.what).join(', ') || 'none'})`);
console.log(`e2e: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);

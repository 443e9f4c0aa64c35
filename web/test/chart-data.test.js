// node --test: the numbers behind the charts (web/src/chart-data.js), the sortable table's
// summary line and the progress of a job, on hand-made data.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ema, band, columnsOf, lastIndex, chartCsv, logLabels, WHOLE_INCRS, medianSeries } from '../src/chart-data.js';
import { solvedSummary, median } from '../src/table.js';
import { progressOf, displayStatus } from '../src/progress.js';

test('ema: weight 0 is the identity; the first value is unbiased; holes stay holes', () => {
  assert.deepEqual(ema([1, 2, 3], 0), [1, 2, 3]);
  const s = ema([10, null, 20], 0.5);
  assert.equal(s[0], 10); // (0.5*10) / (1-0.5)
  assert.equal(s[1], null);
  // acc = 0.5*5 + 0.5*20 = 12.5; / (1 - 0.25) = 16.666...
  assert.ok(Math.abs(s[2] - 12.5 / 0.75) < 1e-12);
});

test('columns: generations 1..G, holes where a run has no record', () => {
  const series = [{ recs: [{ best: 1 }, { best: 2 }, { best: 3 }] }, { recs: [{ best: 5 }, undefined] }];
  const { xs, cols } = columnsOf(series, 'best');
  assert.deepEqual(xs, [1, 2, 3]);
  assert.deepEqual(cols, [[1, 2, 3], [5, null, null]]);
  assert.deepEqual(cols.map(lastIndex), [2, 0]);
});

test('band: only the runs present at a generation; nothing carried forward', () => {
  // Run 1 solved at generation 1 (ended), run 2 lags at generation 2: neither is carried on.
  const cols = [[10, 20, 30, 40], [500, null, null, null], [7, 8, null, null]];
  const b = band(cols, 4);
  assert.deepEqual(b.med, [10, 14, 30, 40]);
  assert.deepEqual(b.lo, [7, 8, 30, 40]);
  assert.deepEqual(b.hi, [500, 20, 30, 40]);
  assert.deepEqual(b.n, [3, 2, 1, 1]);
});

test('band: the median of 10 runs, one lagging, is the median of the runs present', () => {
  // Nine runs at generation 100, one lagging at 40 (live: it has not got further yet).
  const G = 100;
  const cols = Array.from({ length: 10 }, (_, r) => Array.from({ length: G }, (_, i) => (r === 9 && i >= 40 ? null : (r * 37 + i * 11) % 500)));
  const b = band(cols, G);
  const median = (v) => { const s = v.slice().sort((x, y) => x - y); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
  for (let i = 0; i < G; i++) {
    const present = cols.map((c) => c[i]).filter((v) => v !== null);
    assert.equal(present.length, i < 40 ? 10 : 9);
    assert.equal(b.med[i], median(present), `generation ${i + 1}`);
    assert.equal(b.lo[i], Math.min(...present));
    assert.equal(b.hi[i], Math.max(...present));
    assert.equal(b.n[i], present.length);
  }
  // Where the lagging run has values, they count (it is not dropped).
  assert.equal(b.med[10], median(cols.map((c) => c[10])));
});

test('chartCsv: a column per run, then median, min and max', () => {
  const series = [
    { label: 'run 0', ended: true, recs: [{ mean: 1 }, { mean: 3 }] },
    { label: 'run 1', ended: false, recs: [{ mean: 2 }] },
  ];
  assert.equal(chartCsv(series, 'mean'), 'generation,run 0,run 1,median,min,max\n1,1,2,1.5,1,2\n2,3,,3,3,3\n');
  assert.equal(chartCsv([{ label: 'job "a", run 0', recs: [{ mean: 1 }] }], 'mean').split('\n')[0], 'generation,"job ""a"", run 0",median,min,max');
});

test('ticks: whole-number increments only; log labels at 1, 2, 5 x 10^k', () => {
  assert.ok(WHOLE_INCRS.every(Number.isInteger));
  assert.deepEqual(WHOLE_INCRS.slice(0, 6), [1, 2, 5, 10, 20, 50]);
  assert.deepEqual(logLabels([1, 2, 3, 4, 5, 10, 30, 200, 20000]), ['1', '2', '', '', '5', '10', '', '200', '20000']);
});

test('summary line: solved x of n, median generations to solution', () => {
  const runs = [{ solved: true, generations: 75 }, { solved: false, generations: 20000 }, { solved: true, generations: 156 }, { solved: true, generations: 43 }];
  const s = solvedSummary(runs);
  assert.deepEqual([s.solved, s.total, s.median], [3, 4, 75]);
  assert.equal(s.text, 'solved 3 of 4 · median generations to solution 75');
  assert.equal(solvedSummary([{ solved: false, generations: 3 }]).text, 'solved 0 of 1');
  assert.equal(median([4, 1, 3, 2]), 2.5);
  assert.equal(median([]), null);
});

test('progress: runs finished of runs, and the slowest run still going', () => {
  const job = { status: 'running', config: { ga: { max_generations: 20000 } }, runs: [
    { run: 0, status: 'completed', generation: 75 }, { run: 1, status: 'running', generation: 812 },
    { run: 2, status: 'completed', generation: 156 }, { run: 3, status: 'queued', generation: 0 }] };
  const p = progressOf(job);
  assert.deepEqual([p.finished, p.total, p.slowest], [2, 4, 0]);
  assert.equal(p.text, '2 of 4 runs finished · slowest at generation 0 of 20000');
  job.runs[3].status = 'completed';
  assert.equal(progressOf(job).text, '3 of 4 runs finished · slowest at generation 812 of 20000');
  assert.equal(displayStatus(job), 'running');
  job.runs[1].status = 'queued';
  assert.equal(displayStatus(job), 'waiting');
});

test('medianSeries: an arm\'s curve is the median of its runs present at each generation', () => {
  const series = [
    { recs: [{ best: 1, mean: 1 }, { best: 3, mean: 2 }, { best: 9, mean: 4 }] },
    { recs: [{ best: 5, mean: 3 }] },
    { recs: [{ best: 2, mean: 2 }, { best: 7, mean: 6 }] },
  ];
  const m = medianSeries(series, ['best', 'mean']);
  assert.deepEqual(m.map((r) => r.best), [2, 5, 9]);
  assert.deepEqual(m.map((r) => r.mean), [2, 4, 4]);
  assert.deepEqual(m.map((r) => r.runs), [3, 2, 1]);
  assert.deepEqual(m.map((r) => r.generation), [1, 2, 3]);
});

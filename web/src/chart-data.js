// The numbers behind the charts, without the DOM: per-generation columns of a set of series
// (one per run), EMA smoothing, the band of the runs (median and range), whole-number ticks and
// the per-chart CSV. Pure functions, tested with `node --test` (web/test/chart-data.test.js).

/**
 * Exponential moving average as TensorBoard draws it: s_i = w s_(i-1) + (1-w) v_i, divided by
 * 1 - w^n (n values seen so far) so that the first points are not pulled towards zero. Holes
 * (null) stay holes and do not count. w = 0 returns the values unchanged.
 */
export function ema(values, w) {
  if (!(w > 0)) return values;
  const out = new Array(values.length);
  let acc = 0;
  let n = 0;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (v === null || v === undefined || !Number.isFinite(v)) { out[i] = null; continue; }
    acc = acc * w + (1 - w) * v;
    n++;
    out[i] = acc / (1 - Math.pow(w, n));
  }
  return out;
}

/** The median of a sorted array of numbers. */
function medianSorted(s) {
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/**
 * The band of the runs at each generation: the median, the smallest and the largest value of
 * the series that have reached that generation, and how many they are (n). Nothing is carried
 * forward: a run that ended (solved early, say) counts only up to its last generation, and a run
 * still running and behind the others counts up to where it is, so the median at a generation
 * is the median of exactly the runs that lived it (a lagging run neither drags the line down
 * nor is dropped where it has a value).
 * columns: arrays of equal length (null where a series has no value); length: of the result.
 */
export function band(columns, length) {
  const med = new Array(length);
  const lo = new Array(length);
  const hi = new Array(length);
  const n = new Array(length);
  const vals = [];
  for (let i = 0; i < length; i++) {
    vals.length = 0;
    for (let c = 0; c < columns.length; c++) {
      const v = columns[c][i];
      if (v !== null && v !== undefined && Number.isFinite(v)) vals.push(v);
    }
    n[i] = vals.length;
    if (!vals.length) { med[i] = lo[i] = hi[i] = null; continue; }
    vals.sort((a, b) => a - b);
    med[i] = medianSorted(vals);
    lo[i] = vals[0];
    hi[i] = vals[vals.length - 1];
  }
  return { med, lo, hi, n };
}

/** The last index of a column that holds a value, -1 if none. */
export function lastIndex(col) {
  for (let i = col.length - 1; i >= 0; i--) if (col[i] !== null && col[i] !== undefined) return i;
  return -1;
}

/**
 * Columns of one stats field: xs = 1..G (G the longest series), one array per series with null
 * where that generation is missing. series: [{recs: array indexed by generation-1}].
 */
export function columnsOf(series, key) {
  let gens = 0;
  for (const s of series) gens = Math.max(gens, s.recs.length);
  const xs = new Array(gens);
  for (let i = 0; i < gens; i++) xs[i] = i + 1;
  const cols = series.map((s) => {
    const out = new Array(gens);
    const recs = s.recs;
    for (let i = 0; i < gens; i++) {
      const r = recs[i];
      const v = r ? r[key] : undefined;
      out[i] = v === undefined || v === null ? null : v;
    }
    return out;
  });
  return { xs, cols };
}

/** Values for a log scale: zero and negatives cannot be drawn, so they become holes. */
export function positiveOnly(col) {
  return col.map((v) => (v !== null && v > 0 ? v : null));
}

/**
 * Whole-number ticks: the split increments the x axis may use (1, 2, 5 times a power of ten),
 * so a job of 3 generations is labelled 1, 2, 3 and never 1.5.
 */
export const WHOLE_INCRS = (() => {
  const out = [];
  for (let p = 1; p <= 1e7; p *= 10) out.push(p, 2 * p, 5 * p);
  return out;
})();

/** Labels of log-scale splits: only 1, 2 and 5 times a power of ten, so labels never crowd. */
export function logLabels(splits) {
  return splits.map((v) => {
    if (!(v > 0)) return '';
    const p = Math.pow(10, Math.floor(Math.log10(v) + 1e-9));
    const m = Math.round(v / p);
    return [1, 2, 5].includes(m) && Math.abs(v - m * p) < 1e-6 * p ? String(Math.round(v)) : '';
  });
}

const csvCell = (v) => {
  if (v === null || v === undefined) return '';
  const s = String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
};

/**
 * One chart as CSV: generation, one column per series (raw values, the chart's field), then the
 * band of the runs (median, min, max) computed from the raw values of the runs present at each
 * generation.
 */
export function chartCsv(series, key) {
  const { xs, cols } = columnsOf(series, key);
  const b = band(cols, xs.length);
  const lines = [['generation', ...series.map((s) => s.label), 'median', 'min', 'max'].map(csvCell).join(',')];
  for (let i = 0; i < xs.length; i++) {
    lines.push([xs[i], ...cols.map((c) => c[i]), b.med[i], b.lo[i], b.hi[i]].map(csvCell).join(','));
  }
  return lines.join('\n') + '\n';
}

/**
 * One series of the median of several at each generation, for every key: the records
 * ({generation, [key]: median, runs: how many series had a value}) of the series present at
 * each generation (band()), so an arm's learning curve is never pulled by runs that ended or
 * have not got there. series: [{recs: array indexed by generation-1}].
 */
export function medianSeries(series, keys) {
  let gens = 0;
  for (const s of series) gens = Math.max(gens, s.recs.length);
  const out = Array.from({ length: gens }, (_, i) => ({ generation: i + 1, runs: 0 }));
  for (const key of keys) {
    const { cols } = columnsOf(series, key);
    const b = band(cols, gens);
    for (let i = 0; i < gens; i++) {
      out[i][key] = b.med[i];
      out[i].runs = Math.max(out[i].runs, b.n[i]);
    }
  }
  return out;
}

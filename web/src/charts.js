// Age-per-generation charts (the paper's Figures 3 and 4), drawn by uPlot, as one group: the
// charts of a job (or of a comparison) share one cursor, one zoom and one legend (uPlot's
// cursor.sync), one readout (the generation and every series' value, the last value for a
// series that ended), log-x and log-y toggles, EMA smoothing, the band of the runs (median and
// range) and a PNG and CSV download per chart. A chart follows its container's width and the
// page's light or dark theme.
//
// CHARTS is the table of charts: one entry per stats field drawn. A new per-generation field
// (a test world's age, say) is one more entry.
import uPlot from 'uplot';
import { h, download } from './dom.js';
import { ema, band, columnsOf, lastIndex, positiveOnly, WHOLE_INCRS, logLabels, chartCsv } from './chart-data.js';

export const CHARTS = [
  // key: the field of the stats record; yTop: the top of the linear y axis, given the job's
  // configuration (null: from the data).
  { key: 'best', title: 'Best age', yTop: (config) => config?.agent?.max_age ?? null },
  { key: 'mean', title: 'Mean age', yTop: () => null },
  // The run's best genome in the held-out test worlds (docs/api.md, "test_worlds"): only a job
  // with test worlds has these fields, and their charts stay hidden until a record holds one.
  { key: 'test_mean', title: 'Test age (held-out worlds)', optional: true, yTop: (config) => config?.agent?.max_age ?? null },
  { key: 'test_survived', title: 'Test survival (held-out worlds)', optional: true, yLabel: 'fraction reaching max age', yFloor: 1, yTop: () => 1 },
];

const PALETTE = ['#2f7ed8', '#e4572e', '#29a36a', '#a05cd6', '#f0a202', '#17a2b8', '#d6336c', '#6c757d', '#8d6e63', '#3f51b5'];
export const runColor = (run) => PALETTE[((run % PALETTE.length) + PALETTE.length) % PALETTE.length];

const css = (name, fallback) => getComputedStyle(document.documentElement).getPropertyValue(name).trim() || fallback;
let groups = 0;

/** Render times of chart groups, for the e2e test to report (never asserted on). */
const renders = (window.__alaChartRenders = window.__alaChartRenders || []);

export class ChartGroup {
  /**
   * @param opts.name     file name prefix of the downloads ("job-7")
   * @param opts.config   the job configuration (axis tops), may be set later with setConfig
   */
  constructor(opts = {}) {
    this.name = opts.name || 'chart';
    this.config = opts.config || null;
    this.defs = opts.charts || CHARTS;
    this.syncKey = `ala-charts-${++groups}`;
    this.series = []; // [{id, label, color, recs, ended}]
    this.logX = false;
    this.logY = false;
    this.smooth = 0;
    // Off by default: a median of runs that differ is a claim the user asks for (issue 29).
    this.showBand = false;
    this.plots = [];
    this.seriesIds = '';
    this.lastCursor = null;
    this.cache = new Map(); // chart key -> {cols, smoothed, band} of the last draw, for the readout
    this.lines = new Map(); // chart key -> [{value, label, dash}]: dashed lines across the chart

    const toggle = (id, label, title, onchange, checked = false) => h('label', { class: 'inline toggle', title },
      h('input', { type: 'checkbox', id, checked, onchange }), label);
    this.smoothOut = h('output', { id: 'chart-smooth-value', class: 'mono', for: 'chart-smooth' }, '0');
    this.smoothIn = h('input', {
      type: 'range', id: 'chart-smooth', min: 0, max: 0.99, step: 0.01, value: 0, 'aria-label': 'Smoothing',
      oninput: () => { this.smooth = Number(this.smoothIn.value); this.smoothOut.textContent = this.smooth.toFixed(2); this.update(); },
    });
    this.toolbar = h('div', { class: 'chart-tools' },
      toggle('chart-logx', 'log generations', 'logarithmic generation axis', (e) => { this.logX = e.target.checked; this.rebuild(); }),
      toggle('chart-logy', 'log age', 'logarithmic age axis', (e) => { this.logY = e.target.checked; this.rebuild(); }),
      toggle('chart-band', 'median and range of the runs', 'a dashed median line and the band between the lowest and highest run, at each generation of the runs that reached it', (e) => { this.showBand = e.target.checked; this.applyBand(); }, false),
      h('label', { class: 'inline smooth', title: 'exponential moving average, as TensorBoard smooths' }, 'smoothing ', this.smoothIn, this.smoothOut));
    this.readout = h('div', { class: 'readout', id: 'chart-readout', 'aria-live': 'off' },
      h('span', { class: 'muted small' }, 'Hover a chart: the generation and every run’s value.'));
    this.empty = h('p', { class: 'muted chart-empty', id: 'chart-empty', hidden: true }, '');
    this.boxes = this.defs.map((def) => {
      const el = h('div', { class: 'chart', id: `chart-${def.key}`, dataset: { points: 0 } });
      const png = h('button', { type: 'button', class: 'small', id: `chart-${def.key}-png`, title: `${def.title} as a PNG image`, onclick: () => this.downloadPng(def, el) }, 'PNG');
      const csv = h('button', { type: 'button', class: 'small', id: `chart-${def.key}-csv`, title: `${def.title} per generation and run as CSV`, onclick: () => this.downloadCsv(def) }, 'CSV');
      return { def, el, box: h('div', { class: 'chart-box', id: `chart-${def.key}-box`, hidden: Boolean(def.optional) }, el, h('div', { class: 'chart-dl' }, png, csv)) };
    });
    this.el = h('div', { class: 'chart-group' }, this.toolbar, this.empty,
      h('div', { class: 'charts' }, this.boxes.map((b) => b.box)), this.readout);

    this.observer = new ResizeObserver(() => this.resize());
    this.observer.observe(this.el);
    this.scheme = window.matchMedia('(prefers-color-scheme: dark)');
    this.onScheme = () => this.rebuild();
    this.scheme.addEventListener('change', this.onScheme);
  }

  setConfig(config) { this.config = config; }

  /**
   * Horizontal dashed lines across one chart, each with its label at the right end (the ceiling
   * of test survival, say): [{value, label, dash: [on, off], color: a CSS variable (--ok)}]; an
   * empty list removes them. They
   * are drawn on the canvas, so the PNG has them; the chart's element lists their values in
   * data-lines.
   */
  setLines(key, lines) {
    const list = (lines || []).filter((l) => Number.isFinite(l.value));
    if (list.length) this.lines.set(key, list); else this.lines.delete(key);
    const i = this.boxes.findIndex((b) => b.def.key === key);
    if (i < 0) return;
    this.boxes[i].el.dataset.lines = list.map((l) => l.value).join(',');
    if (this.plots[i]) this.plots[i].redraw(false, false);
  }

  drawLines(u, def) {
    const lines = this.lines.get(def.key);
    if (!lines) return;
    const ctx = u.ctx;
    const ratio = uPlot.pxRatio || 1;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.font = `${Math.round(11 * ratio)}px system-ui, sans-serif`;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'bottom';
    for (const l of lines) {
      const y = Math.round(u.valToPos(l.value, 'y', true));
      if (y < top - 1 || y > top + height + 1) continue;
      ctx.strokeStyle = css(l.color || '--ok', '#1e8e57');
      ctx.fillStyle = ctx.strokeStyle;
      ctx.lineWidth = 1.5 * ratio;
      ctx.setLineDash((l.dash || [7, 4]).map((d) => d * ratio));
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(left + width, y);
      ctx.stroke();
      if (l.label) ctx.fillText(l.label, left + width - 4 * ratio, y - 2 * ratio);
    }
    ctx.restore();
  }

  /**
   * With smoothing on, each run's raw values as a faint line under its smoothed one (as
   * TensorBoard draws them), so smoothing never hides where a run really is (a solved run still
   * touches max_age). Drawn on the canvas after the axes and before the series, clipped to the
   * plot, following the run's legend entry; the element's data-raw-lines counts the lines drawn.
   */
  drawRaw(u, def) {
    const i = this.boxes.findIndex((b) => b.def === def);
    const el = i >= 0 ? this.boxes[i].el : null;
    const c = this.cache.get(def.key);
    if (!el) return;
    if (!(this.smooth > 0) || !c) { el.dataset.rawLines = '0'; return; }
    const ctx = u.ctx;
    const ratio = uPlot.pxRatio || 1;
    const { left, top, width, height } = u.bbox;
    const xs = u.data[0];
    const x0 = u.scales.x.min;
    const x1 = u.scales.x.max;
    let lines = 0;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    ctx.globalAlpha = 0.28;
    ctx.lineWidth = 1 * ratio;
    c.cols.forEach((col, k) => {
      const s = u.series[1 + k];
      if (!s || !s.show) return;
      ctx.strokeStyle = this.series[k].color;
      ctx.beginPath();
      let pen = false;
      for (let j = 0; j < col.length; j++) {
        const v = col[j];
        if (xs[j] < x0 - 1 || xs[j] > x1 + 1) { pen = false; continue; }
        if (v === null || v === undefined || (this.logY && !(v > 0))) { pen = false; continue; }
        const x = u.valToPos(xs[j], 'x', true);
        const y = u.valToPos(v, 'y', true);
        if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
        pen = true;
      }
      ctx.stroke();
      lines++;
    });
    ctx.restore();
    el.dataset.rawLines = String(lines);
  }

  /** An empty-state line above the charts (null hides it). */
  setEmpty(text) {
    this.empty.hidden = !text;
    this.empty.textContent = text || '';
    // Nothing to draw: no empty axes, tools or download buttons under the message.
    this.el.classList.toggle('empty', Boolean(text));
  }

  /** series: [{id, label, color, recs (array by generation-1, holes allowed), ended}] */
  setSeries(series) {
    this.series = series;
    this.update();
  }

  size(el) {
    const w = Math.max(240, Math.floor(el.clientWidth || 600));
    return { width: w, height: w < 480 ? 200 : 260 };
  }

  /** The drawn columns of one chart: series (smoothed), then median, min, max. */
  columns(def) {
    const { xs, cols } = columnsOf(this.series, def.key);
    let drawn = cols.map((c) => ema(c, this.smooth));
    const b = band(drawn, xs.length);
    this.cache.set(def.key, { cols, smoothed: drawn, band: b });
    let extra = [b.med, b.lo, b.hi];
    if (this.logY) { drawn = drawn.map(positiveOnly); extra = extra.map(positiveOnly); }
    return { xs, raw: cols, drawn, extra };
  }

  options(def, el) {
    const fg = css('--fg', '#222');
    const grid = css('--grid', 'rgba(0,0,0,.08)');
    const bandFill = css('--band', 'rgba(100,116,139,.16)');
    const axis = { stroke: fg, grid: { stroke: grid, width: 1 }, ticks: { stroke: grid, width: 1 } };
    const n = this.series.length;
    const top = def.yTop(this.config);
    const self = this;
    return {
      title: def.title,
      ...this.size(el),
      scales: {
        // A log axis ends at the data (uPlot would round it out to the next power of ten).
        x: this.logX ? { time: false, distr: 3, log: 10, range: (u, min, max) => [Math.max(1, min ?? 1), Math.max(2, max ?? 2)] } : { time: false },
        y: this.logY
          // From the power of ten below the data to a little above the top.
          ? { distr: 3, log: 10, range: (u, min, max) => [Math.pow(10, Math.floor(Math.log10(Math.max(1, (min || 1) * 0.9)))), Math.max(10, top || max || 10) * 1.3] }
          : { range: (u, min, max) => [0, Math.max(def.yFloor ?? 10, top ?? (max || 0)) * 1.05] },
      },
      // The tick labels drawn are kept in data-xticks / data-yticks (the canvas holds no text).
      axes: [
        { ...axis, label: 'generation', incrs: WHOLE_INCRS, values: (u, splits) => {
          const labels = this.logX ? logLabels(splits) : splits.map((v) => (Number.isInteger(v) ? String(v) : ''));
          el.dataset.xticks = labels.filter(Boolean).join(',');
          return labels;
        } },
        { ...axis, label: def.yLabel || 'age', size: 50, values: (u, splits) => {
          const labels = this.logY ? logLabels(splits) : splits.map((v) => (Number.isInteger(v) ? String(v) : v.toFixed(def.yFloor === 1 ? 2 : 1)));
          el.dataset.yticks = labels.filter(Boolean).join(',');
          return labels;
        } },
      ],
      legend: { live: false },
      cursor: { drag: { x: true, y: false, setScale: true }, sync: { key: this.syncKey, setSeries: true } },
      series: [
        { label: 'generation' },
        ...this.series.map((s) => ({ label: s.label, stroke: s.color, width: 1.5, spanGaps: false, points: { show: false } })),
        { label: 'median (band: range)', stroke: fg, width: 1.5, dash: [6, 4], show: this.showBand && n > 1, points: { show: false } },
        { label: 'lowest', stroke: 'transparent', width: 0, show: this.showBand && n > 1, points: { show: false } },
        { label: 'highest', stroke: 'transparent', width: 0, show: this.showBand && n > 1, points: { show: false } },
      ],
      bands: [{ series: [n + 3, n + 2], fill: bandFill }],
      hooks: {
        setCursor: [(u) => self.onCursor(u)],
        drawAxes: [(u) => self.drawRaw(u, def)],
        draw: [(u) => self.drawLines(u, def)],
        setSeries: [(u, i, opts) => { if (i === n + 1 && opts && opts.show !== undefined) self.syncBandEdges(u, opts.show); self.pressed(u); }],
        setScale: [(u, key) => { if (key === 'x') { el.dataset.xmin = String(u.scales.x.min); el.dataset.xmax = String(u.scales.x.max); } }],
      },
    };
  }

  /** Rebuilds every plot (series set changed, log scale toggled, theme changed). */
  rebuild() {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.seriesIds = this.series.map((s) => s.id).join('|');
    const t0 = performance.now();
    this.boxes.forEach((b) => {
      const c = this.columns(b.def);
      const plot = new uPlot(this.options(b.def, b.el), [c.xs, ...c.drawn, ...c.extra], b.el);
      b.el.classList.toggle('log-x', this.logX);
      b.el.classList.toggle('log-y', this.logY);
      this.plots.push(plot);
      b.el.__uplot = plot; // for the e2e test: the data and scales as drawn
      // The band's two edges need no legend entries of their own: "median" toggles all three.
      const rows = plot.root.querySelectorAll('.u-legend .u-series');
      const n = this.series.length;
      rows.forEach((row, k) => { if (k >= rows.length - (n > 1 ? 2 : 3)) row.classList.add('band-edge'); });
      if (rows.length >= n + 3) rows[rows.length - 3].title = 'the median of the runs; the band spans the lowest to the highest run';
      this.accessible(plot, b.def);
      this.mark(b, c);
    });
    this.timed(t0);
  }

  update() {
    const ids = this.series.map((s) => s.id).join('|');
    if (!this.plots.length || ids !== this.seriesIds) { this.rebuild(); return; }
    const t0 = performance.now();
    this.boxes.forEach((b, i) => {
      const c = this.columns(b.def);
      const plot = this.plots[i];
      // Keep a zoom the user made while new generations arrive.
      const zoomed = this.isZoomed(plot);
      plot.setData([c.xs, ...c.drawn, ...c.extra], !zoomed);
      this.label(plot, b.def);
      this.mark(b, c);
    });
    this.timed(t0);
    if (this.lastCursor !== null) this.renderReadout(this.lastCursor);
  }

  isZoomed(plot) {
    const xs = plot.data[0];
    if (!xs || !xs.length) return false;
    const { min, max } = plot.scales.x;
    return min > xs[0] + 1e-9 || max < xs[xs.length - 1] - 1e-9;
  }

  mark(b, c) {
    let n = 0;
    for (const col of c.raw) for (const v of col) if (v !== null) n++;
    b.el.dataset.points = String(n);
    b.el.dataset.series = String(this.series.length);
    // An optional chart (a field only some jobs have) shows once a record holds its field.
    if (b.def.optional) {
      const hide = n === 0;
      if (b.box.hidden !== hide) {
        b.box.hidden = hide;
        const plot = this.plots[this.boxes.indexOf(b)];
        if (!hide && plot) queueMicrotask(() => plot.setSize(this.size(b.el)));
      }
    }
  }

  /** The charts shown (an optional chart without data is hidden). */
  shown() { return this.boxes.filter((b) => !b.box.hidden); }

  /** How long building and drawing took (uPlot draws in a microtask after setData). */
  timed(t0) {
    const points = this.boxes.reduce((s, b) => s + Number(b.el.dataset.points || 0), 0);
    queueMicrotask(() => {
      const ms = performance.now() - t0;
      this.el.dataset.renderMs = ms.toFixed(1);
      renders.push({ group: this.syncKey, points, ms, at: performance.now() });
      if (renders.length > 500) renders.splice(0, renders.length - 500);
    });
  }

  /**
   * Keyboard and screen readers: the canvas is an image with a label saying what it draws; the
   * legend (a layout table of uPlot's) is a row of toggle buttons, reached by Tab and pressed by
   * Enter or Space as by a click (uPlot's own handler, on the entry's cell).
   */
  accessible(plot, def) {
    plot.ctx.canvas.setAttribute('role', 'img');
    this.label(plot, def);
    const legend = plot.root.querySelector('.u-legend');
    if (!legend) return;
    legend.setAttribute('role', 'presentation');
    for (const el of legend.querySelectorAll('tbody, tr, th, td')) el.setAttribute('role', 'presentation');
    legend.querySelectorAll('.u-series').forEach((row) => {
      const cell = row.querySelector('th');
      if (!cell || row.classList.contains('band-edge')) return;
      cell.tabIndex = 0;
      cell.setAttribute('role', 'button');
      cell.setAttribute('aria-label', `${row.textContent.trim()}: show or hide in every chart`);
      cell.addEventListener('keydown', (e) => {
        if (e.key !== 'Enter' && e.key !== ' ') return;
        e.preventDefault();
        cell.click();
      });
    });
    this.pressed(plot);
  }

  /** aria-pressed of each legend button: whether its series is drawn. */
  pressed(u) {
    // The legend has no row for the x series (legend.live is off): row k is series k + 1.
    const rows = u.root.querySelectorAll('.u-legend .u-series');
    const off = u.series.length - rows.length;
    rows.forEach((row, k) => {
      const cell = row.querySelector('th[role="button"]');
      const s = u.series[k + off];
      if (cell && s) cell.setAttribute('aria-pressed', String(Boolean(s.show)));
    });
  }

  /** The canvas's label: the chart, how many series, up to which generation. */
  label(plot, def) {
    const xs = plot.data && plot.data[0];
    const last = xs && xs.length ? xs[xs.length - 1] : 0;
    const n = this.series.length;
    plot.ctx.canvas.setAttribute('aria-label', `${def.title} per generation: ${n} ${n === 1 ? 'line' : 'lines'} (${this.series.map((s) => s.label).join(', ')})${last ? `, generations 1 to ${last}` : ', no generation yet'}. The readout below and the CSV download give the values.`);
  }

  /** The median's legend entry shows or hides the band's edges with it. */
  syncBandEdges(u, show) {
    const n = this.series.length;
    for (let i = n + 2; i <= n + 3; i++) if (u.series[i] && u.series[i].show !== show) u.setSeries(i, { show }, false);
  }

  applyBand() {
    const n = this.series.length;
    for (const p of this.plots) for (let i = n + 1; i <= n + 3; i++) p.setSeries(i, { show: this.showBand && n > 1 }, false);
  }

  resize() {
    this.boxes.forEach((b, i) => { if (this.plots[i]) this.plots[i].setSize(this.size(b.el)); });
  }

  onCursor(u) {
    const idx = u.cursor.idx;
    const i = this.plots.indexOf(u);
    if (i >= 0) this.boxes[i].el.dataset.cursorIdx = idx === null || idx === undefined ? '' : String(idx);
    if (idx === null || idx === undefined) return;
    if (idx === this.lastCursor) return;
    this.lastCursor = idx;
    this.renderReadout(idx);
  }

  /** The readout at data index idx: generation idx+1, each series' value in each chart. */
  renderReadout(idx) {
    const gen = idx + 1;
    const boxes = this.shown();
    const cached = boxes.map((b) => this.cache.get(b.def.key));
    if (cached.some((c) => !c)) return;
    const cols = cached.map((c) => c.cols);
    const smoothed = this.smooth > 0 ? cached.map((c) => c.smoothed) : null;
    const cell = (ci, si) => {
      const col = cols[ci][si];
      const v = col[idx];
      if (v !== null && v !== undefined) {
        const sm = smoothed ? smoothed[ci][si][idx] : null;
        return h('td', { class: 'num' }, fmt(v), sm !== null && sm !== undefined ? h('span', { class: 'muted' }, ` (${fmt(sm)})`) : null);
      }
      const last = lastIndex(col);
      if (last < 0) return h('td', { class: 'num muted' }, '–');
      const s = this.series[si];
      return h('td', { class: 'num', title: s.ended ? `this run ended at generation ${last + 1}` : `latest generation so far: ${last + 1}` },
        fmt(col[last]), h('span', { class: 'muted' }, s.ended ? ` (ended at ${last + 1})` : ` (at ${last + 1} so far)`));
    };
    const rows = this.series.map((s, si) => h('tr', { dataset: { series: s.id } },
      h('th', {}, h('span', { class: 'swatch', style: `background:${s.color}` }), s.label),
      boxes.map((b, ci) => cell(ci, si))));
    if (this.series.length > 1) {
      const bands = cached.map((c) => c.band);
      rows.push(h('tr', { class: 'band-row' }, h('th', {}, this.smooth > 0 ? 'median (range), smoothed' : 'median (range)'),
        bands.map((b) => h('td', { class: 'num', dataset: { n: b.n[idx] }, title: `the median, lowest and highest of the ${b.n[idx]} runs that reached generation ${gen}` },
          b.med[idx] === null ? '–' : `${fmt(b.med[idx])} (${fmt(b.lo[idx])}–${fmt(b.hi[idx])}) · ${b.n[idx]} of ${this.series.length} runs`))));
    }
    this.readout.replaceChildren(h('table', { class: 'readout-table' },
      h('thead', {}, h('tr', {}, h('th', { id: 'readout-generation', dataset: { generation: gen } }, `generation ${gen}`),
        boxes.map((b) => h('th', { class: 'num' }, b.def.title)))),
      h('tbody', {}, rows)));
  }

  downloadCsv(def) {
    download(`${this.name}-${def.key}.csv`, chartCsv(this.series, def.key), 'text/csv');
  }

  /** The chart as a PNG: its title, the plot (uPlot's canvas) and a legend line. */
  downloadPng(def, el) {
    const i = this.boxes.findIndex((b) => b.def === def);
    const plot = this.plots[i];
    if (!plot) return;
    const src = plot.ctx.canvas;
    const ratio = src.width / Math.max(1, plot.width);
    const head = Math.round(28 * ratio);
    const foot = Math.round(24 * ratio);
    const out = document.createElement('canvas');
    out.width = src.width;
    out.height = src.height + head + foot;
    const ctx = out.getContext('2d');
    ctx.fillStyle = css('--card', '#fff');
    ctx.fillRect(0, 0, out.width, out.height);
    ctx.fillStyle = css('--fg', '#222');
    ctx.font = `600 ${Math.round(15 * ratio)}px system-ui, sans-serif`;
    ctx.textBaseline = 'middle';
    ctx.fillText(def.title, 10 * ratio, head / 2);
    ctx.drawImage(src, 0, head);
    ctx.font = `${Math.round(12 * ratio)}px system-ui, sans-serif`;
    let x = 10 * ratio;
    const y = head + src.height + foot / 2;
    for (const s of this.series) {
      ctx.fillStyle = s.color;
      ctx.fillRect(x, y - 5 * ratio, 10 * ratio, 10 * ratio);
      ctx.fillStyle = css('--fg', '#222');
      ctx.fillText(s.label, x + 14 * ratio, y);
      x += (ctx.measureText(s.label).width + 28 * ratio);
    }
    out.toBlob((blob) => { if (blob) download(`${this.name}-${def.key}.png`, blob, 'image/png'); }, 'image/png');
  }

  destroy() {
    this.observer.disconnect();
    this.scheme.removeEventListener('change', this.onScheme);
    for (const p of this.plots) p.destroy();
    this.plots = [];
  }
}

function fmt(v) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  if (Number.isInteger(v)) return String(v);
  return Math.abs(v) < 1 ? v.toFixed(2) : v.toFixed(1);
}

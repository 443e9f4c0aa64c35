// Age-per-generation charts (the paper's Figures 3 and 4): one line per run, drawn by uPlot.
// A chart follows its container's width and the page's light or dark theme.
import uPlot from 'uplot';

const PALETTE = ['#2f7ed8', '#e4572e', '#29a36a', '#a05cd6', '#f0a202', '#17a2b8', '#d6336c', '#6c757d', '#8d6e63', '#3f51b5'];
export const runColor = (run) => PALETTE[run % PALETTE.length];

const css = (name, fallback) => getComputedStyle(document.documentElement).getPropertyValue(name).trim() || fallback;

export class AgeChart {
  /**
   * @param el      container element
   * @param title   chart title
   * @param key     the stats record field drawn ('best' or 'mean')
   */
  constructor(el, title, key) {
    this.el = el;
    this.title = title;
    this.key = key;
    this.runs = [];
    this.data = [[]];
    this.plot = null;
    this.yMax = null;
    this.observer = new ResizeObserver(() => this.resize());
    this.observer.observe(el);
    this.scheme = window.matchMedia('(prefers-color-scheme: dark)');
    this.onScheme = () => this.rebuild();
    this.scheme.addEventListener('change', this.onScheme);
  }

  size() {
    const w = Math.max(240, Math.floor(this.el.clientWidth || 600));
    return { width: w, height: w < 480 ? 200 : 260 };
  }

  options() {
    const fg = css('--fg', '#222');
    const grid = css('--grid', 'rgba(0,0,0,.08)');
    const axis = { stroke: fg, grid: { stroke: grid, width: 1 }, ticks: { stroke: grid, width: 1 } };
    return {
      title: this.title,
      ...this.size(),
      scales: { x: { time: false }, y: { range: (u, min, max) => [0, Math.max(10, this.yMax || max) * 1.05] } },
      axes: [{ ...axis, label: 'generation' }, { ...axis, label: 'age', size: 50 }],
      legend: { live: true },
      cursor: { drag: { x: true, y: false } },
      series: [
        { label: 'gen' },
        ...this.runs.map((r) => ({ label: `run ${r}`, stroke: runColor(r), width: 1.5, spanGaps: false, points: { show: false } })),
      ],
    };
  }

  rebuild() {
    if (this.plot) this.plot.destroy();
    this.plot = new uPlot(this.options(), this.data, this.el);
    this.el.dataset.points = String(this.pointCount());
  }

  resize() {
    if (this.plot) this.plot.setSize(this.size());
  }

  pointCount() {
    let n = 0;
    for (let i = 1; i < this.data.length; i++) for (const v of this.data[i]) if (v !== null && v !== undefined) n++;
    return n;
  }

  /**
   * byRun: Map run -> array indexed by generation-1 of stats records (holes allowed).
   * yMax: the top of the y axis (max_age), so the charts of a job share one scale.
   */
  update(byRun, yMax) {
    this.yMax = yMax;
    const runs = [...byRun.keys()].sort((a, b) => a - b);
    let gens = 0;
    for (const recs of byRun.values()) gens = Math.max(gens, recs.length);
    const xs = Array.from({ length: gens }, (_, i) => i + 1);
    const ys = runs.map((r) => {
      const recs = byRun.get(r);
      return xs.map((_, i) => (recs[i] ? recs[i][this.key] : null));
    });
    this.data = [xs, ...ys];
    const sameRuns = runs.length === this.runs.length && runs.every((r, i) => r === this.runs[i]);
    this.runs = runs;
    if (!this.plot || !sameRuns) this.rebuild();
    else this.plot.setData(this.data);
    this.el.dataset.points = String(this.pointCount());
  }

  destroy() {
    this.observer.disconnect();
    this.scheme.removeEventListener('change', this.onScheme);
    if (this.plot) this.plot.destroy();
  }
}

// The agent's mind as a heat strip under the replay: one column per step, one row per hidden
// neuron, then one per context neuron (the context that step's thought used, i.e. what the
// network carried over from the step before). Red is positive, blue negative. Two scales: "per
// step" (default) divides each column of a block by its largest absolute value, so the pattern
// stays visible when a linear network's values grow by orders of magnitude over a life;
// "whole life" scales each block to the 95th percentile of its absolute values over the life
// (clipping the rest). A marker follows the replay's step; a click on the strip moves the
// replay there; pointing at it gives the raw value.
import { h } from './dom.js';

const ROW_PX = 7;
const GAP_PX = 4;

function scaleOf(steps, pick) {
  const abs = [];
  for (const s of steps) for (const v of pick(s)) abs.push(Math.abs(v));
  if (!abs.length) return 1;
  abs.sort((a, b) => a - b);
  return abs[Math.min(abs.length - 1, Math.floor(abs.length * 0.95))] || abs[abs.length - 1] || 1;
}

export class MindStrip {
  constructor(onPick) {
    this.onPick = onPick;
    this.canvas = h('canvas', { id: 'mind-strip', class: 'mind-canvas', role: 'img', 'aria-label': 'hidden and context activations per step' });
    this.marker = h('div', { class: 'mind-marker', id: 'mind-marker' });
    this.caption = h('p', { class: 'muted small', id: 'mind-caption' }, 'Point at the strip: a neuron’s value at a step.');
    this.status = h('p', { class: 'small', id: 'mind-status' }, '');
    this.mode = 'step';
    this.scaleSel = h('select', { id: 'mind-scale', 'aria-label': 'Colour scale', onchange: () => { this.mode = this.scaleSel.value; if (this.trace) this.draw(); } },
      h('option', { value: 'step', selected: true }, 'scale per step'), h('option', { value: 'life' }, 'scale over the life'));
    this.labels = h('div', { class: 'mind-labels' });
    this.scroll = h('div', { class: 'mind-scroll' }, h('div', { class: 'mind-inner' }, this.canvas, this.marker));
    this.el = h('div', { class: 'mind', id: 'mind' },
      h('div', { class: 'mind-head' }, h('strong', {}, 'Inside the network'),
        h('span', { class: 'muted small' }, ' hidden and context activations at each step · ',
          h('span', { class: 'mind-key neg' }), ' negative ', h('span', { class: 'mind-key pos' }), ' positive '), this.scaleSel),
      this.status,
      h('div', { class: 'mind-body' }, this.labels, this.scroll),
      this.caption);
    this.el.hidden = true;
    this.canvas.addEventListener('mousemove', (ev) => this.hover(ev));
    this.canvas.addEventListener('click', (ev) => { const p = this.at(ev); if (p && this.onPick) this.onPick(p.step); });
  }

  /** trace: {steps: [{hidden, context}]} from simulate(); agreement: the compareLives result. */
  load(trace, agreement, shape) {
    this.trace = trace;
    this.shape = shape;
    const steps = trace.steps;
    this.el.hidden = false;
    this.el.dataset.agree = String(Boolean(agreement && agreement.agree));
    this.el.dataset.steps = String(steps.length);
    this.el.dataset.hidden = String(shape.H);
    this.el.dataset.context = String(shape.C);
    if (agreement && agreement.agree) {
      this.status.className = 'small ok-text';
      // Several hidden layers: all are computed (the actions depend on them), the strip draws the first (the one the context copies).
      const hid = shape.sizes && shape.sizes.length > 1 ? `hidden layers [${shape.sizes.join(', ')}], the strip shows layer 1` : `${shape.H} hidden`;
      this.status.textContent = `Recomputed in the browser from the genome (${shape.activation}, ${hid}, ${shape.C} context): the same ${steps.length} actions as the daemon’s life.`;
    } else {
      this.status.className = 'small warn-text';
      this.status.textContent = `The browser’s network and the daemon’s life part at step ${agreement ? agreement.firstDifference : '?'}: the strip shows the browser’s life, which may differ from the replay from there on.`;
    }
    this.hScale = scaleOf(steps, (s) => s.hidden);
    this.cScale = scaleOf(steps, (s) => s.context);
    this.labels.replaceChildren(
      h('span', { style: `height:${shape.H * ROW_PX}px` }, shape.sizes && shape.sizes.length > 1 ? `hidden layer 1 (${shape.H})` : `hidden (${shape.H})`),
      h('span', { style: `height:${GAP_PX}px` }),
      h('span', { style: `height:${Math.max(1, shape.C) * ROW_PX}px` }, `context (${shape.C})`));
    this.draw();
  }

  colWidth() {
    const n = Math.max(1, this.trace.steps.length);
    const avail = Math.max(200, this.scroll.clientWidth || 600);
    return Math.max(2, Math.min(14, Math.floor(avail / n)));
  }

  draw() {
    const { H, C } = this.shape;
    const steps = this.trace.steps;
    const cw = this.colWidth();
    this.cw = cw;
    const width = Math.max(1, steps.length * cw);
    const height = H * ROW_PX + GAP_PX + Math.max(1, C) * ROW_PX;
    this.canvas.width = width;
    this.canvas.height = height;
    this.canvas.style.width = `${width}px`;
    this.canvas.style.height = `${height}px`;
    const ctx = this.canvas.getContext('2d');
    const dark = window.matchMedia('(prefers-color-scheme: dark)').matches;
    const mid = dark ? [34, 42, 53] : [242, 244, 247];
    const pos = dark ? [255, 107, 94] : [200, 40, 40];
    const neg = dark ? [91, 155, 255] : [30, 100, 200];
    const color = (v, s) => {
      const t = Math.max(-1, Math.min(1, v / s));
      const to = t >= 0 ? pos : neg;
      const a = Math.abs(t);
      return `rgb(${Math.round(mid[0] + (to[0] - mid[0]) * a)},${Math.round(mid[1] + (to[1] - mid[1]) * a)},${Math.round(mid[2] + (to[2] - mid[2]) * a)})`;
    };
    ctx.clearRect(0, 0, width, height);
    const colMax = (vals) => { let m = 0; for (const v of vals) m = Math.max(m, Math.abs(v)); return m || 1; };
    steps.forEach((s, k) => {
      const x = k * cw;
      const hs = this.mode === 'step' ? colMax(s.hidden) : this.hScale;
      const cs = this.mode === 'step' ? colMax(s.context) : this.cScale;
      for (let i = 0; i < H; i++) { ctx.fillStyle = color(s.hidden[i], hs); ctx.fillRect(x, i * ROW_PX, cw, ROW_PX); }
      const y0 = H * ROW_PX + GAP_PX;
      for (let i = 0; i < C; i++) { ctx.fillStyle = color(s.context[i], cs); ctx.fillRect(x, y0 + i * ROW_PX, cw, ROW_PX); }
    });
    this.marker.style.height = `${height}px`;
    this.marker.style.width = `${cw}px`;
  }

  /** The replay shows frame k (the state after step k): mark step k's column. */
  show(k) {
    if (!this.trace) return;
    const has = k >= 1 && k <= this.trace.steps.length;
    this.marker.hidden = !has;
    this.el.dataset.step = String(has ? k : 0);
    if (!has) return;
    const x = (k - 1) * this.cw;
    this.marker.style.left = `${x}px`;
    // Keep the marker in view when the strip scrolls sideways.
    const sc = this.scroll;
    if (x < sc.scrollLeft || x > sc.scrollLeft + sc.clientWidth - this.cw) sc.scrollLeft = Math.max(0, x - sc.clientWidth / 2);
  }

  at(ev) {
    if (!this.trace) return null;
    const rect = this.canvas.getBoundingClientRect();
    const x = ev.clientX - rect.left;
    const y = ev.clientY - rect.top;
    const step = Math.floor(x / this.cw) + 1;
    if (step < 1 || step > this.trace.steps.length) return null;
    const { H, C } = this.shape;
    const s = this.trace.steps[step - 1];
    if (y < H * ROW_PX) { const i = Math.floor(y / ROW_PX); return { step, what: `hidden ${i}`, value: s.hidden[i] }; }
    const yc = y - H * ROW_PX - GAP_PX;
    if (yc >= 0 && yc < C * ROW_PX) { const i = Math.floor(yc / ROW_PX); return { step, what: `context ${i}`, value: s.context[i] }; }
    return { step, what: '', value: null };
  }

  hover(ev) {
    const p = this.at(ev);
    if (!p || !p.what) return;
    this.caption.textContent = `step ${p.step} · ${p.what}: ${Number(p.value).toPrecision(4)} · action ${this.trace.steps[p.step - 1].action}`;
  }

  hide() { this.el.hidden = true; this.trace = null; }
}

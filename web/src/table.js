// A sortable table: columns declared once (label, how to sort, how to draw a cell), rows
// redrawn as often as the data changes, the sort the user picked kept across redraws. A click on
// a header sorts by it (again: the other way); aria-sort says which column sorts and how.
import { h } from './dom.js';

const FOCUSABLE = 'a[href], button, input, select, textarea, [tabindex]';

/**
 * columns: [{key, label, num (right-aligned, numeric sort), title, value(row) -> sort key,
 *            cell(row) -> Node | string}]
 * opts: {id, className, rowAttrs(row) -> attributes of the <tr>, initial: {key, dir},
 *        rowKey(row) -> a string naming the row across redraws}
 * A column may have a className for its cells.
 *
 * A redraw keeps the keyboard focus: a focused control in a row (a link, a button) is focused
 * again in the redrawn row of the same key (rowKey, else the row's place), so a list refreshed
 * every two seconds never takes the focus away from someone tabbing through it.
 */
export class SortableTable {
  constructor(columns, opts = {}) {
    this.columns = columns;
    this.opts = opts;
    this.sort = opts.initial || null; // {key, dir: 1 | -1}
    this.rows = [];
    this.footer = null;
    this.head = h('tr');
    this.body = h('tbody');
    this.foot = h('tfoot');
    this.el = h('table', { class: opts.className || '', id: opts.id }, h('thead', {}, this.head), this.body, this.foot);
    this.drawHead();
  }

  drawHead() {
    this.head.replaceChildren(...this.columns.map((c) => {
      const sorted = this.sort && this.sort.key === c.key;
      const aria = sorted ? (this.sort.dir > 0 ? 'ascending' : 'descending') : 'none';
      const btn = h('button', { type: 'button', class: 'sort', onclick: () => this.sortBy(c.key), title: c.title || `sort by ${c.label.toLowerCase()}` },
        c.label, h('span', { class: 'arrow', 'aria-hidden': 'true' }, sorted ? (this.sort.dir > 0 ? ' ▲' : ' ▼') : ''));
      return h('th', { class: c.num ? 'num' : '', 'aria-sort': c.value ? aria : undefined, dataset: { key: c.key } }, c.value ? btn : c.label);
    }));
  }

  sortBy(key) {
    const col = this.columns.find((c) => c.key === key);
    if (!col || !col.value) return;
    const dir = this.sort && this.sort.key === key ? -this.sort.dir : (col.num ? -1 : 1);
    this.sort = { key, dir };
    this.drawHead();
    this.draw();
  }

  /** rows: the data; footer: an optional node (a <tr>) for the tfoot. */
  set(rows, footer) {
    this.rows = rows;
    this.footer = footer || null;
    this.draw();
  }

  draw() {
    let rows = this.rows.slice();
    if (this.sort) {
      const col = this.columns.find((c) => c.key === this.sort.key);
      const dir = this.sort.dir;
      const keyed = rows.map((r, i) => ({ r, i, v: col.value(r) }));
      keyed.sort((a, b) => {
        const va = a.v;
        const vb = b.v;
        const na = va === null || va === undefined || (typeof va === 'number' && !Number.isFinite(va));
        const nb = vb === null || vb === undefined || (typeof vb === 'number' && !Number.isFinite(vb));
        if (na !== nb) return na ? 1 : -1; // missing values last, whichever way
        if (na) return a.i - b.i;
        const c = typeof va === 'number' && typeof vb === 'number' ? va - vb : String(va).localeCompare(String(vb), undefined, { numeric: true });
        return c ? c * dir : a.i - b.i;
      });
      rows = keyed.map((k) => k.r);
    }
    const keep = this.focused();
    const keyOf = (r, i) => (this.opts.rowKey ? String(this.opts.rowKey(r)) : String(i));
    this.body.replaceChildren(...rows.map((r, i) => {
      const tr = h('tr', this.opts.rowAttrs ? this.opts.rowAttrs(r) : {},
        this.columns.map((c) => h('td', { 'data-label': c.label, class: [c.num ? 'num' : '', c.className || ''].filter(Boolean).join(' ') || undefined }, c.cell(r))));
      tr.dataset.rowKey = keyOf(r, i);
      return tr;
    }));
    this.foot.replaceChildren(...(this.footer ? [this.footer] : []));
    if (keep) this.refocus(keep);
  }

  /** Where the focus is inside the body: {key, index} of the focused control, or null. */
  focused() {
    const el = document.activeElement;
    if (!el || !this.body.contains(el)) return null;
    const tr = el.closest('tr');
    if (!tr) return null;
    const index = [...tr.querySelectorAll(FOCUSABLE)].indexOf(el);
    return { key: tr.dataset.rowKey, index };
  }

  refocus({ key, index }) {
    const tr = [...this.body.children].find((row) => /** @type {HTMLElement} */ (row).dataset.rowKey === key);
    const target = tr ? tr.querySelectorAll(FOCUSABLE)[Math.max(0, index)] : null;
    if (target) /** @type {HTMLElement} */ (target).focus({ preventScroll: true });
  }
}

/** The median of numbers (null for none). */
export function median(values) {
  const s = values.filter(Number.isFinite).sort((a, b) => a - b);
  if (!s.length) return null;
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/**
 * The summary line of a set of runs: "solved 3 of 4 · median generations to solution 41".
 * runs: [{solved, generations}]; a solved run's generations are the generations it took.
 */
export function solvedSummary(runs) {
  const solved = runs.filter((r) => r.solved);
  const med = median(solved.map((r) => r.generations));
  return {
    solved: solved.length,
    total: runs.length,
    median: med,
    text: `solved ${solved.length} of ${runs.length}` + (solved.length ? ` · median generations to solution ${Number.isInteger(med) ? med : med.toFixed(1)}` : ''),
  };
}

// The new-job form: built from GET /api/v1/defaults, so every field of the configuration
// (SPEC section 9) is editable, including ones this page has never heard of. The world layout is
// a clickable grid. Errors from the API ({"error": {"field": "ga.population", ...}}) appear
// beside the field they name.
import { api, ApiError } from './api.js';
import { h } from './dom.js';
import { cellKind, CELL } from './replay-model.js';

const CHOICES = {
  stop_when_solved: ['run', 'job'],
  'world.topology': ['torus', 'bounded'],
  'network.activation': ['linear', 'tanh', 'sigmoid', 'relu'],
  'ga.crossover': ['one_point', 'two_point', 'uniform'],
};

const LABELS = {
  name: ['Name'],
  seed: ['Seed', 'run i is seeded from this and i'],
  runs: ['Runs', 'independent runs'],
  stop_when_solved: ['Stop when solved', '“run”: each run on its own; “job”: the first solved run stops all'],
  world: ['World'],
  'world.layout': ['Layout', 'click a cell: empty → home → energy'],
  'world.topology': ['Topology', 'torus wraps around the edges'],
  'world.energy_per_cell': ['Energy per cell'],
  'world.maintenance_per_home': ['Maintenance per home stay'],
  'world.energy_regrowth_delay': ['Energy regrowth delay', 'steps an energy cell stays empty'],
  agent: ['Agent'],
  'agent.start': ['Start (row, col)'],
  'agent.initial_energy': ['Initial energy'],
  'agent.initial_maintenance': ['Initial maintenance'],
  'agent.max_energy': ['Max energy'],
  'agent.max_maintenance': ['Max maintenance'],
  'agent.energy_cost': ['Energy cost per step'],
  'agent.maintenance_cost': ['Maintenance cost per step'],
  'agent.max_age': ['Max age', 'a life this long is solved'],
  network: ['Network (Elman)'],
  'network.hidden': ['Hidden neurons'],
  'network.context': ['Context neurons', 'at most the hidden count'],
  'network.activation': ['Activation'],
  ga: ['Genetic algorithm'],
  'ga.population': ['Population'],
  'ga.max_generations': ['Max generations'],
  'ga.crossover_rate': ['Crossover rate'],
  'ga.mutation_rate': ['Mutation rate'],
  'ga.reproduction_rate': ['Reproduction rate', 'the three rates sum to 1'],
  'ga.tournament_size': ['Tournament size'],
  'ga.crossover': ['Crossover'],
  'ga.gene_mutation_probability': ['Gene mutation probability'],
  'ga.elitism': ['Elitism', 'best genomes copied unchanged'],
};

// SPEC section 9's order; the daemon may answer with its keys sorted. Unknown keys go last.
const ORDER = ['name', 'seed', 'runs', 'stop_when_solved', 'world', 'world.layout', 'world.topology',
  'world.energy_per_cell', 'world.maintenance_per_home', 'world.energy_regrowth_delay', 'agent',
  'agent.start', 'agent.initial_energy', 'agent.initial_maintenance', 'agent.max_energy',
  'agent.max_maintenance', 'agent.energy_cost', 'agent.maintenance_cost', 'agent.max_age',
  'network', 'network.hidden', 'network.context', 'network.activation', 'ga', 'ga.population',
  'ga.max_generations', 'ga.crossover_rate', 'ga.mutation_rate', 'ga.reproduction_rate',
  'ga.tournament_size', 'ga.crossover', 'ga.gene_mutation_probability', 'ga.elitism'];
function ordered(obj, prefix) {
  const rank = (k) => { const i = ORDER.indexOf(prefix ? `${prefix}.${k}` : k); return i < 0 ? ORDER.length : i; };
  return Object.entries(obj).sort((a, b) => rank(a[0]) - rank(b[0]));
}

const idFor = (path) => 'f-' + path.replace(/[^a-zA-Z0-9_]/g, '-');
const labelOf = (path) => (LABELS[path] || [path.split('.').pop().replace(/_/g, ' ')])[0];
const hintOf = (path) => (LABELS[path] || [])[1];

/** The clickable layout editor; getLayout() returns the rows as strings of 0/H/E. */
function layoutEditor(initial, getStart, setStart) {
  let rows = (initial && initial.length ? initial : ['H000', '0000', '000E', '0E00']).map((r) =>
    [...r].map(cellKind).join(''));
  let mode = 'cell';
  const grid = h('div', { class: 'grid editor', id: 'layout-grid', role: 'grid', 'aria-label': 'World layout' });
  const rowsIn = h('input', { type: 'number', id: 'layout-rows', min: 1, max: 64, value: rows.length, 'aria-label': 'Rows', onchange: resize });
  const colsIn = h('input', { type: 'number', id: 'layout-cols', min: 1, max: 64, value: rows[0].length, 'aria-label': 'Columns', onchange: resize });
  const counts = h('span', { class: 'muted small' });
  const modeSel = h('div', { class: 'seg', role: 'radiogroup', 'aria-label': 'A click sets' },
    ['cell', 'start'].map((m) => h('label', {},
      h('input', { type: 'radio', name: 'layout-mode', value: m, checked: m === mode, onchange: () => { mode = m; } }),
      m === 'cell' ? 'cycle cell' : 'set agent start')));

  function resize() {
    const r = Math.max(1, Math.min(64, Math.round(Number(rowsIn.value) || 1)));
    const c = Math.max(1, Math.min(64, Math.round(Number(colsIn.value) || 1)));
    rowsIn.value = r;
    colsIn.value = c;
    const next = [];
    for (let i = 0; i < r; i++) {
      const old = rows[i] || '';
      next.push(Array.from({ length: c }, (_, j) => old[j] || CELL.EMPTY).join(''));
    }
    rows = next;
    draw();
  }
  function cycle(i, j) {
    const order = [CELL.EMPTY, CELL.HOME, CELL.ENERGY];
    const cur = rows[i][j];
    const nxt = order[(order.indexOf(cur) + 1) % order.length];
    rows[i] = rows[i].slice(0, j) + nxt + rows[i].slice(j + 1);
  }
  function draw() {
    const start = getStart();
    grid.style.setProperty('--cols', rows[0].length);
    grid.replaceChildren(...rows.flatMap((r, i) => [...r].map((ch, j) => {
      const isStart = start && start[0] === i && start[1] === j;
      const kind = ch === CELL.HOME ? 'home' : ch === CELL.ENERGY ? 'energy' : 'empty';
      return h('button', {
        type: 'button',
        class: `cell ${kind}${isStart ? ' start' : ''}`,
        dataset: { row: i, col: j, kind },
        'aria-label': `row ${i} col ${j}: ${kind}${isStart ? ', agent start' : ''}`,
        onclick: () => {
          if (mode === 'start') setStart([i, j]);
          else cycle(i, j);
          draw();
        },
      }, ch === CELL.HOME ? 'H' : ch === CELL.ENERGY ? 'E' : '');
    })));
    const homes = rows.join('').split(CELL.HOME).length - 1;
    const energies = rows.join('').split(CELL.ENERGY).length - 1;
    counts.textContent = `${rows.length}×${rows[0].length} · ${homes} home · ${energies} energy`;
  }
  draw();
  const el = h('div', { class: 'layout-editor' },
    h('div', { class: 'layout-controls' },
      h('label', { class: 'inline' }, 'Rows ', rowsIn),
      h('label', { class: 'inline' }, 'Cols ', colsIn),
      modeSel),
    grid,
    h('div', { class: 'legend' },
      h('span', { class: 'cell home mini' }, 'H'), ' home ',
      h('span', { class: 'cell energy mini' }, 'E'), ' energy ',
      h('span', { class: 'cell empty start mini' }), ' agent start · ', counts));
  return { el, getLayout: () => rows.slice(), redraw: draw };
}

/** Builds the form's fields from a defaults object; returns the element and a value reader. */
function buildFields(defaults) {
  const readers = [];
  let layout = null;
  let startInputs = null;
  const getStart = () => startInputs ? startInputs.map((i) => Number(i.value)) : null;
  const setStart = (rc) => { if (startInputs) { startInputs[0].value = rc[0]; startInputs[1].value = rc[1]; } };

  function field(path, control, wide) {
    const hint = hintOf(path);
    return h('div', { class: `field${wide ? ' wide' : ''}`, dataset: { field: path } },
      h('label', { for: control.id || undefined }, labelOf(path)),
      control,
      hint ? h('small', { class: 'hint' }, hint) : null,
      h('p', { class: 'field-error', id: 'error-' + path, role: 'alert' }));
  }

  function scalar(path, value) {
    const id = idFor(path);
    if (CHOICES[path] || (typeof value === 'string' && CHOICES[path.split('.').pop()])) {
      const opts = CHOICES[path] || CHOICES[path.split('.').pop()];
      const sel = h('select', { id, name: path }, [...new Set([...opts, value])].map((o) => h('option', { value: o, selected: o === value }, o)));
      readers.push([path, () => sel.value]);
      return field(path, sel);
    }
    if (typeof value === 'boolean') {
      const cb = h('input', { type: 'checkbox', id, name: path, checked: value });
      readers.push([path, () => cb.checked]);
      return field(path, cb);
    }
    if (typeof value === 'number') {
      const inp = h('input', { type: 'number', id, name: path, step: 'any', value: String(value), inputmode: 'decimal' });
      readers.push([path, () => (inp.value.trim() === '' ? undefined : Number(inp.value))]);
      return field(path, inp);
    }
    if (typeof value === 'string') {
      const inp = h('input', { type: 'text', id, name: path, value });
      readers.push([path, () => inp.value]);
      return field(path, inp);
    }
    // Anything else (an array or null we don't know): edited as JSON.
    const inp = h('input', { type: 'text', id, name: path, value: JSON.stringify(value), class: 'mono' });
    readers.push([path, () => { try { return JSON.parse(inp.value); } catch { return inp.value; } }]);
    return field(path, inp, true);
  }

  function section(prefix, obj) {
    const items = [];
    for (const [key, value] of ordered(obj, prefix)) {
      const path = prefix ? `${prefix}.${key}` : key;
      if (path === 'world.layout' && Array.isArray(value)) {
        layout = layoutEditor(value, getStart, setStart);
        readers.push([path, () => layout.getLayout()]);
        items.push(h('div', { class: 'field wide', dataset: { field: path } },
          h('label', {}, labelOf(path), h('small', { class: 'hint' }, ' — ' + hintOf(path))),
          layout.el,
          h('p', { class: 'field-error', id: 'error-' + path, role: 'alert' })));
      } else if (path === 'agent.start' && Array.isArray(value) && value.length === 2) {
        startInputs = value.map((v, i) => h('input', {
          type: 'number', id: idFor(path) + (i ? '-col' : ''), name: `${path}[${i}]`, value: String(v), step: 1,
          'aria-label': i ? 'start column' : 'start row', onchange: () => layout && layout.redraw(),
        }));
        readers.push([path, () => startInputs.map((x) => Number(x.value))]);
        items.push(field(path, h('div', { class: 'pair', id: idFor(path) }, startInputs)));
      } else if (value && typeof value === 'object' && !Array.isArray(value)) {
        items.push(null); // sections are placed after the scalars
      } else {
        items.push(scalar(path, value));
      }
    }
    return items.filter(Boolean);
  }

  const top = h('fieldset', { class: 'section', dataset: { section: 'job' } }, h('legend', {}, 'Job'), h('div', { class: 'fields' }, section('', defaults)));
  const parts = [top];
  for (const [key, value] of ordered(defaults, '')) {
    if (value && typeof value === 'object' && !Array.isArray(value)) {
      parts.push(h('fieldset', { class: 'section', dataset: { section: key } },
        h('legend', {}, labelOf(key)),
        h('div', { class: 'fields' }, section(key, value))));
    }
  }
  // The layout grid draws its start marker once the start inputs exist.
  if (layout) layout.redraw();

  function read() {
    const out = {};
    for (const [path, get] of readers) {
      const v = get();
      if (v === undefined) continue;
      const keys = path.split('.');
      let o = out;
      for (const k of keys.slice(0, -1)) o = o[k] || (o[k] = {});
      o[keys[keys.length - 1]] = v;
    }
    return out;
  }
  return { parts, read };
}

/** The element that shows an error for `field`: the field itself, or its nearest parent. */
export function errorSlot(form, field) {
  let f = field || '';
  while (f) {
    const el = form.querySelector(`[data-field="${CSS.escape(f)}"] .field-error`);
    if (el) return el;
    const cut = Math.max(f.lastIndexOf('.'), f.lastIndexOf('['));
    f = cut > 0 ? f.slice(0, cut) : '';
  }
  return null;
}

export function mountNewJob(root, params) {
  const formError = h('p', { class: 'form-error', id: 'form-error', role: 'alert' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'submit-job' }, 'Start job');
  const form = h('form', { class: 'card job-form', id: 'new-job-form', novalidate: true },
    h('div', { class: 'card-head' }, h('h1', {}, 'New job'),
      h('div', { class: 'actions' }, h('button', { type: 'button', id: 'reset-defaults', onclick: () => load(null) }, 'Reset to defaults'))),
    h('p', { class: 'muted' }, 'Every field starts at the daemon’s default. Change what you like; the daemon checks it.'),
    h('div', { class: 'form-body' }, h('p', { class: 'muted' }, 'Loading defaults…')),
    formError,
    h('div', { class: 'row-end sticky-submit' }, submit));
  root.append(form);
  let reader = null;
  let alive = true;
  let idemKey = crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2);

  async function load(fromId) {
    try {
      let cfg = await api.defaults();
      if (fromId) {
        const job = await api.job(fromId);
        if (job && job.config) cfg = job.config;
      }
      if (!alive) return;
      const { parts, read } = buildFields(cfg);
      reader = read;
      form.querySelector('.form-body').replaceChildren(...parts);
      clearErrors();
    } catch (e) {
      formError.textContent = `Could not load the defaults: ${e.message}`;
    }
  }
  function clearErrors() {
    formError.textContent = '';
    for (const el of form.querySelectorAll('.field-error')) el.textContent = '';
    for (const el of form.querySelectorAll('.field.invalid')) el.classList.remove('invalid');
  }
  form.addEventListener('input', () => { idemKey = crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2); });
  form.addEventListener('click', (ev) => { if (ev.target.closest('#layout-grid')) idemKey = crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2); });
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    if (!reader) return;
    clearErrors();
    submit.disabled = true;
    submit.textContent = 'Starting…';
    try {
      const job = await api.createJob(reader(), idemKey);
      location.hash = `#/jobs/${job.id}`;
    } catch (e) {
      const slot = e instanceof ApiError ? errorSlot(form, e.field) : null;
      if (slot) {
        slot.textContent = e.message;
        const f = slot.closest('.field');
        f.classList.add('invalid');
        f.scrollIntoView({ block: 'center', behavior: 'smooth' });
        const input = f.querySelector('input, select');
        if (input) input.focus({ preventScroll: true });
      } else {
        formError.textContent = e.message;
      }
    } finally {
      submit.disabled = false;
      submit.textContent = 'Start job';
    }
  });
  load(params.get('from'));
  return () => { alive = false; };
}

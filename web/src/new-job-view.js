// The new-job form, built from GET /api/v1/defaults and the field table (form-fields.js), so
// every field of the configuration (SPEC section 9) is editable, including ones this page has
// never heard of. Honest about defaults: a field starts empty with its default as the
// placeholder ("500 (default)"), and only an empty field means "the default"; text that is not
// a number is an error, never a silent default. Every error shows at once, beside its field, in
// plain words; the three operator rates show their live sum; a world no agent can survive in
// gets a warning. The world layout is a clickable grid; further variables (agent.variables) are
// rows of a small table, and their letters join the grid's cycle; the senses (agent.senses) are
// checkboxes.
import { api, ApiError } from './api.js';
import { h } from './dom.js';
import { cellKind, CELL } from './replay-model.js';
import { SENSES, sensesOf, sensesValue } from './senses.js';
import { FIELDS, fieldOf, labelOf, rank, parseNumber, parseLayers, parseActivations, parseVariables, VARIABLE_COLUMNS, optimiserFields, crossChecks, worldWarnings, plainMessage, slotFor, at, ratesSum } from './form-fields.js';

function ordered(obj, prefix) {
  const full = (k) => (prefix ? `${prefix}.${k}` : k);
  return Object.entries(obj).sort((a, b) => rank(full(a[0])) - rank(full(b[0])));
}

const idFor = (path) => 'f-' + path.replace(/[^a-zA-Z0-9_]/g, '-');
const shown = (v) => (typeof v === 'string' ? v : JSON.stringify(v));

function kindFits(spec, def) {
  if (!spec) return false;
  if (spec.kind === 'int' || spec.kind === 'number') return typeof def === 'number';
  if (spec.kind === 'choice' || spec.kind === 'text') return typeof def === 'string';
  if (spec.kind === 'layers') return typeof def === 'number' || Array.isArray(def);
  if (spec.kind === 'activations') return typeof def === 'string' || Array.isArray(def);
  return true;
}

/**
 * The clickable layout editor; getLayout() returns the rows as strings of 0/H/E and the letters
 * of the declared variables (getLetters(), in their order).
 */
function layoutEditor(initial, getStart, setStart, onChange, getLetters = () => '', initialLetters = '') {
  let rows = (initial && initial.length ? initial : ['H000', '0000', '000E', '0E00']).map((r) =>
    [...r].map((ch) => cellKind(ch, initialLetters)).join(''));
  let mode = 'cell';
  const grid = h('div', { class: 'grid editor', id: 'layout-grid', role: 'group', 'aria-label': 'World layout' });
  const rowsIn = h('input', { type: 'number', id: 'layout-rows', min: 1, max: 64, value: rows.length, 'aria-label': 'Rows', onchange: resize });
  const colsIn = h('input', { type: 'number', id: 'layout-cols', min: 1, max: 64, value: rows[0].length, 'aria-label': 'Columns', onchange: resize });
  const counts = h('span', { class: 'muted small', id: 'layout-counts' });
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
    onChange();
  }
  function cycle(i, j) {
    const order = [CELL.EMPTY, CELL.HOME, CELL.ENERGY, ...getLetters()];
    const cur = rows[i][j];
    const nxt = order[(order.indexOf(cur) + 1) % order.length];
    rows[i] = rows[i].slice(0, j) + nxt + rows[i].slice(j + 1);
  }
  function draw() {
    const start = getStart();
    grid.style.setProperty('--cols', rows[0].length);
    grid.replaceChildren(...rows.flatMap((r, i) => [...r].map((ch, j) => {
      const isStart = start && start[0] === i && start[1] === j;
      const vi = getLetters().indexOf(ch);
      const kind = ch === CELL.HOME ? 'home' : ch === CELL.ENERGY ? 'energy' : ch !== CELL.EMPTY ? 'variable' : 'empty';
      return h('button', {
        type: 'button',
        class: `cell ${kind}${vi >= 0 ? ` v${vi}` : ''}${isStart ? ' start' : ''}`,
        dataset: { row: i, col: j, kind },
        'aria-label': `row ${i} col ${j}: ${kind}${isStart ? ', agent start' : ''}`,
        onclick: () => {
          if (mode === 'start') setStart([i, j]);
          else cycle(i, j);
          draw();
          onChange();
        },
      }, ch === CELL.EMPTY ? '' : ch);
    })));
    const count = (ch) => rows.join('').split(ch).length - 1;
    const others = [...getLetters()].map((ch) => ` · ${count(ch)} ${ch}`).join('');
    counts.textContent = `${rows.length}×${rows[0].length} · ${count(CELL.HOME)} home · ${count(CELL.ENERGY)} energy${others}`;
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

/**
 * Builds the form's fields from the defaults and, for "run again", a job's configuration
 * (its values fill the fields). Returns the sections, read() -> {config, errors} and the
 * effective configuration for the live checks.
 */
function buildFields(defaults, values, onChange) {
  const readers = []; // [path, () => {value} | {error} | {}]
  let layout = null;
  let startInputs = null;
  let variables = null; // the further variables' editor
  const givenVariables = (values && values.agent && Array.isArray(values.agent.variables)) ? values.agent.variables : [];
  const letters = () => (variables ? variables.letters() : givenVariables.map((v) => v.cell).join(''));
  const startDefault = at(defaults, 'agent.start') || [0, 0];
  const getStart = () => {
    if (!startInputs) return null;
    return startInputs.map((inp, i) => (inp.value.trim() === '' ? startDefault[i] : Number(inp.value)));
  };
  const setStart = (rc) => { if (startInputs) { startInputs[0].value = rc[0]; startInputs[1].value = rc[1]; } };

  function field(path, control, { wide = false, extra = null } = {}) {
    const spec = fieldOf(path);
    const hint = spec && spec.hint;
    return h('div', { class: `field${wide ? ' wide' : ''}`, dataset: { field: path } },
      h('label', { for: control.id || undefined }, labelOf(path)),
      control,
      extra,
      hint ? h('small', { class: 'hint' }, hint) : null,
      h('p', { class: 'field-error', id: 'error-' + path, role: 'alert' }));
  }

  function scalar(path, def, given) {
    const id = idFor(path);
    // A table entry whose kind no longer fits the daemon's default (say `network.hidden`
    // becomes a list of layer sizes) is ignored: the field is then built from the default.
    const spec = kindFits(fieldOf(path), def) ? fieldOf(path) : {};
    const has = given !== undefined;
    const choices = spec.kind === 'choice' ? spec.choices : null;
    if (spec.kind === 'layers') {
      // One layer or several: "20" or "20, 10" (network.hidden, docs/brains.md).
      const text = (v) => (Array.isArray(v) ? v.join(', ') : String(v));
      const inp = h('input', { type: 'text', id, name: path, value: has ? text(given) : '', placeholder: `${text(def)} (default)`,
        autocomplete: 'off', spellcheck: false });
      readers.push([path, () => parseLayers(inp.value, spec)]);
      return field(path, inp);
    }
    if (spec.kind === 'activations') {
      // One name for every layer, or one per layer: "tanh" or "tanh, relu, linear".
      const text = (v) => (Array.isArray(v) ? v.join(', ') : String(v));
      const list = `act-${id}`;
      const inp = h('input', { type: 'text', id, name: path, value: has ? text(given) : '', placeholder: `${text(def)} (default)`,
        autocomplete: 'off', spellcheck: false, list });
      const options = h('datalist', { id: list }, spec.choices.map((c) => h('option', { value: c })));
      readers.push([path, () => parseActivations(inp.value, spec)]);
      return field(path, inp, { extra: options });
    }
    if (choices || typeof def === 'boolean') {
      const opts = choices ? [...new Set([...choices, def])] : [true, false];
      const sel = h('select', { id, name: path },
        h('option', { value: '', selected: !has }, `${shown(def)} (default)`),
        opts.map((o) => h('option', { value: shown(o), selected: has && o === given }, shown(o))));
      readers.push([path, () => (sel.value === '' ? {} : { value: typeof def === 'boolean' ? sel.value === 'true' : sel.value })]);
      return field(path, sel);
    }
    if (typeof def === 'number' || spec.kind === 'int' || spec.kind === 'number') {
      const kind = spec.kind || (Number.isInteger(def) ? 'int' : 'number');
      const inp = h('input', { type: 'text', id, name: path, value: has ? String(given) : '', placeholder: `${def} (default)`,
        inputmode: kind === 'int' ? 'numeric' : 'decimal', autocomplete: 'off', spellcheck: false });
      // A field without a table entry: a number, range checked by the daemon only.
      const rule = spec.kind ? spec : { kind, min: -Infinity, max: Infinity };
      readers.push([path, () => parseNumber(inp.value, rule)]);
      return field(path, inp);
    }
    if (typeof def === 'string') {
      const inp = h('input', { type: 'text', id, name: path, value: has ? given : '', placeholder: `${def} (default)`, maxlength: spec.maxLength });
      readers.push([path, () => {
        if (inp.value === '') return {};
        if (spec.maxLength && inp.value.length > spec.maxLength) return { error: `must be at most ${spec.maxLength} characters (got ${inp.value.length})` };
        return { value: inp.value };
      }]);
      return field(path, inp);
    }
    // Anything else (an array or null we don't know): edited as JSON.
    const inp = h('input', { type: 'text', id, name: path, value: has ? JSON.stringify(given) : '', placeholder: `${JSON.stringify(def)} (default)`, class: 'mono' });
    readers.push([path, () => {
      if (inp.value.trim() === '') return {};
      try { return { value: JSON.parse(inp.value) }; } catch { return { error: 'is not valid JSON' }; }
    }]);
    return field(path, inp, { wide: true });
  }

  const sumOut = h('output', { class: 'rates-sum', id: 'rates-sum' }, '');

  function section(prefix, obj, given) {
    const items = [];
    const entries = ordered(obj, prefix);
    // Virtual rows of the table (the rates' sum) sit after the last field they sum.
    for (const [key, def] of entries) {
      const path = prefix ? `${prefix}.${key}` : key;
      const val = given ? given[key] : undefined;
      if (path === 'world.layout' && Array.isArray(def)) {
        layout = layoutEditor(val || def, getStart, setStart, onChange, letters, givenVariables.map((v) => v.cell).join(''));
        readers.push([path, () => ({ value: layout.getLayout() })]);
        items.push(h('div', { class: 'field wide', dataset: { field: path } },
          h('label', {}, labelOf(path), h('small', { class: 'hint' }, ' — ' + FIELDS[path].hint)),
          layout.el,
          h('ul', { class: 'form-warnings', id: 'world-warnings', 'aria-live': 'polite' }),
          h('p', { class: 'field-error', id: 'error-' + path, role: 'alert' })));
      } else if (path === 'agent.start' && Array.isArray(def) && def.length === 2) {
        startInputs = def.map((v, i) => h('input', {
          type: 'text', inputmode: 'numeric', id: idFor(path) + (i ? '-col' : ''), name: `${path}[${i}]`, value: val ? String(val[i]) : '',
          placeholder: `${v} (default)`, 'aria-label': i ? 'start column' : 'start row', oninput: () => layout && layout.redraw(),
        }));
        readers.push([path, () => {
          const raw = startInputs.map((x) => x.value.trim());
          if (raw.every((x) => x === '')) return {};
          const parsed = raw.map((x, i) => (x === '' ? { value: def[i] } : parseNumber(x, { kind: 'int', min: 0, max: 63 })));
          const bad = parsed.find((p) => p.error);
          if (bad) return { error: `row and column must be whole numbers from 0 to 63 (${bad.error})` };
          return { value: parsed.map((p) => p.value) };
        }]);
        items.push(field(path, h('div', { class: 'pair', id: idFor(path) }, startInputs)));
      } else if (path === 'agent.senses' || path === 'agent.variables') {
        // their own editors, placed after the agent's scalars
      } else if (def && typeof def === 'object' && !Array.isArray(def)) {
        // sections are placed after the scalars
      } else {
        items.push(scalar(path, def, val));
      }
      if (path === 'ga.reproduction_rate') {
        items.push(h('div', { class: 'field wide', dataset: { field: 'ga.rates' } },
          h('label', { for: 'rates-sum' }, labelOf('ga.rates')), sumOut,
          h('small', { class: 'hint' }, FIELDS['ga.rates'].hint),
          h('p', { class: 'field-error', id: 'error-ga.rates', role: 'alert' })));
      }
    }
    return items;
  }

  /**
   * The optimiser: a kind, then only the fields that kind reads (the daemon refuses the
   * others). "ga" (the default) sends no optimiser section at all.
   */
  function optimiserSection(given) {
    const g = given || {};
    const kinds = FIELDS['optimiser.kind'].choices;
    const kindSel = h('select', { id: idFor('optimiser.kind'), name: 'optimiser.kind' },
      h('option', { value: '', selected: !g.kind }, 'ga (default)'),
      kinds.filter((k) => k !== 'ga').map((k) => h('option', { value: k, selected: g.kind === k }, k)));
    const mutSel = h('select', { id: idFor('optimiser.mutation'), name: 'optimiser.mutation' },
      h('option', { value: '', selected: !g.mutation }, 'gaussian (default)'),
      FIELDS['optimiser.mutation'].choices.map((m) => h('option', { value: m, selected: g.mutation === m }, m)));
    const num = (f) => h('input', { type: 'text', id: idFor(`optimiser.${f}`), name: `optimiser.${f}`, value: g[f] !== undefined ? String(g[f]) : '',
      placeholder: `${FIELDS[`optimiser.${f}`].default} (default)`, autocomplete: 'off', spellcheck: false, inputmode: f === 'sigma' ? 'decimal' : 'numeric' });
    const inputs = { mutation: mutSel, sigma: num('sigma'), population: num('population') };
    const boxes = Object.fromEntries(Object.entries(inputs).map(([f, el]) => [f, field(`optimiser.${f}`, el)]));
    const mutation = () => mutSel.value || 'gaussian';
    const sync = () => {
      const on = optimiserFields(kindSel.value, mutation());
      for (const [f, box] of Object.entries(boxes)) box.hidden = !on.includes(f);
    };
    kindSel.addEventListener('change', sync);
    mutSel.addEventListener('change', sync);
    sync();
    for (const f of ['mutation', 'sigma', 'population']) {
      readers.push([`optimiser.${f}`, () => {
        if (!optimiserFields(kindSel.value, mutation()).includes(f)) return {};
        if (f === 'mutation') return mutSel.value ? { value: mutSel.value } : {};
        return parseNumber(inputs[f].value, FIELDS[`optimiser.${f}`]);
      }]);
    }
    readers.push(['optimiser.kind', () => (kindSel.value ? { value: kindSel.value } : {})]);
    return h('fieldset', { class: 'section', dataset: { section: 'optimiser' } }, h('legend', {}, labelOf('optimiser')),
      h('div', { class: 'fields' }, field('optimiser.kind', kindSel), boxes.mutation, boxes.sigma, boxes.population));
  }

  /**
   * The further variables (agent.variables, docs/bodies.md): one row each, added and removed
   * with buttons; an empty table sends none (the paper's agent).
   */
  function variablesEditor(given) {
    const body = h('tbody', {});
    const rows = [];
    const changed = () => { if (layout) layout.redraw(); onChange(); };
    function addRow(v = {}) {
      const inputs = Object.fromEntries(VARIABLE_COLUMNS.map((col) => [col.key, h('input', {
        type: 'text', class: col.kind === 'letter' ? 'letter' : '', name: `agent.variables[${rows.length}].${col.key}`,
        value: v[col.key] !== undefined ? String(v[col.key]) : '', maxlength: col.kind === 'letter' ? 1 : undefined,
        placeholder: col.placeholder || `${col.default} (default)`, 'aria-label': col.label, autocomplete: 'off', spellcheck: false,
        oninput: changed,
      })]));
      const row = { inputs };
      const tr = h('tr', { class: 'variable-row' }, VARIABLE_COLUMNS.map((col) => h('td', {}, inputs[col.key])),
        h('td', {}, h('button', { type: 'button', class: 'remove-variable', 'aria-label': 'Remove variable', onclick: () => {
          rows.splice(rows.indexOf(row), 1);
          tr.remove();
          changed();
        } }, '×')));
      rows.push(row);
      body.append(tr);
    }
    for (const v of given) addRow(v);
    const read = () => parseVariables(rows.map((r) => Object.fromEntries(Object.entries(r.inputs).map(([k, el]) => [k, el.value]))));
    readers.push(['agent.variables', read]);
    const add = h('button', { type: 'button', id: 'add-variable', onclick: () => { if (rows.length < 8) { addRow(); changed(); } } }, '+ Add variable');
    const el = h('div', { class: 'field wide variables-editor', dataset: { field: 'agent.variables' } },
      h('label', {}, labelOf('agent.variables'), h('small', { class: 'hint' }, ' — ' + FIELDS['agent.variables'].hint)),
      // Seven columns do not fit a phone: the table scrolls inside its own box.
      h('div', { class: 'table-scroll', tabindex: 0, role: 'region', 'aria-label': 'Further variables (scrolls sideways)' },
        h('table', { id: 'variables-table' }, h('thead', {}, h('tr', {}, VARIABLE_COLUMNS.map((c) => h('th', {}, c.label)), h('th', {}, h('span', { class: 'sr-only' }, 'Remove')))), body)),
      add,
      h('p', { class: 'field-error', id: 'error-agent.variables', role: 'alert' }));
    return {
      el,
      letters: () => rows.map((r) => r.inputs.cell.value.trim().toUpperCase()).filter((c) => /^[A-Z]$/.test(c) && c !== 'H' && c !== 'E').join(''),
    };
  }

  /**
   * The senses (agent.senses, web/src/senses.js): "cell" always on, one checkbox for each other
   * sense; none ticked sends no agent.senses (the paper's agent).
   */
  function sensesEditor(given) {
    const boxes = SENSES.map((s) => h('label', { class: 'inline toggle', title: s.hint },
      h('input', { type: 'checkbox', id: `sense-${s.key}`, name: 'agent.senses', value: s.key, checked: given.has(s.key) }), ` ${s.label}`));
    readers.push(['agent.senses', () => sensesValue(boxes.map((b) => b.querySelector('input')).filter((i) => i.checked).map((i) => i.value))]);
    return h('div', { class: 'field wide senses-editor', dataset: { field: 'agent.senses' } },
      h('span', { class: 'label', id: 'senses-label' }, labelOf('agent.senses'), h('small', { class: 'hint' }, ' — ' + FIELDS['agent.senses'].hint)),
      h('div', { class: 'senses-boxes', role: 'group', 'aria-labelledby': 'senses-label', id: 'senses' },
        h('label', { class: 'inline toggle', title: 'its own cell (home? energy? full?) and its levels: the paper’s five inputs' },
          h('input', { type: 'checkbox', id: 'sense-cell', checked: true, disabled: true }), ' cell'),
        boxes),
      h('p', { class: 'field-error', id: 'error-agent.senses', role: 'alert' }));
  }

  const top = h('fieldset', { class: 'section', dataset: { section: 'job' } }, h('legend', {}, 'Job'), h('div', { class: 'fields' }, section('', defaults, values)));
  const parts = [top];
  for (const [key, def] of ordered(defaults, '')) {
    if (key === 'optimiser') continue;
    if (def && typeof def === 'object' && !Array.isArray(def)) {
      const items = section(key, def, values ? values[key] : undefined);
      if (key === 'agent') {
        items.push(sensesEditor(sensesOf(values)));
        variables = variablesEditor(givenVariables);
        items.push(variables.el);
      }
      parts.push(h('fieldset', { class: 'section', dataset: { section: key } },
        h('legend', {}, labelOf(key)),
        h('div', { class: 'fields' }, items)));
    }
  }
  parts.push(optimiserSection(values ? values.optimiser : undefined));
  if (layout) layout.redraw();

  // What each field read when built: with a whole configuration under the fields (the JSON
  // editor), only a field that differs from it is laid over that configuration.
  const initial = new Map(readers.map(([path, get]) => [path, JSON.stringify(get())]));

  /**
   * {config (only what the user set; with changedOnly, only what differs from what the fields
   * were built with), effective (over the defaults), changed: the paths of the fields changed,
   * errors: [{field, message}]}
   */
  function read(changedOnly = false) {
    const config = {};
    const effective = structuredClone(defaults);
    const errors = [];
    const changed = [];
    for (const [path, get] of readers) {
      const r = get();
      if (r.error) { errors.push({ field: path, message: r.error }); continue; }
      if (JSON.stringify(r) !== initial.get(path)) changed.push(path);
      else if (changedOnly) continue;
      if (r.value === undefined) continue;
      const keys = path.split('.');
      let o = config;
      let e = effective;
      for (const k of keys.slice(0, -1)) { o = o[k] || (o[k] = {}); e = e[k] || (e[k] = {}); }
      o[keys[keys.length - 1]] = r.value;
      e[keys[keys.length - 1]] = r.value;
    }
    // Cross-field checks only where both fields read well (a bad field has its own error).
    const bad = new Set(errors.map((x) => x.field));
    for (const c of crossChecks(effective)) {
      const parts = c.field === 'ga.rates' ? FIELDS['ga.rates'].parts : [c.field];
      if (!parts.some((p) => bad.has(p))) errors.push(c);
    }
    return { config, effective, changed, errors };
  }

  /** The live parts: the rates' sum and the world warnings. */
  function live() {
    const { effective } = read();
    const sum = ratesSum(effective);
    sumOut.textContent = sum === null ? 'a rate is not a number' : `${Math.round(sum * 1e9) / 1e9}${Math.abs(sum - 1) <= 1e-9 ? ' ✓' : ' (must be 1)'}`;
    sumOut.className = `rates-sum ${sum !== null && Math.abs(sum - 1) <= 1e-9 ? 'good' : 'bad'}`;
    return { warnings: worldWarnings(effective) };
  }
  return { parts, read, live };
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

/**
 * A configuration laid over another: objects merged member by member, anything else (numbers,
 * strings, lists such as worlds or a layout) replaced whole.
 */
export function overlay(base, over) {
  if (!isObject(base) || !isObject(over)) return structuredClone(over);
  const out = structuredClone(base);
  for (const [k, v] of Object.entries(over)) out[k] = k in out ? overlay(out[k], v) : structuredClone(v);
  return out;
}
const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/**
 * The JSON editor's text as a configuration: {value} (null when empty: the fields alone), or
 * {error} in plain words.
 */
export function parseConfigJson(text) {
  const t = String(text || '').trim();
  if (!t) return { value: null };
  let v;
  try { v = JSON.parse(t); } catch (e) { return { error: `not valid JSON: ${e.message}` }; }
  if (!isObject(v)) return { error: `must be a JSON object (a job configuration), not ${Array.isArray(v) ? 'a list' : typeof v}` };
  return { value: v };
}

/**
 * Whether the daemon's error about `field` is about what the JSON editor holds rather than a
 * field of the form: no changed field is that field or holds it (a field's error may name one
 * of its parts: agent.variables[1].cell).
 */
export function jsonOwns(field, changed) {
  const f = String(field || '').replace(/^config\./, '');
  return !changed.some((p) => f === p || f.startsWith(p + '.') || f.startsWith(p + '['));
}

export function mountNewJob(root, params) {
  const formError = h('p', { class: 'form-error', id: 'form-error', role: 'alert' });
  // The whole configuration as JSON: every member of the job schema, the ones the fields above do
  // not have (worlds, test_worlds, episodes, fitness...) among them. "Run again" puts the job's
  // exact stored configuration here; a field changed above is laid over it.
  const jsonText = h('textarea', { id: 'config-json', class: 'mono', rows: 12, spellcheck: false, autocomplete: 'off',
    placeholder: '{"worlds": [{"layout": ["H000", "000E"]}], "episodes": 2}', 'aria-describedby': 'config-json-hint' });
  const jsonNote = h('p', { class: 'small', id: 'config-json-note', hidden: true });
  const jsonBox = h('details', { class: 'json-editor', id: 'config-json-box' },
    h('summary', {}, 'Whole configuration as JSON'),
    h('div', { class: 'field wide', dataset: { field: 'config-json' } },
      h('label', { for: 'config-json' }, 'Job configuration (JSON)'),
      jsonText,
      h('small', { class: 'hint', id: 'config-json-hint' }, 'Any member of the job configuration (docs/api.md), checked by the daemon when the job starts. Empty: the fields above alone. Otherwise this is the job, and a field you change above is laid over it.'),
      h('p', { class: 'field-error', id: 'error-config-json', role: 'alert' })));
  const errorsHead = h('p', { class: 'form-errors-head', id: 'form-errors-head', role: 'alert' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'submit-job' }, 'Start job');
  const form = h('form', { class: 'card job-form', id: 'new-job-form', novalidate: true },
    h('div', { class: 'card-head' }, h('h1', {}, 'New job'),
      h('div', { class: 'actions' }, h('button', { type: 'button', id: 'reset-defaults', onclick: () => load(null) }, 'Reset to defaults'))),
    h('p', { class: 'muted' }, 'An empty field takes the daemon’s default, shown in grey. Change what you like; every field is checked before the job starts.'),
    jsonNote,
    h('div', { class: 'form-body' }, h('p', { class: 'muted' }, 'Loading defaults…')),
    jsonBox,
    formError,
    h('div', { class: 'row-end sticky-submit' }, errorsHead, submit));
  root.append(form);
  let fields = null;
  let alive = true;
  const newKey = () => (crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2));
  let idemKey = newKey();

  // A configuration with several worlds (`worlds`): the World fields are not its worlds.
  let severalWorlds = false;
  function refreshLive() {
    if (!fields) return;
    // (The warnings are about the World fields' world: none for a job of several worlds.)
    const warnings = severalWorlds ? [] : fields.live().warnings;
    if (severalWorlds) fields.live();
    const list = form.querySelector('#world-warnings');
    if (list) list.replaceChildren(...warnings.map((w) => h('li', { dataset: { warning: w.kind } }, w.message)));
  }

  async function load(fromId) {
    try {
      const defaults = await api.defaults();
      let values = null;
      if (fromId) {
        const job = await api.job(fromId);
        if (job && job.config) values = job.config;
      }
      if (!alive) return;
      // Run again: the job's exact configuration in the JSON editor, so that what the fields
      // cannot express (several worlds, test worlds, episodes, fitness...) is kept too.
      jsonText.value = values ? JSON.stringify(values, null, 2) : '';
      jsonBox.open = Boolean(values);
      jsonNote.hidden = !values;
      jsonNote.textContent = values ? `Run again of job #${fromId}: the whole configuration below (“Whole configuration as JSON”) is that job’s, exactly as stored; a field you change is laid over it.` : '';
      fields = buildFields(defaults, values, () => { idemKey = newKey(); refreshLive(); });
      form.querySelector('.form-body').replaceChildren(...fields.parts);
      severalWorlds = Boolean(values && Array.isArray(values.worlds) && values.worlds.length);
      const worldSection = form.querySelector('fieldset[data-section="world"]');
      if (severalWorlds && worldSection) {
        const tests = Array.isArray(values.test_worlds) ? values.test_worlds.length : 0;
        worldSection.querySelector('legend').after(h('p', { class: 'small note', id: 'world-note' },
          `This job trains in the ${values.worlds.length} worlds of its “worlds”${tests ? ` (and is tested in the ${tests} of its “test_worlds”)` : ''}, in the JSON below; these fields describe a single world and are not part of it. Edit the worlds in the JSON.`));
      }
      clearErrors();
      refreshLive();
    } catch (e) {
      formError.textContent = `Could not load the defaults: ${e.message}`;
    }
  }
  function clearErrors() {
    formError.textContent = '';
    errorsHead.textContent = '';
    for (const el of form.querySelectorAll('.field-error')) { el.textContent = ''; delete el.dataset.field; }
    for (const el of form.querySelectorAll('.field.invalid')) el.classList.remove('invalid');
  }
  /** Shows every error beside its field; returns the first field's element. */
  function showErrors(errors) {
    let first = null;
    for (const e of errors) {
      const slot = errorSlot(form, e.field);
      if (!slot) { formError.textContent = (formError.textContent ? formError.textContent + ' ' : '') + e.message; continue; }
      slot.textContent = slot.textContent ? `${slot.textContent}; ${e.message}` : e.message;
      const f = slot.closest('.field');
      f.classList.add('invalid');
      if (!first) first = f;
    }
    const n = errors.length;
    errorsHead.textContent = n ? `${n} field${n > 1 ? 's need' : ' needs'} a change` : '';
    if (first) {
      first.scrollIntoView({ block: 'center', behavior: 'smooth' });
      const input = first.querySelector('input, select, textarea');
      if (input) input.focus({ preventScroll: true });
    }
  }
  form.addEventListener('input', () => { idemKey = newKey(); refreshLive(); });
  form.addEventListener('change', () => refreshLive());
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    if (!fields) return;
    clearErrors();
    const base = parseConfigJson(jsonText.value);
    const { config: fromFields, changed, errors } = fields.read(Boolean(base.value));
    if (base.error) errors.push({ field: 'config-json', message: base.error });
    if (errors.length) { if (base.error) jsonBox.open = true; showErrors(errors); return; }
    const config = base.value ? overlay(base.value, fromFields) : fromFields;
    submit.disabled = true;
    submit.textContent = 'Starting…';
    try {
      const job = await api.createJob(config, idemKey);
      location.hash = `#/jobs/${job.id}`;
    } catch (e) {
      if (e instanceof ApiError && e.status !== 0 && base.value && e.field && jsonOwns(e.field, changed)) {
        // About what the JSON holds: said there, the field named as the daemon names it.
        jsonBox.open = true;
        const slot = form.querySelector('#error-config-json');
        slot.dataset.field = e.field;
        showErrors([{ field: 'config-json', message: `${e.field}: ${plainMessage(e.message, e.field)}` }]);
      } else if (e instanceof ApiError && e.status !== 0) {
        const field = slotFor(e.field, e.message);
        showErrors([{ field, message: plainMessage(e.message, e.field) }]);
      } else {
        formError.textContent = `The job was not started: ${e.message}`;
      }
    } finally {
      submit.disabled = false;
      submit.textContent = 'Start job';
    }
  });
  load(params.get('from'));
  return () => { alive = false; };
}

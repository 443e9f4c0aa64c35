// The replay: a life record animated on the job's world. The agent, home cells, energy cells
// (full, or regrowing with the steps left), energy and maintenance bars, the action, the step;
// play, pause, step forward and back, speed. Keys: space plays or pauses, arrows step. Further
// variables (agent.variables) get their cells in a colour of their own and a bar each. A life
// whose record carries `inputs` (agent.senses beyond "cell") gets a readout of what the agent
// senses in each frame: its neighbours, the scents here and around it, its last action.
import { h, num } from './dom.js';
import { inputsAt, sensedGroups, WAYS } from './senses.js';
import { buildFrames, CELL } from './replay-model.js';
import { simulate, compareLives, shapeOf } from './agent-mind.js';
import { MindStrip } from './mind-strip.js';

const ARROWS = { stay: '•', north: '↑', east: '→', south: '↓', west: '←' };
const SPEEDS = [1, 2, 5, 10, 20, 50, 100];

// Control icons as inline SVG: media-control glyphs are missing from many system fonts.
const PATHS = {
  first: 'M5 4h2v16H5zM20 4v16L9 12z',
  back: 'M18 4v16L6 12z',
  play: 'M7 4v16l13-8z',
  pause: 'M6 4h4v16H6zM14 4h4v16h-4z',
  forward: 'M6 4v16l12-8z',
  last: 'M17 4h2v16h-2zM4 4v16l11-8z',
};
function icon(name) {
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('viewBox', '0 0 24 24');
  svg.setAttribute('aria-hidden', 'true');
  svg.setAttribute('class', 'icon');
  const p = document.createElementNS('http://www.w3.org/2000/svg', 'path');
  p.setAttribute('d', PATHS[name]);
  svg.append(p);
  return svg;
}

export class Replay {
  constructor() {
    this.model = null;
    this.k = 0;
    this.timer = null;
    this.speed = 10;
    this.grid = h('div', { class: 'grid replay-grid', id: 'replay-grid', role: 'img', 'aria-label': 'Replay world' });
    this.stepEl = h('span', { id: 'replay-step', class: 'big mono' }, '0');
    this.ageEl = h('span', { id: 'replay-age', class: 'mono' }, '0');
    this.actionEl = h('span', { id: 'replay-action', class: 'action' }, '–');
    this.noteEl = h('span', { class: 'muted small', id: 'replay-note' }, '');
    this.energyBar = bar('energy');
    this.maintBar = bar('maintenance');
    this.playBtn = h('button', { type: 'button', id: 'replay-play', class: 'primary', onclick: () => this.toggle() }, icon('play'), ' Play');
    this.slider = h('input', { type: 'range', id: 'replay-slider', min: 0, max: 0, value: 0, 'aria-label': 'Step', oninput: () => { this.pause(); this.show(Number(this.slider.value)); } });
    const speedSel = h('select', { id: 'replay-speed', 'aria-label': 'Speed', onchange: () => { this.speed = Number(speedSel.value); if (this.timer) { this.pause(); this.play(); } } },
      SPEEDS.map((s) => h('option', { value: s, selected: s === this.speed }, `${s} steps/s`)));
    this.title = h('span', { id: 'replay-title' }, '');
    this.causeEl = h('span', { id: 'replay-cause', class: 'muted small' }, '');
    this.varBars = h('div', { class: 'variable-bars', id: 'replay-variables' });
    this.sensesEl = h('div', { class: 'senses-readout', id: 'replay-senses', role: 'group', 'aria-label': 'What the agent senses', hidden: true });
    this.mind = new MindStrip((step) => { this.pause(); this.show(step); });
    this.el = h('div', { class: 'replay', tabindex: 0, onkeydown: (ev) => this.key(ev) },
      h('div', { class: 'replay-head' }, this.title, this.causeEl),
      h('div', { class: 'replay-body' },
        this.grid,
        h('div', { class: 'replay-side' },
          h('div', { class: 'stepline' }, 'Step ', this.stepEl, ' / ', this.ageEl),
          h('div', { class: 'actionline' }, 'Action: ', this.actionEl, ' ', this.noteEl),
          this.energyBar.el,
          this.maintBar.el,
          this.varBars,
          this.sensesEl,
          h('div', { class: 'legend' },
            h('span', { class: 'cell home mini' }, 'H'), ' home ',
            h('span', { class: 'cell energy mini' }, 'E'), ' full ',
            h('span', { class: 'cell energy empty-now mini', style: '--fill:.4' }, h('span', { class: 'left' }, '3')), ' regrowing (steps left)'))),
      h('div', { class: 'controls' },
        h('button', { type: 'button', id: 'replay-first', title: 'First step', 'aria-label': 'First step', onclick: () => { this.pause(); this.show(0); } }, icon('first')),
        h('button', { type: 'button', id: 'replay-back', title: 'Step back', 'aria-label': 'Step back', onclick: () => { this.pause(); this.show(this.k - 1); } }, icon('back')),
        this.playBtn,
        h('button', { type: 'button', id: 'replay-forward', title: 'Step forward', 'aria-label': 'Step forward', onclick: () => { this.pause(); this.show(this.k + 1); } }, icon('forward')),
        h('button', { type: 'button', id: 'replay-last', title: 'Last step', 'aria-label': 'Last step', onclick: () => { this.pause(); this.show(this.last()); } }, icon('last')),
        speedSel),
      this.slider,
      this.mind.el);
  }

  last() { return this.model ? this.model.frames.length - 1 : 0; }

  /**
   * Shows a life (SPEC section 11) in the world of `config`; `title` says whose life it is.
   * With the genome, the strip under the replay shows the network's activations, recomputed in
   * the browser (the life record has none).
   */
  load(life, config, title, genome) {
    this.pause();
    this.model = buildFrames(life, config);
    this.life = life;
    this.sensesEl.hidden = !(life && Array.isArray(life.inputs));
    this.mind.hide();
    if (genome && Array.isArray(genome.genes) && genome.network) {
      try {
        const trace = simulate(genome, config);
        this.mind.load(trace, compareLives(trace, life), shapeOf(genome.network));
      } catch (e) {
        this.mind.el.hidden = false;
        this.mind.status.textContent = `The network could not be recomputed here: ${e.message}`;
      }
    }
    const { world } = this.model;
    this.grid.style.setProperty('--cols', world.cols);
    this.cells = [];
    const cells = [];
    for (let r = 0; r < world.rows; r++) {
      for (let c = 0; c < world.cols; c++) {
        const ch = world.layout[r][c];
        const vi = world.variables.findIndex((v) => v.cell === ch);
        const kind = ch === CELL.HOME ? 'home' : ch === CELL.ENERGY ? 'energy' : vi >= 0 ? 'variable' : 'empty';
        // An energy or variable cell holds its letter and, while regrowing, the steps left in a
        // corner badge that stays readable under the agent.
        const el = kind === 'energy' || kind === 'variable'
          ? h('div', { class: `cell ${kind}${vi >= 0 ? ` v${vi}` : ''}`, dataset: { row: r, col: c, variable: vi >= 0 ? world.variables[vi].name : undefined } },
            h('span', { class: 'letter' }, ch), h('span', { class: 'left' }))
          : h('div', { class: `cell ${kind}`, dataset: { row: r, col: c } }, kind === 'home' ? 'H' : '');
        cells.push(el);
      }
    }
    this.cells = cells;
    this.agent = h('div', { class: 'agent', id: 'replay-agent', role: 'img', 'aria-label': 'agent' });
    this.grid.replaceChildren(...cells);
    this.slider.max = String(this.last());
    this.ageEl.textContent = String(this.model.age);
    this.title.textContent = title || 'Replay';
    this.causeEl.textContent = `lived ${this.model.age} steps · ended by ${this.model.cause}${this.model.cause === 'max_age' ? ' (survived)' : ''}`;
    this.energyBar.setMax(world.maxEnergy);
    this.maintBar.setMax(world.maxMaintenance);
    this.bars = world.variables.map((v, i) => {
      const b = bar(v.name, `variable v${i}`);
      b.setMax(v.max);
      return b;
    });
    this.varBars.replaceChildren(...this.bars.map((b) => b.el));
    this.show(0);
  }

  show(k) {
    if (!this.model) return;
    this.k = Math.max(0, Math.min(this.last(), k));
    const f = this.model.frames[this.k];
    const { world } = this.model;
    for (let r = 0; r < world.rows; r++) {
      for (let c = 0; c < world.cols; c++) {
        const el = this.cells[r * world.cols + c];
        const ch = world.layout[r][c];
        const v = world.variables.find((x) => x.cell === ch);
        if (ch !== CELL.ENERGY && !v) continue;
        const name = v ? v.name : 'energy';
        const delay = v ? v.delay : world.delay;
        const left = f.empty.get(`${r},${c}`);
        el.classList.toggle('empty-now', left !== undefined);
        el.style.setProperty('--fill', left === undefined ? 1 : (1 - left / Math.max(1, delay)).toFixed(3));
        el.querySelector('.letter').textContent = left === undefined ? ch : '';
        el.querySelector('.left').textContent = left === undefined ? '' : String(left);
        el.title = left === undefined ? `${name}: full` : `${name}: regrowing, empty for ${left} more step${left > 1 ? 's' : ''}`;
      }
    }
    const idx = f.row * world.cols + f.col;
    if (this.cells[idx]) this.cells[idx].append(this.agent);
    this.agent.dataset.action = f.action || 'start';
    this.stepEl.textContent = String(f.t);
    this.actionEl.textContent = f.action ? `${ARROWS[f.action] || ''} ${f.action}` : 'start';
    const cell = world.layout[f.row] ? world.layout[f.row][f.col] : '';
    this.noteEl.textContent = f.ate ? 'took energy' : f.took ? `took ${f.took}` : (f.action === 'stay' && cell === CELL.HOME ? 'maintained at home' : '');
    this.energyBar.set(f.energy);
    this.maintBar.set(f.maintenance);
    world.variables.forEach((v, i) => this.bars[i].set(f.variables[v.name]));
    this.slider.value = String(this.k);
    if (!this.sensesEl.hidden) this.showSenses(this.k);
    this.mind.show(this.k);
    if (this.k >= this.last()) this.pause();
  }

  /** What the agent senses in frame k: the inputs of step k + 1 (none after the last step). */
  showSenses(k) {
    const x = inputsAt(this.life, k);
    this.sensesEl.dataset.step = String(k + 1);
    const head = h('div', { class: 'senses-head' }, x ? `Senses now (the inputs of step ${k + 1})` : 'Senses now: nothing (the life has ended)');
    if (!x) { this.sensesEl.replaceChildren(head); return; }
    const g = sensedGroups(this.life.inputs, x);
    const parts = [head];
    if (g.neighbours) parts.push(compass(g));
    if (g.scents) parts.push(scentTable(g.scents));
    if (g.drive !== null) {
      const shown = g.drive.map((w) => (w === 'here' ? 'here' : `${ARROWS[w]} ${w}`)).join(', ');
      parts.push(h('div', { class: 'senses-last', id: 'senses-drive', dataset: { ways: g.drive.join(',') },
        title: 'the places nearest to what the agent needs most (its lowest level)' }, 'Drive: ',
      h('span', { class: 'action' }, shown || 'nothing to go for (none in the world)')));
    }
    if (g.lastAction !== null) {
      parts.push(h('div', { class: 'senses-last', id: 'senses-last', dataset: { action: g.lastAction } }, 'Last action: ',
        h('span', { class: 'action' }, g.lastAction === 'none' ? 'none (first step)' : `${ARROWS[g.lastAction] || ''} ${g.lastAction}`)));
    }
    this.sensesEl.replaceChildren(...parts);
  }

  play() {
    if (!this.model || this.timer) return;
    if (this.k >= this.last()) this.show(0);
    // One timer tick per frame up to 50 steps/s; faster speeds skip frames.
    const interval = Math.max(20, 1000 / this.speed);
    const stride = Math.max(1, Math.round(this.speed / 50));
    this.timer = setInterval(() => this.show(this.k + stride), interval);
    this.playBtn.replaceChildren(icon('pause'), ' Pause');
    this.playBtn.setAttribute('aria-pressed', 'true');
  }

  pause() {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.playBtn.replaceChildren(icon('play'), ' Play');
    this.playBtn.setAttribute('aria-pressed', 'false');
  }

  toggle() { if (this.timer) this.pause(); else this.play(); }

  key(ev) {
    if (ev.target.closest('select, input')) return;
    if (ev.key === ' ') { ev.preventDefault(); this.toggle(); }
    else if (ev.key === 'ArrowRight') { ev.preventDefault(); this.pause(); this.show(this.k + 1); }
    else if (ev.key === 'ArrowLeft') { ev.preventDefault(); this.pause(); this.show(this.k - 1); }
  }

  destroy() { this.pause(); }
}

/** What a cell reads as in the senses: home, full energy, regrowing energy, or nothing. */
function sensedCell(c) {
  if (c.home === 1) return { kind: 'home', text: 'H', words: 'home' };
  if (c.full_energy_cell === 1) return { kind: 'energy', text: 'E', words: 'energy cell, full' };
  if (c.energy_cell === 1) return { kind: 'energy empty-now', text: '', words: 'energy cell, regrowing' };
  return { kind: 'empty', text: '', words: 'nothing' };
}

/** The agent's cell and its four neighbours as it senses them, as a compass. */
function compass(g) {
  const at = { north: [0, 1], west: [1, 0], east: [1, 2], south: [2, 1] };
  const cells = [];
  const put = (r, c, el) => { cells[r * 3 + c] = el; };
  const here = sensedCell(g.cell);
  put(1, 1, h('div', { class: `sense-cell here ${here.kind}`, title: `here: ${here.words}`, dataset: { way: 'here' } }, here.text));
  for (const n of g.neighbours) {
    const s = sensedCell(n);
    const [r, c] = at[n.way];
    put(r, c, h('div', {
      class: `sense-cell ${s.kind}`, title: `${n.way}: ${s.words}`,
      dataset: { way: n.way, home: n.home, energy: n.energy_cell, full: n.full_energy_cell },
    }, s.text));
  }
  for (let i = 0; i < 9; i++) if (!cells[i]) cells[i] = h('div', { class: 'sense-gap', 'aria-hidden': 'true' });
  return h('div', { class: 'senses-block' }, h('div', { class: 'senses-label' }, 'Neighbours'),
    h('div', { class: 'sense-compass', id: 'senses-neighbours', role: 'img',
      'aria-label': `neighbours: ${g.neighbours.map((n) => `${n.way} ${sensedCell(n).words}`).join(', ')}` }, cells));
}

/** The three scents, here and on each neighbour: a bar and its value each; the strongest way bold. */
function scentTable(scents) {
  const ways = ['here', ...WAYS];
  const short = { here: 'here', north: 'N', east: 'E', south: 'S', west: 'W' };
  return h('div', { class: 'senses-block' }, h('div', { class: 'senses-label' }, 'Scents'),
    h('table', { class: 'scent-table', id: 'senses-scents' },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, h('span', { class: 'sr-only' }, 'Scent')), ways.map((w) => h('th', { scope: 'col', title: w }, short[w])))),
      h('tbody', {}, scents.map((s) => {
        const best = Math.max(...WAYS.map((w) => s[w]));
        return h('tr', { dataset: { scent: s.kind } }, h('th', { scope: 'row' }, s.label),
          ways.map((w) => h('td', {
            class: `num${w !== 'here' && s[w] === best && best > s.here ? ' top' : ''}`,
            style: `--v:${Math.max(0, Math.min(1, s[w])).toFixed(3)}`,
            title: `scent of ${s.label} ${w === 'here' ? 'here' : `to the ${w}`}: ${s[w]}`,
            dataset: { way: w, value: s[w] },
          }, num(s[w], 2))));
      }))));
}

function bar(name, kind = name) {
  const fill = h('span', { class: 'fill' });
  const value = h('span', { class: 'mono', id: `replay-${name}` }, '–');
  let max = 1;
  return {
    el: h('div', { class: `meter ${kind}`, dataset: { meter: name } },
      h('div', { class: 'meter-label' }, name, value),
      h('div', { class: 'meter-track' }, fill)),
    setMax(m) { max = m > 0 ? m : 1; },
    set(v) {
      value.textContent = num(v, 2);
      fill.style.width = `${Math.max(0, Math.min(1, v / max)) * 100}%`;
      fill.classList.toggle('low', v / max < 0.25);
    },
  };
}

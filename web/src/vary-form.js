// "Vary this job": a form on a job's page that starts a study from the job. The job's
// configuration (without name, seed and runs, which the study sets) is the study's base; the
// variants are partial configurations laid over it, given as JSON; seeds is runs per variant.
import { api } from './api.js';
import { h } from './dom.js';

const EXAMPLE = '{\n  "as-is": {},\n  "bounded": {"world": {"topology": "bounded"}}\n}';

/** The study the form describes, or throws Error naming what is wrong in the form itself. */
export function studyFromForm(job, { name, variants, seeds }) {
  let parsed;
  try {
    parsed = JSON.parse(variants);
  } catch (e) {
    throw new Error(`variants: not JSON (${e.message})`);
  }
  const base = { ...job.config };
  delete base.name; delete base.seed; delete base.runs;
  return { name, seed: job.config.seed, seeds: Number(seeds), runs_per_job: Math.min(100, Number(seeds)), base, variants: parsed };
}

export function varyForm(job) {
  const name = h('input', { id: 'vary-name', value: `${job.name}-vary`, maxlength: 100 });
  const seeds = h('input', { id: 'vary-seeds', type: 'number', min: 1, max: 100000, value: 5 });
  const variants = h('textarea', { id: 'vary-variants', rows: 6, class: 'mono', spellcheck: false }, EXAMPLE);
  const error = h('p', { class: 'field-error', id: 'vary-error', role: 'alert' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'vary-submit' }, 'Start study');
  const form = h('form', { id: 'vary-form', onsubmit: start },
    h('p', { class: 'muted small' }, 'Each variant is a partial configuration laid over this job’s (objects merge, other values replace); each gets its own seeds.'),
    h('label', {}, 'Study name ', name),
    h('label', {}, 'Seeds per variant ', seeds),
    h('label', { class: 'block' }, 'Variants (JSON: name → partial configuration)', variants),
    error, submit);

  async function start(ev) {
    ev.preventDefault();
    error.textContent = '';
    let study;
    try {
      study = studyFromForm(job, { name: name.value, variants: variants.value, seeds: seeds.value });
    } catch (e) {
      error.textContent = e.message;
      return;
    }
    submit.disabled = true;
    try {
      const created = await api.createStudy(study);
      location.hash = `#/studies/${created.id}`;
    } catch (e) {
      error.textContent = e.message;
      error.dataset.field = e.field || '';
    } finally {
      submit.disabled = false;
    }
  }
  return h('details', { class: 'card', id: 'vary' }, h('summary', {}, h('h2', { class: 'inline' }, 'Vary this job…')), form);
}

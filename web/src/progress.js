// What a job's progress truthfully is: how many runs finished of how many, and the generation
// of the slowest run still going (the furthest run's generation says nothing about when the
// job ends). Shared by the jobs list and a job's page.
import { h } from './dom.js';

export const RUN_DONE = ['completed', 'solved', 'cancelled', 'failed'];
export const isRunDone = (r) => RUN_DONE.includes(r.status);
export const isSolved = (r) => r.solved === true || r.solved > 0;

export function maxGenerations(job) {
  return (job.config && job.config.ga && job.config.ga.max_generations) || 2000;
}

/**
 * {finished, total, slowest (null when no run is left), max, text}.
 * slowest: the smallest generation among the runs not finished (queued runs count, at 0).
 */
export function progressOf(job) {
  const runs = Array.isArray(job.runs) ? job.runs : [];
  const max = maxGenerations(job);
  const finished = runs.filter(isRunDone).length;
  const left = runs.filter((r) => !isRunDone(r));
  const slowest = left.length ? Math.min(...left.map((r) => r.generation || 0)) : null;
  let text = `${finished} of ${runs.length} run${runs.length === 1 ? '' : 's'} finished`;
  if (slowest !== null && left.length) text += ` · slowest at generation ${slowest} of ${max}`;
  return { finished, total: runs.length, slowest, max, text };
}

/**
 * Whether POST .../extend would take the job on (docs/api.md, the daemon's job_lifecycle): a
 * completed or cancelled job with a run that was cancelled or stopped at its limit unsolved (or
 * solved, when solved runs go on: stop_when_solved "never"); a lockstep job ("job") only when
 * every run did.
 */
export function extendable(job) {
  if (!job || !['completed', 'cancelled'].includes(job.status)) return false;
  const runs = Array.isArray(job.runs) ? job.runs : [];
  const mode = job.config && job.config.stop_when_solved;
  const goesOn = (r) => r.status === 'cancelled'
    || (r.status === 'completed' && (r.generation || 0) >= maxGenerations(job) && !(isSolved(r) && mode !== 'never'));
  const going = runs.filter(goesOn).length;
  return going > 0 && (mode !== 'job' || going === runs.length);
}

/**
 * The display status of a job: the daemon's, except a running job none of whose runs is
 * running (they went back to the queue: the daemon is restarting, or waits for a worker),
 * which shows "waiting".
 */
export function displayStatus(job) {
  const runs = Array.isArray(job.runs) ? job.runs : [];
  if (job.status === 'running' && runs.length && !runs.some((r) => r.status === 'running') && runs.some((r) => r.status === 'queued')) return 'waiting';
  return job.status;
}

/** A run's state in words: solved, or its status. */
export function runState(r) {
  if (isSolved(r) && r.status !== 'running') return 'solved';
  return r.status || 'unknown';
}

/** One mini bar per run (its generation against max_generations, full when solved) and the text. */
export function progressBars(job) {
  const runs = Array.isArray(job.runs) ? job.runs : [];
  if (!runs.length) return h('span', { class: 'muted' }, job.status === 'queued' && job.queue_position != null ? `queued, position ${job.queue_position}` : '–');
  const p = progressOf(job);
  const says = runs.map((r) => `run ${r.run}: ${runState(r)}, generation ${r.generation || 0} of ${p.max}`).join('\n');
  return h('div', { class: 'progress', dataset: { finished: p.finished, total: p.total, slowest: p.slowest ?? '' } },
    h('div', { class: 'runbars', title: says, role: 'img', 'aria-label': says.replace(/\n/g, '; ') },
      runs.map((r) => {
        const frac = Math.min(1, (r.generation || 0) / p.max);
        const solved = isSolved(r);
        // Told apart by colour and pattern: solved (green, full), completed at its limit (grey,
        // full), cancelled (amber, hatched, as far as it got), failed (red, as far as it got).
        const cut = r.status === 'cancelled' || r.status === 'failed';
        return h('span', { class: `runbar${solved ? ' solved' : ''}${isRunDone(r) ? ' done' : ''} r-${r.status || 'unknown'}`, dataset: { state: runState(r) } },
          h('span', { style: `width:${(solved || (isRunDone(r) && !cut) ? 1 : frac) * 100}%` }));
      })),
    h('small', { class: 'progress-text' }, p.text));
}

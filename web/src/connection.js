// Whether the daemon answers. Any request that fails at the network level marks it unreachable;
// from then on /livez is tried every two seconds until it answers, and every request that gets
// an answer marks it reachable again. The banner in index.html says so, in a neutral colour
// (it is not an error of the user's and not "live").
const RETRY_MS = 2000;
let down = false;
let timer = null;
const listeners = new Set();

export const isDown = () => down;

/** fn(down) on every change; returns the unsubscribe function. */
export function onConnection(fn) {
  listeners.add(fn);
  return () => listeners.delete(fn);
}

function set(value) {
  if (value === down) return;
  down = value;
  const banner = document.getElementById('daemon-banner');
  if (banner) banner.hidden = !down;
  document.documentElement.classList.toggle('daemon-down', down);
  for (const fn of listeners) fn(down);
  if (down) retry();
}

export function markUp() { set(false); }
export function markDown() { set(true); }

function retry() {
  clearTimeout(timer);
  timer = setTimeout(async () => {
    if (!down) return;
    try {
      const res = await fetch('/livez', { cache: 'no-store' });
      if (res.ok) { set(false); return; }
    } catch { /* still down */ }
    retry();
  }, RETRY_MS);
}

/** Asks /livez once now (an event stream error may mean the daemon went away). */
export async function check() {
  try {
    const res = await fetch('/livez', { cache: 'no-store' });
    if (res.ok) set(false);
    else set(true);
  } catch {
    set(true);
  }
}

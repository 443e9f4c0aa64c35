// The daemon's HTTP/JSON API (docs: issue 5), with the session's token.
//
// Every call goes through request(): on a 401 it asks the user for the token once (one dialog,
// however many requests failed at the same time), keeps it in sessionStorage and retries.
// EventSource cannot send headers, so eventsUrl() passes the token as ?token=.

import { markDown, markUp } from './connection.js';
import { parseSse } from './sse.js';

const BASE = '/api/v1';
const TOKEN_KEY = 'ala.token';

/**
 * An error answer from the API: RFC 9457 problem details (application/problem+json)
 * {"type", "title", "status", "detail", "code", "field"}; `code` and `field` are the API's
 * extension members.
 */
export class ApiError extends Error {
  constructor(status, body) {
    const e = body && typeof body === 'object' ? body : {};
    super(e.detail || e.title || `HTTP ${status}`);
    this.status = status;
    this.code = e.code || 'http_' + status;
    this.field = e.field || null;
  }
}

export function token() {
  try {
    return sessionStorage.getItem(TOKEN_KEY) || '';
  } catch {
    return '';
  }
}

function setToken(t) {
  try {
    if (t) sessionStorage.setItem(TOKEN_KEY, t);
    else sessionStorage.removeItem(TOKEN_KEY);
  } catch {
    /* storage disabled: the token lives as long as the page */
  }
  memoryToken = t;
}
let memoryToken = '';
const currentToken = () => token() || memoryToken;

let pendingAsk = null;
/** Shows the token dialog; resolves with the entered token. Shared by concurrent callers. */
function askToken() {
  if (pendingAsk) return pendingAsk;
  pendingAsk = new Promise((resolve) => {
    const dialog = document.getElementById('token-dialog');
    const input = document.getElementById('token-input');
    const form = document.getElementById('token-form');
    input.value = '';
    const done = (ev) => {
      ev.preventDefault();
      const t = input.value.trim();
      if (!t) return;
      form.removeEventListener('submit', done);
      dialog.close();
      setToken(t);
      pendingAsk = null;
      resolve(t);
    };
    form.addEventListener('submit', done);
    dialog.showModal();
    input.focus();
  });
  return pendingAsk;
}

async function parse(res) {
  const text = await res.text();
  if (!text) return null;
  try {
    return JSON.parse(text);
  } catch {
    return { raw: text };
  }
}

/** fetch() with the token; resolves with the parsed JSON body, rejects with ApiError. */
export async function request(method, path, body, { raw = false, headers: extra = {} } = {}) {
  for (let attempt = 0; attempt < 3; attempt++) {
    const headers = { Accept: raw ? '*/*' : 'application/json', ...extra };
    const t = currentToken();
    if (t) headers.Authorization = 'Bearer ' + t;
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    let res;
    try {
      res = await fetch(BASE + path, {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
      });
    } catch {
      // No answer at all (the daemon is down or restarting): the banner says so and retries.
      markDown();
      throw new ApiError(0, { code: 'unreachable', detail: 'the daemon does not answer' });
    }
    markUp();
    if (res.status === 401) {
      // A stored token that the daemon refuses is dropped; ask (once) for a new one.
      if (t) setToken('');
      await askToken();
      continue;
    }
    if (raw && res.ok) return res;
    const data = await parse(res);
    if (!res.ok) throw new ApiError(res.status, data);
    return data;
  }
  throw new ApiError(401, { code: 'unauthorized', detail: 'token refused' });
}

export const api = {
  defaults: () => request('GET', '/defaults'),
  jobs: (query = '') => request('GET', '/jobs' + query),
  job: (id) => request('GET', `/jobs/${id}`),
  createJob: (config, key) => request('POST', '/jobs', config, key ? { headers: { 'Idempotency-Key': key } } : {}),
  cancel: (id) => request('POST', `/jobs/${id}/cancel`),
  remove: (id) => request('DELETE', `/jobs/${id}`),
  stats: (id, query = '') => request('GET', `/jobs/${id}/stats${query}`),
  best: (id) => request('GET', `/jobs/${id}/best`),
  runBest: (id, run) => request('GET', `/jobs/${id}/runs/${run}/best`),
  bestLife: (id) => request('GET', `/jobs/${id}/best/life`),
  studies: (query = '') => request('GET', '/studies' + query),
  study: (id, query = '') => request('GET', `/studies/${id}${query}`),
  createStudy: (study) => request('POST', '/studies', study),
  cancelStudy: (id) => request('POST', `/studies/${id}/cancel`),
  removeStudy: (id) => request('DELETE', `/studies/${id}`),
  evaluate: (genome, config) => request('POST', '/evaluate', config ? { genome, config } : { genome }),
};

/**
 * A finished job's whole event stream in one answer: the daemon replays the history, sends
 * `end` and closes. Resolves with [{id, event, data}]; rejects (ApiError) if it cannot. Only
 * for finished jobs: a running job's stream never ends.
 */
export async function jobHistory(id) {
  const res = await request('GET', `/jobs/${id}/events`, undefined, { raw: true, headers: { Accept: 'text/event-stream' } });
  return parseSse(await res.text());
}

/** The events URL for EventSource, the token in the query (EventSource sends no headers). */
export function eventsUrl(id) {
  const t = currentToken();
  return `${BASE}/jobs/${id}/events` + (t ? `?token=${encodeURIComponent(t)}` : '');
}

// The daemon's HTTP/JSON API (docs/api.md, docs/openapi.yaml), with the session's token.
//
// The calls name their route as docs/openapi.yaml does ('/api/v1/jobs/{id}') through call() and
// callRaw(), whose types come from the spec (api-types.d.ts over the types openapi-typescript
// generates): `npm run typecheck` (CTest's web_api_types) fails when a call uses a path, method,
// parameter, header or body field the spec lacks, or reads an answer's field it does not
// describe. Every call goes through request(): on a 401 it asks the user for the token once
// (one dialog, however many requests failed at the same time), keeps it in sessionStorage and
// retries. EventSource cannot send headers, so eventsUrl() passes the token as ?token=.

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
  /**
   * @param {number} status
   * @param {unknown} body the answer's parsed body (a problem details object, or anything)
   */
  constructor(status, body) {
    /** @type {Partial<import('./api-types').Schemas['Error']>} */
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

/** @type {Promise<string> | null} */
let pendingAsk = null;
/** Shows the token dialog; resolves with the entered token. Shared by concurrent callers. */
function askToken() {
  if (pendingAsk) return pendingAsk;
  pendingAsk = new Promise((resolve) => {
    const dialog = /** @type {HTMLDialogElement} */ (document.getElementById('token-dialog'));
    const input = /** @type {HTMLInputElement} */ (document.getElementById('token-input'));
    const form = /** @type {HTMLFormElement} */ (document.getElementById('token-form'));
    input.value = '';
    /** @param {Event} ev */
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

/** @param {Response} res */
async function parse(res) {
  const text = await res.text();
  if (!text) return null;
  try {
    return JSON.parse(text);
  } catch {
    return { raw: text };
  }
}

/**
 * fetch() with the token; resolves with the parsed JSON body (or, with `raw`, the Response),
 * rejects with ApiError. `path` is below /api/v1 and not checked against the spec: use call().
 * @param {string} method
 * @param {string} path
 * @param {unknown} [body]
 * @param {{raw?: boolean, headers?: Record<string, string>}} [options]
 * @returns {Promise<any>}
 */
export async function request(method, path, body, { raw = false, headers: extra = {} } = {}) {
  for (let attempt = 0; attempt < 3; attempt++) {
    /** @type {Record<string, string>} */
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

/**
 * The route `path` of docs/openapi.yaml with its {parameters} filled in and its query, below
 * /api/v1 (request()'s paths). Query members that are undefined or null are left out.
 * @param {string} path
 * @param {Record<string, unknown>} [params]
 * @param {Record<string, unknown>} [query]
 */
export function routeUrl(path, params = {}, query = {}) {
  if (!path.startsWith(BASE + '/')) throw new Error(`not an API route: ${path}`);
  const filled = path.slice(BASE.length).replace(/\{(\w+)\}/g, (_, name) => {
    if (params[name] === undefined || params[name] === null) throw new Error(`${path}: ${name} is missing`);
    return encodeURIComponent(String(params[name]));
  });
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(query)) if (v !== undefined && v !== null) q.set(k, String(v));
  const text = q.toString();
  return text ? `${filled}?${text}` : filled;
}

/**
 * @param {string} method
 * @param {string} path
 * @param {{params?: Record<string, unknown>, query?: Record<string, unknown>, headers?: Record<string, string>, body?: unknown, raw?: boolean, accept?: string}} [options]
 */
function send(method, path, options = {}) {
  const headers = { ...(options.headers || {}) };
  if (options.accept) headers.Accept = options.accept;
  return request(method.toUpperCase(), routeUrl(path, options.params, options.query), options.body,
    { raw: Boolean(options.raw), headers });
}

/**
 * One call of a route of docs/openapi.yaml, by its path there ('/api/v1/jobs/{id}') and method
 * ('get'); `params`, `query`, `headers` and `body` as the spec has them for that operation.
 * Resolves with the answer's JSON as the spec describes it (null for a 204).
 * @type {<P extends import('./api-types').ApiPath, M extends import('./api-types').MethodOf<P>>(method: M, path: P, options: import('./api-types').CallOptions<P, M> & {raw?: false}) => Promise<import('./api-types').Ok<P, M>>}
 */
export const call = (method, path, options) => send(method, path, /** @type {any} */ (options));

/**
 * The same for an answer that is not JSON (CSV, an event stream): resolves with the Response.
 * @type {<P extends import('./api-types').ApiPath, M extends import('./api-types').MethodOf<P>>(method: M, path: P, options: import('./api-types').CallOptions<P, M>) => Promise<Response>}
 */
export const callRaw = (method, path, options) => send(method, path, { .../** @type {any} */ (options), raw: true });

/**
 * @typedef {import('./api-types').Schemas} Schemas
 * @typedef {number | string} Id
 * @typedef {import('./api-types').Query<'/api/v1/jobs', 'get'>} JobsQuery
 * @typedef {import('./api-types').Query<'/api/v1/jobs/{id}/stats', 'get'>} StatsQuery
 * @typedef {import('./api-types').Query<'/api/v1/jobs/{id}/best/life', 'get'>} LifeQuery
 * @typedef {import('./api-types').Query<'/api/v1/jobs/{id}/ceiling', 'get'>} CeilingQuery
 * @typedef {import('./api-types').Query<'/api/v1/studies', 'get'>} StudiesQuery
 * @typedef {import('./api-types').Query<'/api/v1/studies/{id}', 'get'>} StudyQuery
 */

// Ids come from the page's URL as text; the spec's are integers.
/** @param {Id} id */
const n = (id) => Number(id);

export const api = {
  defaults: () => call('get', '/api/v1/defaults', {}),
  /** @param {JobsQuery} [query] */
  jobs: (query = {}) => call('get', '/api/v1/jobs', { query }),
  /** @param {Id} id */
  job: (id) => call('get', '/api/v1/jobs/{id}', { params: { id: n(id) } }),
  /**
   * @param {Schemas['JobConfigInput']} config
   * @param {string} [key] an Idempotency-Key
   */
  createJob: (config, key) => call('post', '/api/v1/jobs', { body: config, headers: key ? { 'Idempotency-Key': key } : {} }),
  /** @param {Id} id */
  cancel: (id) => call('post', '/api/v1/jobs/{id}/cancel', { params: { id: n(id) } }),
  /** @param {Id} id */
  remove: (id) => call('delete', '/api/v1/jobs/{id}', { params: { id: n(id) } }),
  /** @param {Id} id @param {number} maxGenerations above the job's own */
  extend: (id, maxGenerations) => call('post', '/api/v1/jobs/{id}/extend', { params: { id: n(id) }, body: { max_generations: maxGenerations } }),
  /** @param {Id} id @param {StatsQuery} [query] */
  stats: (id, query = {}) => call('get', '/api/v1/jobs/{id}/stats', { params: { id: n(id) }, query }),
  /** @param {Id} id */
  best: (id) => call('get', '/api/v1/jobs/{id}/best', { params: { id: n(id) } }),
  /** @param {Id} id @param {number} run */
  runBest: (id, run) => call('get', '/api/v1/jobs/{id}/runs/{run}/best', { params: { id: n(id), run } }),
  /** @param {Id} id @param {LifeQuery} [query] a world of the job (training, or test) */
  bestLife: (id, query = {}) => call('get', '/api/v1/jobs/{id}/best/life', { params: { id: n(id) }, query }),
  /** @param {Id} id @param {CeilingQuery} [query] the job's test worlds (default) or training worlds */
  ceiling: (id, query = {}) => call('get', '/api/v1/jobs/{id}/ceiling', { params: { id: n(id) }, query }),
  /** @param {StudiesQuery} [query] */
  studies: (query = {}) => call('get', '/api/v1/studies', { query }),
  /** @param {Id} id @param {StudyQuery} [query] */
  study: (id, query = {}) => call('get', '/api/v1/studies/{id}', { params: { id: n(id) }, query }),
  /**
   * A study's result as CSV: one row per arm, per pair of arms, or per run.
   * @param {Id} id
   * @param {'result' | 'comparisons' | 'runs'} which
   */
  studyCsv: async (id, which) => {
    const params = { params: { id: n(id) } };
    const res = which === 'runs' ? await callRaw('get', '/api/v1/studies/{id}/runs.csv', params)
      : which === 'comparisons' ? await callRaw('get', '/api/v1/studies/{id}/comparisons.csv', params)
        : await callRaw('get', '/api/v1/studies/{id}/result.csv', params);
    return res.text();
  },
  /** @param {Schemas['StudyInput']} study */
  createStudy: (study) => call('post', '/api/v1/studies', { body: study }),
  /** @param {Id} id */
  cancelStudy: (id) => call('post', '/api/v1/studies/{id}/cancel', { params: { id: n(id) } }),
  /** @param {Id} id */
  removeStudy: (id) => call('delete', '/api/v1/studies/{id}', { params: { id: n(id) } }),
  /**
   * @param {Schemas['GenomeFile']} genome
   * @param {Schemas['JobConfigInput']} [config]
   * @param {Schemas['WorldListInput']} [worlds] lived in instead of the configuration's worlds
   */
  evaluate: (genome, config, worlds) => call('post', '/api/v1/evaluate', { body: { genome, ...(config ? { config } : {}), ...(worlds ? { worlds } : {}) } }),
};

/**
 * A finished job's whole event stream in one answer: the daemon replays the history, sends
 * `end` and closes. Resolves with [{id, event, data}]; rejects (ApiError) if it cannot. Only
 * for finished jobs: a running job's stream never ends.
 * @param {Id} id
 */
export async function jobHistory(id) {
  const res = await callRaw('get', '/api/v1/jobs/{id}/events', { params: { id: n(id) }, accept: 'text/event-stream' });
  return parseSse(await res.text());
}

/**
 * The events URL for EventSource, the token in the query (EventSource sends no headers).
 * `after`: the id of the last event already read (?last_event_id=; EventSource's own
 * Last-Event-ID on a reconnection takes its place).
 * @param {Id} id
 * @param {string | number | null} [after]
 */
export function eventsUrl(id, after = null) {
  const t = currentToken();
  const query = [];
  if (t) query.push(`token=${encodeURIComponent(t)}`);
  if (after !== null && after !== undefined) query.push(`last_event_id=${encodeURIComponent(after)}`);
  return `${BASE}/jobs/${id}/events` + (query.length ? `?${query.join('&')}` : '');
}

// node --test: the SSE parser (web/src/sse.js) on the daemon's stream format (docs/api.md).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseSse } from '../src/sse.js';

test('events, ids, comments, retry, and a cut-off last event', () => {
  const text = 'retry: 2000\n\nid: 41\nevent: generation\ndata: {"run":0,"generation":1}\n\n: keepalive\n\n'
    + 'id: 42\r\nevent: status\r\ndata: {"job":7}\r\n\r\nid: 57\nevent: end\ndata: {"status":"completed"}\n\nid: 58\nevent: generation\ndata: {"cut';
  assert.deepEqual(parseSse(text), [
    { id: '41', event: 'generation', data: '{"run":0,"generation":1}' },
    { id: '42', event: 'status', data: '{"job":7}' },
    { id: '57', event: 'end', data: '{"status":"completed"}' },
  ]);
});

test('multi-line data and an event without a name', () => {
  assert.deepEqual(parseSse('data: a\ndata: b\n\ndata:c\n\n'), [
    { id: null, event: 'message', data: 'a\nb' },
    { id: null, event: 'message', data: 'c' },
  ]);
});

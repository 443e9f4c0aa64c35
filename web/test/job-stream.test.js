// node --test: the event stream's state machine (web/src/job-stream.js) on a fake EventSource
// that replays what the daemon sends: a job's events, an `end`, the daemon closing the stream
// after it (EventSource then reconnects by itself), and an extension's events after the end.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { followJob } from '../src/job-stream.js';

class FakeEventSource {
  static CONNECTING = 0;
  static OPEN = 1;
  static CLOSED = 2;
  constructor(url) {
    this.url = url;
    this.readyState = FakeEventSource.CONNECTING;
    this.listeners = {};
    FakeEventSource.last = this;
  }
  addEventListener(kind, fn) { (this.listeners[kind] ||= []).push(fn); }
  close() { this.readyState = FakeEventSource.CLOSED; }
  emit(kind, data = '{}') { for (const fn of this.listeners[kind] || []) fn({ data }); }
  // The daemon closed the connection: EventSource reports an error and reconnects (CONNECTING),
  // or, after an HTTP error, gives up (CLOSED).
  drop(givesUp = false) {
    this.readyState = givesUp ? FakeEventSource.CLOSED : FakeEventSource.CONNECTING;
    this.emit('error');
  }
}
globalThis.EventSource = FakeEventSource;

function follow(options = {}) {
  const seen = [];
  const handle = followJob(7, {
    ...options,
    onOpen: () => seen.push('open'),
    onRecord: (r) => seen.push(`gen ${r.generation}`),
    onStatus: () => seen.push('status'),
    onEnd: () => seen.push('end'),
    onResume: () => seen.push('resume'),
    onError: (closed) => seen.push(closed ? 'error closed' : 'error retrying'),
  });
  return { seen, source: FakeEventSource.last, handle };
}

test('the stream is over when the daemon closes it after its end', () => {
  const { seen, source } = follow();
  assert.equal(source.url, '/api/v1/jobs/7/events');
  source.emit('open');
  source.emit('generation', '{"run":0,"generation":1}');
  source.emit('end');
  assert.notEqual(source.readyState, FakeEventSource.CLOSED, 'an end in the middle of the log is not the last');
  source.drop();
  assert.equal(source.readyState, FakeEventSource.CLOSED);
  assert.deepEqual(seen, ['open', 'gen 1', 'end']);
});

test('an extended job: the events after an end resume it, and the stream goes on to the last end', () => {
  const { seen, source } = follow();
  source.emit('generation', '{"run":0,"generation":1}');
  source.emit('end');
  source.emit('status');
  source.emit('generation', '{"run":0,"generation":2}');
  source.emit('end');
  source.drop();
  assert.equal(source.readyState, FakeEventSource.CLOSED);
  assert.deepEqual(seen, ['gen 1', 'end', 'resume', 'status', 'gen 2', 'end']);
});

test('pastEnd: after the end EventSource reconnects and waits; an extension resumes the job', () => {
  const { seen, source } = follow({ pastEnd: true, after: 57 });
  assert.equal(source.url, '/api/v1/jobs/7/events?last_event_id=57');
  source.emit('end');
  source.drop();
  assert.equal(source.readyState, FakeEventSource.CONNECTING, 'closed after the end');
  source.emit('open');
  source.emit('status');
  source.emit('status');
  source.emit('generation', '{"run":0,"generation":41}');
  assert.deepEqual(seen, ['end', 'open', 'resume', 'status', 'status', 'gen 41']);
});

test('errors while live are the view\'s: retrying, or given up', () => {
  const { seen, source } = follow({ pastEnd: true });
  source.drop();
  source.emit('end');
  source.drop(true); // after an end, an HTTP error (the job deleted) is still told
  assert.deepEqual(seen, ['error retrying', 'end', 'error closed']);
});

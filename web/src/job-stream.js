// A job's event stream (GET /api/v1/jobs/{id}/events) as every view that follows a job reads it:
// job-view.js (one job, live) and compare-view.js (several jobs' histories). One state machine:
// open; `generation` records (each parsed once; a malformed one is skipped); `status` events;
// `end`, after which the stream is closed; and errors, told apart as EventSource tells them:
// while it retries by itself (with Last-Event-ID) the stream is still live, but after an HTTP
// error it has closed for good and the view must fall back (poll, or GET .../stats).
import { eventsUrl } from './api.js';

/**
 * Follows job `jobId` until `end` or close(). Every handler is optional:
 * onOpen(), onRecord(record), onStatus(), onEnd(), onError(closed) (closed: EventSource gave up).
 * Returns { close() }.
 */
export function followJob(jobId, { onOpen, onRecord, onStatus, onEnd, onError } = {}) {
  const source = new EventSource(eventsUrl(jobId));
  source.addEventListener('open', () => { if (onOpen) onOpen(); });
  source.addEventListener('generation', (ev) => {
    try { if (onRecord) onRecord(JSON.parse(ev.data)); } catch { /* a malformed record is skipped */ }
  });
  source.addEventListener('status', () => { if (onStatus) onStatus(); });
  source.addEventListener('end', () => {
    source.close();
    if (onEnd) onEnd();
  });
  source.addEventListener('error', () => {
    if (onError) onError(source.readyState === EventSource.CLOSED);
  });
  return { close: () => source.close() };
}

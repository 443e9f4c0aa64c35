// A job's event stream (GET /api/v1/jobs/{id}/events) as every view that follows a job reads it:
// job-view.js (one job, live) and compare-view.js (several jobs' histories). One state machine:
// open; `generation` records (each parsed once; a malformed one is skipped); `status` events;
// `end`; and errors, told apart as EventSource tells them: while it retries by itself (with
// Last-Event-ID) the stream is still live, but after an HTTP error it has closed for good and
// the view must fall back (poll, or GET .../stats).
//
// An `end` is not always the last event: a job extended after it ended (POST .../extend) goes on
// in its log, so a stream may hold an `end`, then the extension's `status` events and further
// generations, then another `end`. The daemon closes the stream after an `end` that is the last
// event. So the stream is over only when the connection closes after an `end`: then it is
// closed here, unless `pastEnd` is set, where EventSource's own reconnection (with the `end`'s
// id as Last-Event-ID) waits for the job to be extended; the first event after an `end` calls
// onResume().
import { eventsUrl } from './api.js';

/**
 * Follows job `jobId` until the stream closes after its `end` (or close(); with `pastEnd`, on
 * past every `end`, for as long as the view is open). Every handler is optional: onOpen(),
 * onRecord(record), onStatus(), onEnd(), onResume() (an event after an `end`: the job was
 * extended), onError(closed) (closed: EventSource gave up). `after`: the id of the last event
 * already read (the stream starts after it). Returns { close() }.
 */
export function followJob(jobId, { after = null, pastEnd = false, onOpen, onRecord, onStatus, onEnd, onResume, onError } = {}) {
  const source = new EventSource(eventsUrl(jobId, after));
  let afterEnd = false;
  const resume = () => {
    if (!afterEnd) return;
    afterEnd = false;
    if (onResume) onResume();
  };
  source.addEventListener('open', () => { if (onOpen) onOpen(); });
  source.addEventListener('generation', (ev) => {
    resume();
    try { if (onRecord) onRecord(JSON.parse(ev.data)); } catch { /* a malformed record is skipped */ }
  });
  source.addEventListener('status', () => {
    resume();
    if (onStatus) onStatus();
  });
  source.addEventListener('end', () => {
    afterEnd = true;
    if (onEnd) onEnd();
  });
  source.addEventListener('error', () => {
    const closed = source.readyState === EventSource.CLOSED;
    // The daemon closed the stream after its last `end`: over, or (pastEnd) waiting past it.
    if (afterEnd && !closed) {
      if (!pastEnd) source.close();
      return;
    }
    if (onError) onError(closed);
  });
  return { close: () => source.close() };
}

// Server-Sent Events text (the daemon's /events answer, read whole with fetch) into events.
// A finished job's stream is its history and then `end`, after which the daemon closes it, so
// one fetch reads it all; parsing it here in one go is several times faster than letting
// EventSource dispatch twenty thousand events one by one. Pure; tested in web/test/sse.test.js.

/** [{id, event, data}] of every complete event in `text` (comments and retry lines skipped). */
export function parseSse(text) {
  const out = [];
  let id = null;
  let event = 'message';
  let data = [];
  const lines = text.split(/\r\n|\r|\n/);
  for (const line of lines) {
    if (line === '') {
      if (data.length) out.push({ id, event, data: data.join('\n') });
      event = 'message';
      data = [];
      continue;
    }
    if (line.startsWith(':')) continue;
    const colon = line.indexOf(':');
    const field = colon < 0 ? line : line.slice(0, colon);
    let value = colon < 0 ? '' : line.slice(colon + 1);
    if (value.startsWith(' ')) value = value.slice(1);
    if (field === 'data') data.push(value);
    else if (field === 'event') event = value;
    else if (field === 'id') id = value;
  }
  // An event without its closing blank line was cut off: it is not counted.
  return out;
}

"""Server-Sent Events: the parser of one stream (the WHATWG rules alad's stream uses)."""


class SseParser:
    """Turns the lines of a text/event-stream into (id, event, data) triples.

    Feed it one line at a time (with or without its line ending); `feed` returns a finished
    event when a blank line ends one, else None. Comments (`: keepalive`) are skipped; `retry:`
    sets `retry_ms`. An event without `data` is dropped, as EventSource drops it. `last_id` is
    the `id:` of the last event completed (by its blank line), which a reconnection sends as
    Last-Event-ID; discard() forgets an event cut off before its end.
    """

    def __init__(self):
        self.last_id = None
        self.retry_ms = None
        self.discard()

    def discard(self):
        self._id = self.last_id
        self._event = ""
        self._data = []

    def feed(self, line):
        line = line.rstrip("\r\n")
        if line == "":
            return self._dispatch()
        if line.startswith(":"):
            return None
        name, colon, value = line.partition(":")
        if colon and value.startswith(" "):
            value = value[1:]
        if name == "event":
            self._event = value
        elif name == "data":
            self._data.append(value)
        elif name == "id" and "\0" not in value:
            self._id = value
        elif name == "retry" and value.isdigit():
            self.retry_ms = int(value)
        return None

    def _dispatch(self):
        event, data = self._event or "message", self._data
        self.last_id = self._id
        self.discard()
        if not data:
            return None
        return self.last_id, event, "\n".join(data)

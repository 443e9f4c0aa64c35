"""ApiError: an error answer of the daemon, carrying its RFC 9457 problem details."""

import json


class ApiError(Exception):
    """The daemon answered with an error status.

    Carries the problem details (schema Error of docs/openapi.yaml): `status` (the HTTP
    status), `code` (stable: `invalid_config`, `not_found`, ...), `title`, `detail` and `field`
    (the dotted path, query parameter or header to blame, or None), `type` (the problem's URI),
    `problem` (the whole object as received) and `headers` (the response's, names in lower
    case: `retry-after`).
    An answer that is not problem details (a proxy's page) has code None and its text as detail.
    """

    FIELDS = ("type", "title", "status", "detail", "code", "field")  # the Error schema's

    def __init__(self, status, problem=None, headers=None, text=""):
        problem = problem if isinstance(problem, dict) else {}
        self.status = status
        self.problem = problem
        # Header names in lower case (HTTP's are case-insensitive).
        self.headers = {k.lower(): v for k, v in dict(headers or {}).items()}
        self.type = problem.get("type")
        self.title = problem.get("title")
        self.detail = problem.get("detail", text)
        self.code = problem.get("code")
        self.field = problem.get("field")
        super().__init__(self._message())

    def _message(self):
        head = "%d %s" % (self.status, self.code or self.title or "error")
        where = " (field %s)" % self.field if self.field else ""
        return "%s: %s%s" % (head, self.detail, where) if self.detail else head + where

    @property
    def retry_after(self):
        """Seconds to wait before trying again (503s say so), or None."""
        value = self.headers.get("retry-after")
        return int(value) if value and value.isdigit() else None

    @classmethod
    def from_response(cls, status, headers, body):
        text = body.decode("utf-8", "replace") if isinstance(body, bytes) else str(body)
        try:
            problem = json.loads(text)
        except ValueError:
            problem = None
        return cls(status, problem, headers, text.strip())

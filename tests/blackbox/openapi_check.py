"""Checks HTTP responses of the daemon against docs/openapi.yaml.

The black-box suite calls check() for every response it receives: the status must be one the
spec lists for that route and method, the headers it marks required must be there (and match
their schema), the content type must be one it lists for that status, and a JSON body must
validate against that response's schema (JSON Schema 2020-12, as OpenAPI 3.1 uses). Event-stream
payloads go through check_event(). A mismatch raises AssertionError naming the route, the status
and what was wrong, so the test that received the response fails.

Rules the spec states in prose (docs/openapi.yaml, info.description) are applied here too:
- a method that a path does not list must be answered 405 with an Allow header naming exactly the
  methods the spec lists for it (or 401, a token being required first);
- a path that matches no route falls to `/{file}` (the dashboard's files), which holds slashes;
- HEAD is checked as GET, without a body.

Needs PyYAML and jsonschema >= 4 (Debian 12: python3-yaml, python3-jsonschema 4.10).
Not thread-safe (the suite is single-threaded).
"""

import atexit
import json
import os
import re
import sys

import jsonschema
import yaml

SPEC_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                         "openapi.yaml")
FALLBACK = "/{file}"
METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")


def _escape(token):
    return token.replace("~", "~0").replace("/", "~1")


JSON_TYPES = ("application/json", "application/problem+json")  # bodies parsed and validated


def _essence(content_type):
    return content_type.split(";")[0].strip().lower()


class OpenApiChecker:
    def __init__(self, spec_path=SPEC_PATH):
        with open(spec_path) as f:
            self.spec = yaml.safe_load(f)
        if not str(self.spec.get("openapi", "")).startswith("3.1"):
            raise ValueError("%s: not an OpenAPI 3.1 document" % spec_path)
        self._validators = {}
        self._routes = []  # (regex, template), literal-heavy templates first
        for template in self.spec["paths"]:
            if template == FALLBACK:
                continue
            pattern = "".join("[^/]+" if part.startswith("{") else re.escape(part)
                              for part in re.split(r"(\{[^}]+\})", template))
            self._routes.append((re.compile("^" + pattern + "$"), template))
        # "/api/v1/jobs/{id}/best/life" must win over nothing else, but literal segments should
        # win over placeholders where two templates could match one path.
        self._routes.sort(key=lambda r: r[1].count("{"))
        self.checked = 0
        self.seen = set()  # (METHOD, template, status)

    # -- resolution -------------------------------------------------------------------------

    def _resolve(self, node, pointer):
        """Follows a $ref of a Response, Parameter or Header object: (object, its pointer)."""
        seen = 0
        while isinstance(node, dict) and "$ref" in node:
            ref = node["$ref"]
            if not ref.startswith("#/"):
                raise ValueError("only local $refs are supported: " + ref)
            pointer = ref[1:]
            node = self.spec
            for part in ref[2:].split("/"):
                node = node[part.replace("~1", "/").replace("~0", "~")]
            seen += 1
            if seen > 20:
                raise ValueError("$ref loop at " + ref)
        return node, pointer

    def _validator(self, pointer):
        v = self._validators.get(pointer)
        if v is None:
            # The whole document is the root, so that the spec's "#/components/..." references
            # resolve; the $ref picks the schema to apply (other root keys are not keywords).
            root = dict(self.spec)
            root["$ref"] = "#" + pointer
            v = jsonschema.Draft202012Validator(root)
            self._validators[pointer] = v
        return v

    def _validate(self, value, pointer, where):
        errors = sorted(self._validator(pointer).iter_errors(value), key=lambda e: list(e.path))
        if errors:
            e = errors[0]
            at = "/".join(str(p) for p in e.absolute_path) or "(the body)"
            raise AssertionError("%s: does not match docs/openapi.yaml at %s: %s: %s%s" % (
                where, pointer, at, e.message[:300],
                " (and %d more)" % (len(errors) - 1) if len(errors) > 1 else ""))

    def route(self, path):
        """The spec's path template for a request path (query string removed)."""
        path = path.split("?", 1)[0]
        for regex, template in self._routes:
            if regex.match(path):
                return template
        return FALLBACK

    # -- checks -----------------------------------------------------------------------------

    def check(self, method, path, status, headers, body=b"", streamed=False):
        """Checks one response. `headers` is a list of (name, value) or a dict; `body` the raw
        bytes (ignored when `streamed`: an event stream is checked event by event)."""
        method = method.upper()
        template = self.route(path)
        item = self.spec["paths"][template]
        where = "%s %s -> %d (route %s)" % (method, path[:80], status, template)
        headers = list(headers.items()) if isinstance(headers, dict) else list(headers)
        lower = {}
        for k, v in headers:
            lower.setdefault(k.lower(), v)
        documented = [m for m in METHODS if m in item]
        op_method = "get" if method == "HEAD" and "head" not in item else method.lower()
        op = item.get(op_method)
        allowed = None
        if op is None:
            if template == FALLBACK:
                # No route and not a GET: the daemon answers it as an unknown path.
                op, allowed = item["get"], {"401", "404"}
            else:
                op, allowed = item.get("get") or item[documented[0]], {"401", "405"}
                if status == 405:
                    allow = lower.get("allow")
                    if allow is None:
                        raise AssertionError(where + ": a 405 needs an Allow header")
                    listed = {m.strip().lower() for m in allow.split(",")} - {"head"}
                    if listed != set(documented):
                        raise AssertionError("%s: Allow says %s, the spec lists %s" % (
                            where, allow, ", ".join(m.upper() for m in documented)))
                    self._check_error_body(where, lower, body)
                    self._validate(json.loads(body), self.declared(405), where)
                    self._count(method, template, status)
                    return
        if status == 204 and ("content-length" in lower or "transfer-encoding" in lower):
            # RFC 9110, sections 8.6 and 6.4.1: a server MUST NOT send either in a 204.
            raise AssertionError("%s: a 204 must carry neither Content-Length nor "
                                 "Transfer-Encoding (RFC 9110)" % where)
        responses = op["responses"]
        key = str(status)
        if key not in responses or (allowed is not None and key not in allowed):
            raise AssertionError("%s: status %d is not documented for %s %s (documented: %s)" % (
                where, status, method, template,
                ", ".join(sorted(k for k in responses if allowed is None or k in allowed))))
        response, pointer = self._resolve(responses[key],
                                          "/paths/%s/%s/responses/%s" % (
                                              _escape(template), op_method, key))
        for name, header in (response.get("headers") or {}).items():
            header, hpointer = self._resolve(header, pointer + "/headers/" + _escape(name))
            value = lower.get(name.lower())
            if value is None:
                if header.get("required"):
                    raise AssertionError("%s: the required header %s is missing" % (where, name))
                continue
            if "schema" in header:
                self._validate(value, hpointer + "/schema", where + ": header " + name)
        content = response.get("content")
        if not content:
            if body and method != "HEAD":
                raise AssertionError("%s: the spec documents no body, got %d bytes" % (
                    where, len(body)))
            self._count(method, template, status)
            return
        ctype = lower.get("content-type")
        if ctype is None:
            raise AssertionError(where + ": no Content-Type")
        media = next((m for m in content if _essence(m) == _essence(ctype)), None)
        if media is None and "*/*" in content:
            media = "*/*"
        if media is None:
            raise AssertionError("%s: Content-Type %s is not documented (documented: %s)" % (
                where, ctype, ", ".join(content)))
        if _essence(media) in JSON_TYPES and not streamed and method != "HEAD":
            try:
                value = json.loads(body)
            except ValueError as e:
                raise AssertionError("%s: the body is not JSON (%s): %r" % (where, e, body[:200]))
            self._validate(value, "%s/content/%s/schema" % (pointer, _escape(media)), where)
        self._count(method, template, status)

    # Statuses the transport answers before any route, with the code each stands for and the
    # response of components/responses that declares it (no operation lists them: any request
    # may get them).
    TRANSPORT = {400: "bad_request", 408: "request_timeout", 411: "length_required",
                 413: "body_too_large", 414: "uri_too_long", 431: "headers_too_large",
                 501: "not_implemented"}
    DECLARED = {400: "BadRequest", 405: "MethodNotAllowed", 408: "RequestTimeout",
                411: "LengthRequired", 413: "BodyTooLarge", 414: "UriTooLong",
                431: "HeadersTooLarge", 501: "NotImplemented"}

    def declared(self, status):
        """The pointer of the schema that components/responses gives an error status."""
        name = self.DECLARED[status]
        if name not in self.spec["components"]["responses"]:
            raise AssertionError("components/responses/%s (for %d) is missing" % (name, status))
        return "/components/responses/%s/content/application~1problem+json/schema" % name

    def check_raw(self, request, status, head, body):
        """Checks a response to bytes written to the socket as they are (`request`), given the
        response's head (status line and headers) and body. A request whose request line HTTP
        cannot read, or one too long (414), is answered by the transport before any route: the
        status must be one the transport uses and the body an Error with the matching code.
        Anything else is checked as check() would."""
        lines = head.decode("latin-1").split("\r\n")
        headers = [tuple(part.strip() for part in line.split(":", 1))
                   for line in lines[1:] if ":" in line]
        request_line = request.split(b"\r\n", 1)[0]
        m = re.match(rb"^([A-Z]+) (/[!-~]*) HTTP/1\.[01]$", request_line)
        if m and status not in (414, 501):
            self.check(m.group(1).decode(), m.group(2).decode(), status, headers, body)
            return
        where = "%r -> %d (transport)" % (request_line[:40], status)
        if status not in self.TRANSPORT:
            raise AssertionError("%s: the transport answers only %s" % (
                where, ", ".join(map(str, sorted(self.TRANSPORT)))))
        lower = {k.lower(): v for k, v in headers}
        self._check_error_body(where, lower, body)
        code = json.loads(body)["code"]
        if code != self.TRANSPORT[status]:
            raise AssertionError("%s: code %s, expected %s" % (where, code, self.TRANSPORT[status]))
        self._validate(json.loads(body), self.declared(status), where)
        self._count("(raw)", "(transport)", status)

    def _check_error_body(self, where, lower, body):
        if _essence(lower.get("content-type", "")) != "application/problem+json":
            raise AssertionError(where + ": an error must be application/problem+json")
        self._validate(json.loads(body), "/components/schemas/Error", where)

    def check_event(self, path, kind, data):
        """Checks one event of a stream: its kind is one the spec lists, its data (parsed
        JSON) matches that kind's schema."""
        template = self.route(path)
        events = self.spec["paths"][template]["get"]["responses"]["200"].get("x-sse-events", {})
        where = "event %r of %s" % (kind, path[:80])
        if kind not in events:
            raise AssertionError("%s: not an event the spec lists (%s)" % (where,
                                                                           ", ".join(events)))
        _, pointer = self._resolve(events[kind], None)
        self._validate(data, pointer, where)
        self.checked += 1

    def _count(self, method, template, status):
        self.checked += 1
        self.seen.add((method, template, status))

    def summary(self):
        return "openapi_check: %d responses and events checked against docs/openapi.yaml " \
               "(%d distinct method, route and status)" % (self.checked, len(self.seen))


CHECKER = OpenApiChecker()
atexit.register(lambda: CHECKER.checked and print(CHECKER.summary(), file=sys.stderr))

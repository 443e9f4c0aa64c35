#!/usr/bin/env python3
"""The response checker itself: it accepts what docs/openapi.yaml allows and refuses, naming
the fault, what it does not. No daemon; hand-made responses.

    python3 openapi_check_test.py [-v]
"""
import json
import unittest

from openapi_check import OpenApiChecker

JSON = [("Content-Type", "application/json")]
PROBLEM = [("Content-Type", "application/problem+json")]  # RFC 9457


def body(value):
    return json.dumps(value).encode()


STATUS = {"invalid_id": 400, "invalid_parameter": 400, "invalid_json": 400, "bad_request": 400,
          "method_not_allowed": 405, "unauthorized": 401, "not_found": 404, "job_running": 409,
          "uri_too_long": 414, "body_too_large": 413}


def error(code, detail="m", **extra):
    return body(dict({"type": "https://ala.invalid/problems/" + code, "title": "t",
                      "status": STATUS[code], "detail": detail, "code": code}, **extra))


RUN = {"run": 0, "seed": 1, "status": "running", "generation": 3, "best": 12, "mean": 10.5,
       "solved": False, "started_at": "2026-01-31T12:00:00.130Z", "finished_at": None,
       "wall_ms": 12.25}


def job(**changes):
    config = {"name": "t", "seed": 1, "runs": 1, "stop_when_solved": "run",
              "world": {"layout": ["H000", "0000", "000E", "0E00"], "topology": "torus",
                        "energy_per_cell": 1.0, "maintenance_per_home": 1.0,
                        "energy_regrowth_delay": 7},
              "agent": {"start": [0, 0], "initial_energy": 1.0, "initial_maintenance": 1.0,
                        "max_energy": 1.0, "max_maintenance": 1.0, "energy_cost": 0.1,
                        "maintenance_cost": 0.1, "max_age": 500},
              "network": {"hidden": 20, "context": 15, "activation": "linear"},
              "ga": {"population": 500, "max_generations": 2000, "crossover_rate": 0.5,
                     "mutation_rate": 0.4, "reproduction_rate": 0.1, "tournament_size": 5,
                     "crossover": "one_point", "gene_mutation_probability": 0.02,
                     "elitism": 0}}
    j = {"id": 7, "name": "t", "status": "running", "config": config,
         "created_at": "2026-01-31T12:00:00.123Z", "started_at": None, "finished_at": None,
         "queue_position": None, "runs": [RUN], "best": 12, "best_run": 0}
    j.update(changes)
    return j


class CheckerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.c = OpenApiChecker()

    def refused(self, needle, *args, **kw):
        with self.assertRaises(AssertionError) as caught:
            self.c.check(*args, **kw)
        self.assertIn(needle, str(caught.exception))

    def test_every_component_is_used(self):
        # The lint's no-unused-components is off (it does not count x-sse-events): this is it.
        spec, reached, todo = self.c.spec, set(), [self.c.spec["paths"]]
        while todo:
            node = todo.pop()
            if isinstance(node, dict):
                ref = node.get("$ref")
                if isinstance(ref, str) and ref not in reached:
                    reached.add(ref)
                    target = spec
                    for part in ref[2:].split("/"):  # a JSON pointer: lists by index
                        target = target[int(part)] if isinstance(target, list) else target[part]
                    todo.append(target)
                todo.extend(node.values())
            elif isinstance(node, list):
                todo.extend(node)
        # The answers any request may get (405, 408, 414, 431, 501) are listed by no operation;
        # the checker holds the daemon's against them.
        reached |= {"#/components/responses/" + n for n in OpenApiChecker.DECLARED.values()}
        for kind in ("schemas", "responses", "parameters", "headers"):
            for name in spec["components"].get(kind, {}):
                self.assertIn("#/components/%s/%s" % (kind, name), reached)

    def test_the_answers_of_any_request_are_declared(self):
        # Issue 26: the spec declared no 405, 408, 414, 431 or 501 though the daemon answers them.
        for status in set(OpenApiChecker.TRANSPORT) | {405}:
            pointer = self.c.declared(status)
            code = OpenApiChecker.TRANSPORT.get(status, "method_not_allowed")

            def problem(c):
                p = {"type": "https://ala.invalid/problems/" + c, "title": "t",
                     "status": status, "detail": "d", "code": c}
                fields = {411: "Transfer-Encoding", 413: "Content-Length"}
                return dict(p, field=fields[status]) if status in fields else p
            self.c._validate(problem(code), pointer, str(status))
            with self.assertRaises(AssertionError):
                self.c._validate(problem("internal"), pointer, str(status))
        allow = self.c.spec["components"]["responses"]["MethodNotAllowed"]["headers"]["Allow"]
        self.assertTrue(allow["required"])

    def test_routes(self):
        self.assertEqual(self.c.route("/api/v1/jobs/5/best/life"), "/api/v1/jobs/{id}/best/life")
        self.assertEqual(self.c.route("/api/v1/jobs/5/runs/1/best?x=1"),
                         "/api/v1/jobs/{id}/runs/{run}/best")
        self.assertEqual(self.c.route("/api/v1/jobs?limit=3"), "/api/v1/jobs")
        self.assertEqual(self.c.route("/assets/app.js"), "/{file}")
        self.assertEqual(self.c.route("/api/v1/nope"), "/{file}")

    def test_accepts_documented_responses(self):
        self.c.check("GET", "/livez", 200, JSON, body({"status": "alive"}))
        self.c.check("HEAD", "/livez", 200, JSON, b"")
        self.c.check("GET", "/api/v1/jobs/7", 200, JSON, body(job()))
        self.c.check("POST", "/api/v1/jobs", 201, JSON + [("Location", "/api/v1/jobs/7")],
                     body(job(status="queued", queue_position=1)))
        self.c.check("GET", "/api/v1/jobs", 200, JSON, body({"jobs": [job()], "next_before": 7}))
        self.c.check("GET", "/api/v1/jobs/7", 400, PROBLEM, error("invalid_id", field="id"))
        self.c.check("DELETE", "/api/v1/jobs/7", 204, [], b"")
        self.c.check("PUT", "/api/v1/jobs", 405, PROBLEM + [("Allow", "GET, POST")],
                     error("method_not_allowed"))
        self.c.check("GET", "/api/v1/jobs", 401, PROBLEM + [("WWW-Authenticate", "Bearer")],
                     error("unauthorized", field="Authorization"))
        self.c.check("GET", "/metrics", 200, [("Content-Type", "text/plain; version=0.0.4")],
                     b"ala_runs_running 0\n")
        self.c.check("GET", "/", 200, [("Content-Type", "text/html; charset=utf-8")], b"<p>")
        self.c.check("GET", "/api/v1/jobs/7/events", 200,
                     [("Content-Type", "text/event-stream"), ("Cache-Control", "no-cache")],
                     streamed=True)
        self.c.check_event("/api/v1/jobs/7/events", "end",
                           {"job": 7, "status": "completed", "best": 500})

    def test_refuses_an_undocumented_status(self):
        self.refused("status 404 is not documented", "GET", "/livez", 404, PROBLEM,
                     error("not_found"))
        self.refused("status 409 is not documented", "GET", "/api/v1/jobs/7", 409, PROBLEM,
                     error("job_running"))

    def test_refuses_a_body_off_the_schema(self):
        self.refused("next_before", "GET", "/api/v1/jobs", 200, JSON,
                     body({"jobs": [], "next_before": "7"}))
        self.refused("Additional properties", "GET", "/api/v1/jobs/7", 200, JSON,
                     body(job(extra=1)))
        self.refused("runs/0/solved", "GET", "/api/v1/jobs/7", 200, JSON,
                     body(job(runs=[dict(RUN, solved=1)])))
        self.refused("created_at", "GET", "/api/v1/jobs/7", 200, JSON,
                     body(job(created_at="2026-01-31 12:00:00")))
        self.refused("not JSON", "GET", "/livez", 200, JSON, b"{")

    def test_refuses_a_401_or_413_without_its_field(self):
        self.refused("'field' is a required property", "GET", "/api/v1/jobs", 401,
                     PROBLEM + [("WWW-Authenticate", "Bearer")], error("unauthorized"))
        self.refused("field", "GET", "/api/v1/jobs", 401,
                     PROBLEM + [("WWW-Authenticate", "Bearer")],
                     error("unauthorized", field="Cookie"))
        self.refused("field", "POST", "/api/v1/jobs", 413, PROBLEM, error("body_too_large"))

    def test_refuses_an_error_code_not_listed_for_that_status_and_route(self):
        self.refused("code", "GET", "/api/v1/jobs/7", 400, PROBLEM, error("invalid_parameter"))
        self.refused("field", "GET", "/api/v1/jobs/7", 400, PROBLEM, error("invalid_id", field=""))

    def test_refuses_a_wrong_content_type_or_a_body_where_none_is_documented(self):
        self.refused("Content-Type text/plain", "GET", "/livez", 200,
                     [("Content-Type", "text/plain")], b"alive")
        self.refused("no Content-Type", "GET", "/livez", 200, [], b"{}")
        self.refused("documents no body", "DELETE", "/api/v1/jobs/7", 204, [], b"{}")

    def test_refuses_content_length_or_transfer_encoding_in_a_204(self):
        self.refused("neither Content-Length", "DELETE", "/api/v1/jobs/7", 204,
                     [("Content-Length", "0")], b"")
        self.refused("nor Transfer-Encoding", "DELETE", "/api/v1/studies/7", 204,
                     [("Transfer-Encoding", "chunked")], b"")

    def test_refuses_missing_or_wrong_headers(self):
        self.refused("Location is missing", "POST", "/api/v1/jobs", 201, JSON, body(job()))
        self.refused("header Location", "POST", "/api/v1/jobs", 201,
                     JSON + [("Location", "/jobs/7")], body(job()))
        self.refused("WWW-Authenticate is missing", "GET", "/api/v1/jobs", 401, PROBLEM,
                     error("unauthorized"))
        self.refused("Allow says GET", "PUT", "/api/v1/jobs", 405, PROBLEM + [("Allow", "GET")],
                     error("method_not_allowed"))
        self.refused("needs an Allow header", "PUT", "/api/v1/jobs", 405, PROBLEM,
                     error("method_not_allowed"))
        self.refused("status 200 is not documented", "PUT", "/api/v1/jobs", 200, JSON,
                     body(job()))

    def test_raw_requests(self):
        head = b"HTTP/1.1 400 Bad Request\r\nContent-Type: application/problem+json"
        self.c.check_raw(b"HELLO\r\n\r\n", 400, head, error("bad_request"))
        self.c.check_raw(b"GET /" + b"a" * 9000 + b" HTTP/1.1\r\n\r\n", 414,
                         b"HTTP/1.1 414 x\r\nContent-Type: application/problem+json",
                         error("uri_too_long"))
        with self.assertRaises(AssertionError):
            self.c.check_raw(b"HELLO\r\n\r\n", 400, head, error("invalid_json"))
        with self.assertRaises(AssertionError):
            self.c.check_raw(b"HELLO\r\n\r\n", 404, head, error("not_found"))
        # A readable request line is checked against its route.
        self.c.check_raw(b"GET /livez HTTP/1.1\r\n\r\n", 200,
                         b"HTTP/1.1 200 OK\r\nContent-Type: application/json",
                         body({"status": "alive"}))
        with self.assertRaises(AssertionError):
            self.c.check_raw(b"GET /livez HTTP/1.1\r\n\r\n", 404, head, error("not_found"))

    def test_refuses_events_off_the_schema(self):
        with self.assertRaises(AssertionError):
            self.c.check_event("/api/v1/jobs/7/events", "end", {"job": 7, "status": "completed"})
        with self.assertRaises(AssertionError):
            self.c.check_event("/api/v1/jobs/7/events", "progress", {})
        with self.assertRaises(AssertionError):
            self.c.check_event("/api/v1/jobs/7/events", "status", {"job": 7, "status": "done"})


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/env python3
"""Black-box tests of `alad serve`: the real binary on a free port with a fresh database,
spoken to over real HTTP. Python 3 standard library, PyYAML and jsonschema (openapi_check.py
checks every response against docs/openapi.yaml).

    python3 daemon_test.py --alad build/server/alad [-v] [TestName ...]
"""

import argparse
import hashlib
import http.client
import itertools
import json
import os
import re
import pathlib
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

from openapi_check import CHECKER as OPENAPI

ALAD = None  # set from the command line
ROOT = pathlib.Path(__file__).resolve().parents[2]  # the source tree

SMALL_JOB = {"name": "small", "runs": 2, "seed": 3, "ga": {"population": 50, "max_generations": 40}}
# Long enough to be interrupted several times (a few seconds on two cores), and run 2 solves.
CRASH_JOB = {"name": "crash", "runs": 3, "seed": 1, "ga": {"population": 300, "max_generations": 400}}
# Issue 13: several generated worlds, held-out test worlds, slips and random starts.
WORLDS_JOB = {"name": "worlds", "runs": 2, "seed": 5,
              "worlds": [{"generate": {"rows": 6, "cols": 6, "homes": 4, "energy": 8, "count": 4,
                                       "seed": 1}}],
              "test_worlds": [{"generate": {"rows": 10, "cols": 10, "homes": 10, "energy": 20,
                                            "count": 6, "seed": 2}, "topology": "bounded"}],
              "agent": {"slip_probability": 0.05, "start": "random", "max_age": 200},
              "ga": {"population": 150, "max_generations": 250}}
# Lockstep: the first solved run stops the others.
LOCKSTEP_JOB = {"name": "lockstep", "runs": 3, "seed": 4, "stop_when_solved": "job",
                "ga": {"population": 300, "max_generations": 400}}
# Runs until cancelled: a world without energy, where nothing can be solved.
LONG_JOB = {"name": "long", "runs": 2, "seed": 2, "world": {"layout": ["H0", "00"]},
            "ga": {"population": 400, "max_generations": 100000}}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class Daemon:
    """One `alad serve` process on a database that outlives it."""

    numbers = itertools.count(1)  # each Daemon's log files are its own

    def __init__(self, workdir, db, token=None, extra=(), env=None):
        self.number = next(Daemon.numbers)
        self.workdir = workdir
        self.db = db
        self.token = token
        self.extra = list(extra)
        self.env = env
        self.proc = None
        self.port = None
        self.starts = 0

    def start(self, wait=True):
        self.port = free_port()
        self.starts += 1
        # Per daemon and start: several daemons of one test (the nodes of a PostgreSQL test)
        # share the work folder, and each must write and read a log of its own.
        self.log_path = os.path.join(self.workdir, "alad-%d-%d-%d.log" % (
            os.getpid(), self.number, self.starts))
        args = [ALAD, "serve", "--db", self.db, "--port", str(self.port), "--workers", "2",
                "--checkpoint-every", "7", "--checkpoint-seconds", "0", "--log-level", "info"] + self.extra
        env = dict(os.environ)
        env.pop("ALA_TOKEN", None)
        if self.env:
            env.update(self.env)
        self.log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT, env=env)
        if wait:
            self.wait_ready()
        return self

    def wait_ready(self, timeout=15):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError("alad exited with %d:\n%s" % (self.proc.returncode, self.output()))
            try:
                status, _, _ = self.request("GET", "/readyz")
                if status == 200:
                    return
            except OSError:
                pass
            time.sleep(0.05)
        raise AssertionError("alad not ready after %ds:\n%s" % (timeout, self.output()))

    def output(self):
        if not self.log.closed:
            self.log.flush()
        with open(self.log_path, "rb") as f:
            return f.read().decode("utf-8", "replace")

    def request(self, method, path, body=None, headers=None, auth=True, timeout=30):
        headers = dict(headers or {})
        if self.token and auth and "Authorization" not in headers:
            headers["Authorization"] = "Bearer " + self.token
        if isinstance(body, (dict, list)):
            body = json.dumps(body).encode()
            headers.setdefault("Content-Type", "application/json")
        elif isinstance(body, str):
            body = body.encode()
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            conn.request(method, path, body=body, headers=headers)
            resp = conn.getresponse()
            data = resp.read()
            OPENAPI.check(method, path, resp.status, resp.getheaders(), data)
            ctype = resp.getheader("Content-Type", "")
            value = data
            if ctype.startswith(("application/json", "application/problem+json")) and data:
                value = json.loads(data)
            return resp.status, dict(resp.getheaders()), value
        finally:
            conn.close()

    def get(self, path, **kw):
        return self.request("GET", path, **kw)

    def post(self, path, body=None, **kw):
        return self.request("POST", path, body=body, **kw)

    def submit(self, job, **kw):
        status, _, body = self.post("/api/v1/jobs", job, **kw)
        assert status == 201, (status, body)
        return body["id"]

    def job(self, job_id):
        status, _, body = self.get("/api/v1/jobs/%d" % job_id)
        assert status == 200, (status, body)
        return body

    def wait_job(self, job_id, statuses=("completed", "cancelled", "failed"), timeout=120):
        deadline = time.time() + timeout
        while time.time() < deadline:
            j = self.job(job_id)
            if j["status"] in statuses:
                return j
            time.sleep(0.05)
        raise AssertionError("job %d still %s after %ds" % (job_id, j["status"], timeout))

    def all_stats(self, job_id):
        stats, after_run = [], None
        status, _, body = self.get("/api/v1/jobs/%d/stats?limit=10000" % job_id)
        assert status == 200, (status, body)
        stats = body["stats"]
        assert len(stats) < 10000
        return stats

    def kill9(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()
        self.log.close()

    def terminate(self, timeout=15):
        t0 = time.time()
        self.proc.send_signal(signal.SIGTERM)
        code = self.proc.wait(timeout=timeout)
        self.log.close()
        return code, time.time() - t0

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.terminate()


def open_stream(d, job_id, timeout):
    """Opens the job's event stream, checks it is accepted, and reads its first line."""
    c = http.client.HTTPConnection("127.0.0.1", d.port, timeout=timeout)
    c.request("GET", "/api/v1/jobs/%d/events" % job_id)
    r = c.getresponse()
    OPENAPI.check("GET", "/api/v1/jobs/%d/events" % job_id, r.status, r.getheaders(), streamed=True)
    assert r.status == 200, "event stream refused with %d" % r.status
    r.readline()
    return c, r


def read_events(daemon, job_id, last_event_id=None, query="", timeout=60):
    """Reads the SSE stream of a job to its end; returns [(id, event, data)]."""
    headers = {"Accept": "text/event-stream"}
    if daemon.token and "token=" not in query:
        headers["Authorization"] = "Bearer " + daemon.token
    if last_event_id is not None:
        headers["Last-Event-ID"] = str(last_event_id)
    conn = http.client.HTTPConnection("127.0.0.1", daemon.port, timeout=timeout)
    conn.request("GET", "/api/v1/jobs/%d/events%s" % (job_id, query), headers=headers)
    resp = conn.getresponse()
    OPENAPI.check("GET", "/api/v1/jobs/%d/events" % job_id, resp.status, resp.getheaders(),
                  streamed=True)
    assert resp.status == 200, (resp.status, resp.read())
    assert resp.getheader("Content-Type").startswith("text/event-stream")
    events, current = [], {}
    while True:
        line = resp.readline()
        if not line:
            break
        line = line.decode().rstrip("\n")
        if line == "":
            if "event" in current:
                events.append((int(current["id"]), current["event"], json.loads(current["data"])))
                OPENAPI.check_event("/api/v1/jobs/%d/events" % job_id, *events[-1][1:])
            current = {}
            continue
        if line.startswith(":"):
            continue
        key, _, value = line.partition(": ")
        current[key] = value
    conn.close()
    return events


def stream_status(daemon, job_id):
    """Opens an event stream, returns its status and hangs up at once."""
    conn = http.client.HTTPConnection("127.0.0.1", daemon.port, timeout=10)
    try:
        conn.request("GET", "/api/v1/jobs/%d/events" % job_id)
        r = conn.getresponse()
        OPENAPI.check("GET", "/api/v1/jobs/%d/events" % job_id, r.status, r.getheaders(),
                      r.read() if r.status != 200 else b"", streamed=r.status == 200)
        return r.status
    finally:
        conn.close()


def outcome(stats):
    """Statistics without the one wall-clock figure, in (run, generation) order."""
    rows = [{k: v for k, v in s.items() if k != "elapsed_ms"} for s in stats]
    return sorted(rows, key=lambda s: (s["run"], s["generation"]))


def train(workdir, job):
    """The same job through `alad train`: (stats, best genome, per-run best genomes)."""
    out = tempfile.mkdtemp(dir=workdir)
    config = os.path.join(out, "job.json")
    with open(config, "w") as f:
        json.dump(job, f)
    result = subprocess.run([ALAD, "train", "--config", config, "--out", os.path.join(out, "r"),
                             "--threads", "2"], capture_output=True)
    assert result.returncode == 0, result.stderr.decode()
    with open(os.path.join(out, "r", "stats.jsonl")) as f:
        stats = [json.loads(line) for line in f if line.strip()]
    with open(os.path.join(out, "r", "best.json")) as f:
        best = json.load(f)
    runs = []
    for r in range(job["runs"]):
        with open(os.path.join(out, "r", "runs", str(r), "best.json")) as f:
            runs.append(json.load(f))
    return stats, best, runs


class DaemonTestCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="ala-blackbox-")
        self.workdir = self.tmp.name
        self.daemons = []

    def tearDown(self):
        for d in self.daemons:
            try:
                if d.proc and d.proc.poll() is None:
                    d.kill9()
            except Exception:
                pass
        self.tmp.cleanup()

    def daemon(self, name="ala.db", **kw):
        d = Daemon(self.workdir, os.path.join(self.workdir, name), **kw)
        self.daemons.append(d)
        return d

    def assertError(self, response, status, code, field=None):
        got_status, _, body = response
        self.assertEqual(got_status, status, body)
        self.assertIsInstance(body, dict, body)
        # RFC 9457 problem details, with `code` and `field` as extension members.
        self.assertEqual(body["code"], code, body)
        self.assertEqual(body["status"], status, body)
        self.assertEqual(body["type"], "https://ala.invalid/problems/" + code, body)
        self.assertIsInstance(body["title"], str)
        self.assertIsInstance(body["detail"], str)
        if field is not None:
            self.assertEqual(body.get("field"), field, body)

    def assertSameResult(self, daemon, job_id, reference):
        ref_stats, ref_best, ref_runs = reference
        stats = daemon.all_stats(job_id)
        keys = [(s["run"], s["generation"]) for s in stats]
        self.assertEqual(len(keys), len(set(keys)), "a generation stored twice")
        self.assertEqual(keys, sorted(keys), "stats not in (run, generation) order")
        self.assertEqual(outcome(stats), outcome(ref_stats))
        status, _, best = daemon.get("/api/v1/jobs/%d/best" % job_id)
        self.assertEqual(status, 200)
        for k in ("genes", "fitness", "run", "generation", "network"):
            self.assertEqual(best[k], ref_best[k], k)
        for r, ref in enumerate(ref_runs):
            status, _, run_best = daemon.get("/api/v1/jobs/%d/runs/%d/best" % (job_id, r))
            self.assertEqual(status, 200)
            self.assertEqual(run_best["genes"], ref["genes"])
            self.assertEqual(run_best["fitness"], ref["fitness"])
        # The event log holds each generation exactly once too.
        events = read_events(daemon, job_id)
        generations = [(e[2]["run"], e[2]["generation"]) for e in events if e[1] == "generation"]
        self.assertEqual(sorted(generations), keys)
        self.assertEqual(events[-1][1], "end")


class ApiTest(DaemonTestCase):
    def test_submit_watch_stats_best_evaluate(self):
        d = self.daemon().start()
        status, headers, job = d.post("/api/v1/jobs", SMALL_JOB)
        self.assertEqual(status, 201, job)
        self.assertEqual(headers["Location"], "/api/v1/jobs/%d" % job["id"])
        self.assertIn(job["status"], ("queued", "running"))
        self.assertEqual(job["config"]["ga"]["population"], 50)
        self.assertEqual(job["config"]["world"]["layout"], ["H000", "0000", "000E", "0E00"])
        self.assertEqual(len(job["runs"]), 2)

        events = read_events(d, job["id"])
        kinds = [e[1] for e in events]
        self.assertEqual(kinds[-1], "end")
        self.assertEqual(events[-1][2]["status"], "completed")
        ids = [e[0] for e in events]
        self.assertEqual(ids, sorted(set(ids)), "event ids must increase")
        generation_events = [e[2] for e in events if e[1] == "generation"]
        self.assertIn("status", kinds)

        done = d.job(job["id"])
        self.assertEqual(done["status"], "completed")
        self.assertIsNone(done["queue_position"])
        self.assertIsNotNone(done["finished_at"])
        for r in done["runs"]:
            self.assertEqual(r["status"], "completed")
            self.assertEqual(r["generation"], 40)
            self.assertIsInstance(r["best"], int)
            self.assertIsInstance(r["mean"], float)
            self.assertIsNotNone(r["started_at"])
            self.assertIsNotNone(r["finished_at"])
            self.assertGreaterEqual(r["finished_at"], r["started_at"])
            self.assertGreater(r["wall_ms"], 0)
            self.assertLess(r["wall_ms"], 600000)
        stats = d.all_stats(job["id"])
        self.assertEqual(len(stats), 80)
        self.assertEqual(outcome(stats), outcome(generation_events))
        self.assertEqual(set(stats[0]), {"run", "generation", "best", "mean", "min", "median",
                                         "std", "solved", "agent_steps", "elapsed_ms"})
        status, _, page = d.get("/api/v1/jobs/%d/stats?run=1&after=30&limit=5" % job["id"])
        self.assertEqual([(s["run"], s["generation"]) for s in page["stats"]],
                         [(1, g) for g in range(31, 36)])

        status, _, best = d.get("/api/v1/jobs/%d/best" % job["id"])
        self.assertEqual(status, 200)
        self.assertEqual(best["format"], "ala-genome")
        self.assertEqual(best["job"], job["id"])
        self.assertEqual(best["fitness"], done["best"])
        self.assertEqual(best["run"], done["best_run"])
        self.assertEqual(len(best["genes"]), 540)

        status, _, life = d.post("/api/v1/evaluate", {"genome": best, "config": SMALL_JOB})
        self.assertEqual(status, 200, life)
        self.assertEqual(life["age"], best["fitness"])
        self.assertEqual(len(life["steps"]), life["age"])
        status, _, life2 = d.post("/api/v1/evaluate", {"genome": best})
        self.assertEqual(life2, life)
        status, _, life3 = d.get("/api/v1/jobs/%d/best/life" % job["id"])
        self.assertEqual(status, 200)
        self.assertEqual(life3, life)

        # A finished job replays its events, and Last-Event-ID resumes mid-way.
        replay = read_events(d, job["id"])
        self.assertEqual(replay, events)
        middle = events[len(events) // 2][0]
        rest = read_events(d, job["id"], last_event_id=middle)
        self.assertEqual(rest, [e for e in events if e[0] > middle])
        rest2 = read_events(d, job["id"], query="?last_event_id=%d" % middle)
        self.assertEqual(rest2, rest)

    def test_same_result_as_alad_train(self):
        d = self.daemon().start()
        job_id = d.submit(CRASH_JOB)
        d.wait_job(job_id)
        self.assertSameResult(d, job_id, train(self.workdir, CRASH_JOB))

    def test_defaults_livez_readyz_metrics(self):
        d = self.daemon().start()
        status, _, defaults = d.get("/api/v1/defaults")
        self.assertEqual(status, 200)
        self.assertEqual(defaults["ga"]["population"], 500)
        self.assertEqual(defaults["runs"], 10)
        self.assertEqual(defaults["world"]["layout"], ["H000", "0000", "000E", "0E00"])
        self.assertEqual(d.get("/livez")[0], 200)
        self.assertEqual(d.get("/readyz")[0], 200)
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        status, headers, text = d.get("/metrics")
        self.assertEqual(status, 200)
        text = text.decode()
        self.assertIn('ala_jobs{status="completed"} 1', text)
        self.assertIn("ala_queue_depth 0", text)
        self.assertIn("ala_runs_running 0", text)
        self.assertIn("ala_generations_total 80", text)
        self.assertIn('ala_http_requests_total{method="POST",route="/api/v1/jobs",code="201"} 1',
                      text)

    def test_cancel_keeps_stats_and_best_then_delete(self):
        d = self.daemon().start()
        job_id = d.submit(LONG_JOB)
        deadline = time.time() + 30
        while min(r["generation"] for r in d.job(job_id)["runs"]) < 3:
            self.assertLess(time.time(), deadline)
            time.sleep(0.05)
        status, _, cancelled = d.post("/api/v1/jobs/%d/cancel" % job_id)
        self.assertEqual(status, 200, cancelled)
        self.assertEqual(cancelled["status"], "cancelled")
        self.assertTrue(all(r["status"] == "cancelled" for r in cancelled["runs"]), cancelled)
        generations = [r["generation"] for r in cancelled["runs"]]
        time.sleep(0.5)
        self.assertEqual([r["generation"] for r in d.job(job_id)["runs"]], generations,
                         "runs went on after cancel")
        stats = d.all_stats(job_id)
        self.assertEqual(len(stats), sum(generations))
        self.assertEqual(d.get("/api/v1/jobs/%d/best" % job_id)[0], 200)
        events = read_events(d, job_id)
        self.assertEqual(events[-1][1], "end")
        self.assertEqual(events[-1][2]["status"], "cancelled")
        # Cancelling again is harmless; deleting removes everything.
        self.assertEqual(d.post("/api/v1/jobs/%d/cancel" % job_id)[0], 200)
        status, _, _ = d.request("DELETE", "/api/v1/jobs/%d" % job_id)
        self.assertEqual(status, 204)
        self.assertError(d.get("/api/v1/jobs/%d" % job_id), 404, "not_found")
        self.assertError(d.get("/api/v1/jobs/%d/stats" % job_id), 404, "not_found")
        self.assertError(d.request("DELETE", "/api/v1/jobs/%d" % job_id), 404, "not_found")
        d.stop()
        with sqlite3.connect(d.db) as db:
            for table in ("runs", "stats", "checkpoints", "events"):
                n = db.execute("SELECT count(*) FROM %s WHERE job_id = ?" % table, (job_id,)).fetchone()[0]
                self.assertEqual(n, 0, table)

    def test_a_204_has_no_content_length_and_keeps_the_connection(self):
        # RFC 9110 section 8.6: a server MUST NOT send Content-Length in a 204. The raw head is
        # read here, then the same connection carries the next request.
        d = self.daemon().start()
        job_id = d.wait_job(d.submit(SMALL_JOB))["id"]
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            auth = "Authorization: Bearer %s\r\n" % d.token if d.token else ""
            s.sendall(("DELETE /api/v1/jobs/%d HTTP/1.1\r\nHost: x\r\n%s\r\n"
                       % (job_id, auth)).encode())
            data = b""
            while b"\r\n\r\n" not in data:
                data += s.recv(4096)
            head, rest = data.split(b"\r\n\r\n", 1)
            lines = head.decode().split("\r\n")
            self.assertEqual(lines[0], "HTTP/1.1 204 No Content")
            names = [line.split(":", 1)[0].lower() for line in lines[1:]]
            self.assertNotIn("content-length", names, head)
            self.assertNotIn("transfer-encoding", names, head)
            self.assertEqual(rest, b"")
            OPENAPI.check("DELETE", "/api/v1/jobs/%d" % job_id, 204,
                          [tuple(x.strip() for x in line.split(":", 1)) for line in lines[1:]])
            s.sendall(("GET /api/v1/jobs/%d HTTP/1.1\r\nHost: x\r\n%s\r\n"
                       % (job_id, auth)).encode())
            data = b""
            while b"\r\n\r\n" not in data:
                chunk = s.recv(4096)
                self.assertTrue(chunk, "the connection was closed after the 204")
                data += chunk
            self.assertTrue(data.startswith(b"HTTP/1.1 404 "), data[:80])

    def test_delete_running_job_conflicts_and_queue_position(self):
        d = self.daemon().start()
        first = d.submit(LONG_JOB)  # takes both workers
        d.wait_job(first, statuses=("running",))
        second = d.submit(SMALL_JOB)
        third = d.submit(SMALL_JOB)
        self.assertEqual(d.job(second)["queue_position"], 1)
        self.assertEqual(d.job(third)["queue_position"], 2)
        self.assertError(d.request("DELETE", "/api/v1/jobs/%d" % first), 409, "job_running")
        # A queued job can go; the queue moves up.
        self.assertEqual(d.request("DELETE", "/api/v1/jobs/%d" % second)[0], 204)
        self.assertEqual(d.job(third)["queue_position"], 1)
        self.assertEqual(d.post("/api/v1/jobs/%d/cancel" % first)[0], 200)
        self.assertEqual(d.wait_job(third)["status"], "completed")
        self.assertError(d.post("/api/v1/jobs/%d/cancel" % third), 409, "job_finished")
        self.assertEqual(d.request("DELETE", "/api/v1/jobs/%d" % first)[0], 204)

    def test_idempotent_submit(self):
        d = self.daemon().start()
        key = {"Idempotency-Key": "dashboard-42"}
        s1, _, j1 = d.post("/api/v1/jobs", SMALL_JOB, headers=key)
        d.wait_job(j1["id"])
        s2, h2, j2 = d.post("/api/v1/jobs", SMALL_JOB, headers=key)
        # The replay is the original response: 201 and the body of then (queued), not the job
        # as it is now (completed).
        self.assertEqual((s1, s2), (201, 201))
        self.assertEqual(j2, j1)
        self.assertEqual(j2["status"], "queued")
        self.assertEqual(h2.get("Idempotent-Replayed"), "true")
        # The same configuration spelt differently is the same request.
        spelt = dict(SMALL_JOB, stop_when_solved="run")
        self.assertEqual(d.post("/api/v1/jobs", spelt, headers=key)[2]["id"], j1["id"])
        self.assertError(d.post("/api/v1/jobs", dict(SMALL_JOB, seed=4), headers=key), 409,
                         "idempotency_conflict")
        status, _, listing = d.get("/api/v1/jobs")
        self.assertEqual(len(listing["jobs"]), 1)
        s3, _, j3 = d.post("/api/v1/jobs", SMALL_JOB, headers={"Idempotency-Key": "other"})
        self.assertEqual(s3, 201)
        self.assertNotEqual(j3["id"], j1["id"])

    def test_pagination_and_status_filter(self):
        d = self.daemon(extra=["--workers", "1"]).start()
        tiny = {"runs": 1, "ga": {"population": 10, "max_generations": 2}}
        ids = [d.submit(dict(tiny, name="job-%d" % i)) for i in range(7)]
        for i in ids:
            d.wait_job(i)
        seen, before, pages = [], None, 0
        while True:
            path = "/api/v1/jobs?limit=3" + ("&before=%d" % before if before else "")
            status, _, page = d.get(path)
            self.assertEqual(status, 200)
            seen += [j["id"] for j in page["jobs"]]
            pages += 1
            before = page["next_before"]
            if before is None:
                break
        self.assertEqual(seen, sorted(ids, reverse=True))
        self.assertEqual(pages, 3)
        # A last page that happens to be full has no next page.
        status, _, full = d.get("/api/v1/jobs?limit=7")
        self.assertEqual(len(full["jobs"]), 7)
        self.assertIsNone(full["next_before"], full)
        status, _, first = d.get("/api/v1/jobs?limit=6")
        self.assertEqual(first["next_before"], first["jobs"][-1]["id"])
        d.post("/api/v1/jobs/%d/cancel" % d.submit(LONG_JOB))
        status, _, cancelled = d.get("/api/v1/jobs?status=cancelled")
        self.assertEqual([j["status"] for j in cancelled["jobs"]], ["cancelled"])
        status, _, completed = d.get("/api/v1/jobs?status=completed&limit=100")
        self.assertEqual(len(completed["jobs"]), 7)
        self.assertIsNone(completed["next_before"])

    def test_event_stream_cap(self):
        d = self.daemon(extra=["--max-streams", "2"]).start()
        job_id = d.submit(LONG_JOB)
        conns = []
        for _ in range(2):
            conns.append(open_stream(d, job_id, timeout=10))
        self.assertError(d.get("/api/v1/jobs/%d/events" % job_id), 503, "too_many_streams")
        # The API is still served while the streams are open.
        self.assertEqual(d.get("/api/v1/jobs/%d" % job_id)[0], 200)
        # Closed streams give their places back.
        for c, _ in conns:
            c.close()
        deadline = time.time() + 20
        while stream_status(d, job_id) != 200:
            self.assertLess(time.time(), deadline)
            time.sleep(0.1)
        d.post("/api/v1/jobs/%d/cancel" % job_id)

    def test_static_dashboard(self):
        web = os.path.join(self.workdir, "web")
        os.makedirs(os.path.join(web, "assets"))
        with open(os.path.join(web, "index.html"), "w") as f:
            f.write("<!doctype html><title>ALA</title>")
        with open(os.path.join(web, "assets", "app.js"), "w") as f:
            f.write("console.log(1)")
        with open(os.path.join(self.workdir, "secret.txt"), "w") as f:
            f.write("secret")
        d = self.daemon(token="s3cret-token", extra=["--web", web]).start()
        status, headers, body = d.get("/", auth=False)
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/html"))
        self.assertIn(b"<title>ALA</title>", body)
        status, headers, body = d.get("/assets/app.js", auth=False)
        self.assertEqual((status, body), (200, b"console.log(1)"))
        self.assertTrue(headers["Content-Type"].startswith("text/javascript"))
        # The dashboard routes by URL fragment (#/jobs/12), so any other path is an unknown route.
        self.assertError(d.get("/jobs/12", auth=False), 404, "not_found")
        self.assertError(d.get("/nope", auth=False), 404, "not_found")
        self.assertError(d.get("/assets/missing.js", auth=False), 404, "not_found")
        self.assertError(d.get("/../secret.txt", auth=False), 404, "not_found")
        self.assertError(d.get("/%2e%2e/secret.txt", auth=False), 404, "not_found")


class AuthTest(DaemonTestCase):
    def test_token_required(self):
        token_file = os.path.join(self.workdir, "token")
        with open(token_file, "w") as f:
            f.write("correct-horse-battery\n")
        d = self.daemon(token="correct-horse-battery", extra=["--token-file", token_file]).start()
        # Every 401 names the credential to blame: the Authorization header (or `token`, below).
        self.assertError(d.get("/api/v1/jobs", auth=False), 401, "unauthorized", "Authorization")
        self.assertError(d.get("/api/v1/jobs", headers={"Authorization": "Bearer wrong"}), 401,
                         "unauthorized", "Authorization")
        self.assertError(d.get("/api/v1/jobs", headers={"Authorization": "correct-horse-battery"}),
                         401, "unauthorized", "Authorization")
        self.assertError(d.get("/api/v1/jobs",
                               headers={"Authorization": "Bearer correct-horse-batter"}),
                         401, "unauthorized", "Authorization")
        self.assertError(d.get("/api/v1/nope", auth=False), 401, "unauthorized", "Authorization")
        self.assertError(d.get("/metrics", auth=False), 401, "unauthorized", "Authorization")
        self.assertEqual(d.get("/api/v1/jobs")[0], 200)
        self.assertEqual(d.get("/metrics")[0], 200)
        self.assertEqual(d.get("/livez", auth=False)[0], 200)
        self.assertEqual(d.get("/readyz", auth=False)[0], 200)
        job_id = d.submit(SMALL_JOB)
        # EventSource cannot send headers: the events route alone takes ?token=.
        self.assertError(d.get("/api/v1/jobs/%d?token=correct-horse-battery" % job_id, auth=False),
                         401, "unauthorized", "Authorization")  # ?token= is not for this route
        self.assertError(d.get("/api/v1/jobs/%d/events?token=wrong" % job_id, auth=False), 401,
                         "unauthorized", "token")
        self.assertError(d.get("/api/v1/jobs/%d/events" % job_id, auth=False), 401,
                         "unauthorized", "Authorization")
        d.token = None
        events = read_events(d, job_id, query="?token=correct-horse-battery")
        self.assertEqual(events[-1][1], "end")

    def test_token_from_environment(self):
        d = self.daemon(token="from-env", env={"ALA_TOKEN": "from-env"}).start()
        self.assertError(d.get("/api/v1/jobs", auth=False), 401, "unauthorized")
        self.assertEqual(d.get("/api/v1/jobs")[0], 200)

    def test_refuses_public_bind_without_token(self):
        db = os.path.join(self.workdir, "x.db")
        r = subprocess.run([ALAD, "serve", "--db", db, "--bind", "0.0.0.0", "--port", "0"],
                           capture_output=True, timeout=10)
        self.assertEqual(r.returncode, 2)
        self.assertIn(b"token", r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)
        self.assertFalse(os.path.exists(db))

    def test_bad_flags(self):
        for args, word in ((["--port", "99999"], b"--port"), (["--workers", "0"], b"--workers"),
                           (["--frobnicate"], b"--frobnicate"),
                           (["--token-file", "/nonexistent/token"], b"--token-file"),
                           (["--log-level", "loud"], b"--log-level")):
            r = subprocess.run([ALAD, "serve"] + args, capture_output=True, timeout=10,
                               cwd=self.workdir)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(word, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        r = subprocess.run([ALAD, "serve", "--help"], capture_output=True, timeout=10)
        self.assertEqual(r.returncode, 0)
        self.assertIn(b"usage: alad serve", r.stdout)


def raw_request(port, data, timeout=10):
    """Sends bytes as they are; returns (status, parsed JSON body or raw bytes)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(data)
        chunks = []
        try:
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                chunks.append(chunk)
                if b"\r\n\r\n" in b"".join(chunks):
                    head, _, body = b"".join(chunks).partition(b"\r\n\r\n")
                    length = [l for l in head.split(b"\r\n") if l.lower().startswith(b"content-length:")]
                    if length and len(body) >= int(length[0].split(b":")[1]):
                        break
        except socket.timeout:
            pass
    response = b"".join(chunks)
    head, _, body = response.partition(b"\r\n\r\n")
    status = int(head.split(b" ")[1])
    OPENAPI.check_raw(data, status, head, body)
    try:
        body = json.loads(body)
    except ValueError:
        pass
    return status, body


class HostileRequestTest(DaemonTestCase):
    def test_malformed_and_hostile_requests(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        _, _, genome = d.get("/api/v1/jobs/%d/best" % job_id)
        json_type = {"Content-Type": "application/json"}
        deep = "[" * 5000 + "]" * 5000
        big = '{"name": "' + "x" * (1024 * 1024 + 10) + '"}'
        j = "/api/v1/jobs/%d" % job_id
        # (method, path, body, headers, status, code, field)
        cases = [
            ("GET", "/api/v1/nope", None, {}, 404, "not_found", None),
            ("GET", "/api/v2/jobs", None, {}, 404, "not_found", None),
            ("GET", "/api/v1/jobs/abc", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/0", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/-1", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/007", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/1e3", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/99999999999999999999999999", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/%201", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/1%00", None, {}, 400, "invalid_id", "id"),
            ("GET", "/api/v1/jobs/424242", None, {}, 404, "not_found", None),
            ("PUT", "/api/v1/jobs", "{}", json_type, 405, "method_not_allowed", None),
            ("PATCH", j, "{}", json_type, 405, "method_not_allowed", None),
            ("DELETE", "/api/v1/defaults", None, {}, 405, "method_not_allowed", None),
            ("POST", "/api/v1/jobs", "{}", {}, 415, "unsupported_media_type", "Content-Type"),
            ("POST", "/api/v1/jobs", "{}", {"Content-Type": "text/plain"}, 415,
             "unsupported_media_type", "Content-Type"),
            ("POST", "/api/v1/jobs", "{}", {"Content-Type": "application/jsonx"}, 415,
             "unsupported_media_type", "Content-Type"),
            ("POST", "/api/v1/jobs", "", json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", "{", json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", "[]", json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", "null", json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", '{"runs": 1} trailing', json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", b'{"name": "\xff\xfe"}', json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", deep, json_type, 400, "invalid_json", None),
            ("POST", "/api/v1/jobs", big, json_type, 413, "body_too_large", "Content-Length"),
            ("POST", "/api/v1/jobs", '{"ga": {"population": 1}}', json_type, 400, "invalid_config",
             "ga.population"),
            ("POST", "/api/v1/jobs", '{"bogus": 1}', json_type, 400, "invalid_config", "bogus"),
            ("POST", "/api/v1/jobs", '{"runs": "10"}', json_type, 400, "invalid_config", "runs"),
            ("POST", "/api/v1/jobs", '{"runs": 2.5}', json_type, 400, "invalid_config", "runs"),
            ("POST", "/api/v1/jobs", '{"seed": -1}', json_type, 400, "invalid_config", "seed"),
            ("POST", "/api/v1/jobs", '{"ga": {"population": 100000}, "runs": 1000}', json_type,
             400, "invalid_config", None),
            ("POST", "/api/v1/jobs", '{"world": {"layout": ["H0", "X0"]}}', json_type, 400,
             "invalid_config", None),
            ("POST", "/api/v1/jobs", '{"ga": []}', json_type, 400, "invalid_config", "ga"),
            ("POST", "/api/v1/jobs", '{"optimiser": {"kind": "pso"}}', json_type, 400,
             "invalid_config", "optimiser.kind"),
            ("POST", "/api/v1/jobs", '{"optimiser": {"kind": "snes", "sigma": -1}}', json_type,
             400, "invalid_config", "optimiser.sigma"),
            ("POST", "/api/v1/jobs", "{}", dict(json_type, **{"Idempotency-Key": "k" * 300}), 400,
             "invalid_parameter", "Idempotency-Key"),
            ("GET", "/api/v1/jobs?limit=0", None, {}, 400, "invalid_parameter", "limit"),
            ("GET", "/api/v1/jobs?limit=abc", None, {}, 400, "invalid_parameter", "limit"),
            ("GET", "/api/v1/jobs?limit=101", None, {}, 400, "invalid_parameter", "limit"),
            ("GET", "/api/v1/jobs?status=bogus", None, {}, 400, "invalid_parameter", "status"),
            ("GET", "/api/v1/jobs?before=-5", None, {}, 400, "invalid_parameter", "before"),
            # Issue 26: a query parameter the list does not take is named, not ignored.
            ("GET", "/api/v1/jobs?stauts=failed", None, {}, 400, "invalid_parameter", "stauts"),
            ("GET", "/api/v1/jobs?limit=5&tga=x", None, {}, 400, "invalid_parameter", "tga"),
            ("GET", "/api/v1/jobs?view=brief", None, {}, 400, "invalid_parameter", "view"),
            ("GET", "/api/v1/jobs?study=0", None, {}, 400, "invalid_parameter", "study"),
            ("GET", j + "/stats?run=x", None, {}, 400, "invalid_parameter", "run"),
            ("GET", j + "/stats?after=1.5", None, {}, 400, "invalid_parameter", "after"),
            ("GET", j + "/runs/99/best", None, {}, 404, "not_found", "run"),
            # A run the job does not have: 404 like runs/{run}/best, not an empty page.
            ("GET", j + "/stats?run=2", None, {}, 404, "not_found", "run"),
            # cancel takes no body; one sent anyway must say application/json.
            ("POST", j + "/cancel", "x", {"Content-Type": "text/plain"}, 415,
             "unsupported_media_type", "Content-Type"),
            ("GET", j + "/stats?run=99", None, {}, 404, "not_found", "run"),
            ("GET", j + "/runs/x/best", None, {}, 400, "invalid_id", "run"),
            ("GET", j + "/events", None, {"Last-Event-ID": "abc"}, 400, "invalid_parameter",
             "Last-Event-ID"),
            ("GET", "/api/v1/jobs/424242/events", None, {}, 404, "not_found", None),
            ("GET", "/api/v1/jobs/424242/best", None, {}, 404, "not_found", None),
            ("POST", "/api/v1/jobs/424242/cancel", None, {}, 404, "not_found", None),
            ("DELETE", "/api/v1/jobs/424242", None, {}, 404, "not_found", None),
            ("POST", "/api/v1/evaluate", "{}", json_type, 400, "invalid_genome", "genome"),
            ("POST", "/api/v1/evaluate", '{"genome": 5}', json_type, 400, "invalid_genome", "genome"),
            ("POST", "/api/v1/evaluate",
             json.dumps({"genome": dict(genome, genes=[0.5, 1.5])}), json_type, 400,
             "invalid_genome", None),
            ("POST", "/api/v1/evaluate",
             json.dumps({"genome": genome, "config": {"ga": {"population": 1}}}), json_type, 400,
             "invalid_config", "config.ga.population"),
            ("POST", "/api/v1/evaluate",
             json.dumps({"genome": genome, "config": {"network": {"hidden": 30}}}), json_type, 400,
             "invalid_genome", "genome.network"),
            # The genome's sizes, but activations per layer that are not its "linear".
            ("POST", "/api/v1/evaluate",
             json.dumps({"genome": genome, "config": {"network": {
                 "activation": ["tanh", "linear"]}}}), json_type, 400,
             "invalid_genome", "genome.network"),
            ("POST", "/api/v1/evaluate",
             json.dumps({"genome": genome, "config": {"network": {
                 "activation": ["tanh", "linear", "relu"]}}}), json_type, 400,
             "invalid_config", "config.network.activation"),
            ("POST", "/api/v1/evaluate", json.dumps({"genome": genome, "extra": 1}), json_type, 400,
             "invalid_json", "extra"),
            ("GET", "/nothing-here.js", None, {}, 404, "not_found", None),
            ("POST", "/livez", None, {}, 405, "method_not_allowed", None),
        ]
        self.assertGreaterEqual(len(cases), 25)
        for method, path, body, headers, status, code, field in cases:
            with self.subTest(method=method, path=path[:60], body=str(body)[:60]):
                self.assertError(d.request(method, path, body=body, headers=headers), status, code,
                                 field)

        # Below HTTP's surface: malformed requests written to the socket as they are.
        # (bytes, status, seconds allowed). A Content-Length that lies is waited for until the
        # transport's read timeout (5 s), which bounds what a slow client can hold.
        # The problem's field, where one header is to blame: the declared size of a body over
        # the limit (413), the chunked encoding (411).
        raw_fields = {413: "Content-Length", 411: "Transfer-Encoding"}
        raw_cases = [
            (b"HELLO\r\n\r\n", 400, 3),
            (b"GET /" + b"a" * 9000 + b" HTTP/1.1\r\nHost: x\r\n\r\n", 414, 3),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nX-Big: " + b"b" * 9000 + b"\r\n\r\n", 400, 3),
            (b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             b"Content-Length: 99999999999\r\n\r\n{}", 413, 8),
            (b"GET /../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n", 404, 3),
            # No Content-Length: answered at once, not after waiting for a body.
            (b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\r\n",
             400, 3),
            (b"POST /api/v1/jobs/424242/cancel HTTP/1.1\r\nHost: x\r\n\r\n", 404, 3),
            # Chunked bodies escape the size limit in this HTTP library: refused.
            (b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             b"Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n", 411, 3),
        ]
        for data, status, seconds in raw_cases:
            with self.subTest(raw=data[:50]):
                t0 = time.time()
                got, body = raw_request(d.port, data)
                self.assertLess(time.time() - t0, seconds)
                self.assertEqual(got, status, body)
                self.assertIsInstance(body, dict, body)
                self.assertIn("code", body)
                if status in raw_fields:
                    self.assertEqual(body.get("field"), raw_fields[status], body)

        # Still serving, and still right.
        self.assertEqual(d.get("/livez")[0], 200)
        self.assertEqual(d.get("/readyz")[0], 200)
        again = d.submit(SMALL_JOB)
        self.assertEqual(d.wait_job(again)["status"], "completed")
        self.assertEqual(outcome(d.all_stats(again)), outcome(d.all_stats(job_id)))
        self.assertIsNone(d.proc.poll())


class CrashTest(DaemonTestCase):
    def interrupt_repeatedly(self, job, how, thresholds):
        """Submits `job`, interrupts the daemon each time the furthest run passes a threshold,
        restarts it on the same database, and returns (daemon, job id, interruptions that hit a
        running job)."""
        d = self.daemon().start()
        job_id = d.submit(job)
        hits = 0
        for threshold in thresholds:
            deadline = time.time() + 60
            while True:
                j = d.job(job_id)
                if j["status"] in ("completed", "failed", "cancelled"):
                    break
                if max(r["generation"] for r in j["runs"]) >= threshold:
                    break
                self.assertLess(time.time(), deadline)
                time.sleep(0.01)
            if how == "kill":
                d.kill9()
            else:
                code, seconds = d.terminate()
                self.assertEqual(code, 0, d.output())
                self.assertLess(seconds, 10)
                self.assertIn("stopped", d.output())
            with sqlite3.connect(d.db) as db:
                status = db.execute("SELECT status FROM jobs WHERE id = ?", (job_id,)).fetchone()[0]
                if how == "term":
                    # A clean stop leaves every unfinished run queued with a checkpoint at the
                    # last stored generation.
                    rows = db.execute(
                        "SELECT r.status, r.generation, c.generation FROM runs r LEFT JOIN "
                        "checkpoints c USING (job_id, run) WHERE r.job_id = ?", (job_id,)).fetchall()
                    for run_status, generation, checkpoint in rows:
                        self.assertIn(run_status, ("queued", "completed"), rows)
                        if run_status == "queued" and generation > 0:
                            self.assertEqual(checkpoint, generation, rows)
            if status == "running":
                hits += 1
            d.start()
        d.wait_job(job_id, timeout=180)
        return d, job_id, hits

    def test_kill9_repeatedly_gives_the_uninterrupted_result(self):
        reference = train(self.workdir, CRASH_JOB)
        d, job_id, hits = self.interrupt_repeatedly(CRASH_JOB, "kill", [40, 90, 150, 220])
        self.assertGreaterEqual(hits, 3, "the kills should land while the job runs")
        self.assertIn("resumes after generation", d.output())
        self.assertEqual(d.job(job_id)["status"], "completed")
        self.assertSameResult(d, job_id, reference)
        # An uninterrupted daemon agrees too.
        clean = self.daemon("clean.db").start()
        clean_id = clean.submit(CRASH_JOB)
        clean.wait_job(clean_id)
        self.assertSameResult(clean, clean_id, reference)

    def test_kill9_an_optimiser_job_gives_the_uninterrupted_result(self):
        # The optimiser's own state (here sep-CMA-ES's mean, paths and variances) goes through
        # the checkpoints in SQLite too.
        job = dict(CRASH_JOB, name="sep", optimiser={"kind": "sep_cma_es", "population": 300})
        reference = train(self.workdir, job)
        d, job_id, hits = self.interrupt_repeatedly(job, "kill", [40, 90, 150, 220])
        self.assertGreaterEqual(hits, 2, "the kills should land while the job runs")
        self.assertEqual(d.job(job_id)["config"]["optimiser"],
                         {"kind": "sep_cma_es", "population": 300, "sigma": 0.5})
        self.assertSameResult(d, job_id, reference)

    def test_kill9_lockstep_job(self):
        reference = train(self.workdir, LOCKSTEP_JOB)
        d, job_id, hits = self.interrupt_repeatedly(LOCKSTEP_JOB, "kill", [30, 80, 140])
        self.assertGreaterEqual(hits, 2)
        self.assertSameResult(d, job_id, reference)

    def test_sigterm_with_open_streams_and_a_running_job(self):
        d = self.daemon().start()
        job_id = d.submit(LONG_JOB)
        d.wait_job(job_id, statuses=("running",))
        conns = []
        for _ in range(3):
            conns.append(open_stream(d, job_id, timeout=20)[0])
        idle = http.client.HTTPConnection("127.0.0.1", d.port, timeout=20)  # a keep-alive client
        idle.request("GET", "/livez")
        idle.getresponse().read()
        code, seconds = d.terminate()
        self.assertEqual(code, 0, d.output())
        self.assertLess(seconds, 10)
        for c in conns + [idle]:
            c.close()
        d.start()
        self.assertEqual(d.job(job_id)["status"], "running")
        self.assertEqual(d.post("/api/v1/jobs/%d/cancel" % job_id)[0], 200)

    def test_sigterm_checkpoints_and_resumes(self):
        reference = train(self.workdir, CRASH_JOB)
        d, job_id, hits = self.interrupt_repeatedly(CRASH_JOB, "term", [50, 130])
        self.assertGreaterEqual(hits, 2)
        self.assertSameResult(d, job_id, reference)


class WorldsTest(DaemonTestCase):
    interrupt_repeatedly = CrashTest.interrupt_repeatedly

    def test_test_worlds_and_slips_survive_kill9_and_match_alad_train(self):
        reference = train(self.workdir, WORLDS_JOB)
        d, job_id, hits = self.interrupt_repeatedly(WORLDS_JOB, "kill", [20, 60])
        self.assertGreaterEqual(hits, 1)
        self.assertSameResult(d, job_id, reference)
        stats = d.all_stats(job_id)
        self.assertTrue(all(0 <= s["test_survived"] <= 1 and s["test_mean"] >= 1 for s in stats))
        job = d.job(job_id)
        self.assertEqual(len(job["config"]["worlds"]), 4)  # the generated layouts, shown
        self.assertEqual(len(job["config"]["test_worlds"]), 6)
        self.assertEqual(job["config"]["agent"]["start"], "random")
        status, _, life = d.get("/api/v1/jobs/%d/best/life?test=1&world=5" % job_id)
        self.assertEqual(status, 200, life)
        self.assertEqual(len(life["steps"]), life["age"])
        self.assertError(d.get("/api/v1/jobs/%d/best/life?world=4" % job_id), 400,
                         "invalid_parameter", "world")
        status, _, best = d.get("/api/v1/jobs/%d/best" % job_id)
        genome = {k: v for k, v in best.items() if k not in ("job", "run", "generation")}
        status, _, lives = d.post("/api/v1/evaluate", {
            "genome": genome, "worlds": [{"layout": ["H0E"]}, {"generate": {"count": 2}}]})
        self.assertEqual(status, 200, lives)
        self.assertEqual([l["world"] for l in lives["lives"]], [0, 1, 2])
        self.assertError(d.post("/api/v1/evaluate", {
            "genome": genome, "worlds": [{"generate": {"homes": 0}}]}), 400, "invalid_config",
            "config.worlds[0].generate.homes")


class GenomeWhereFoundTest(DaemonTestCase):
    """A genome file carries its agent (senses among it) and worlds: saved from /best, it lives
    with `alad evaluate --genome` alone and with POST /api/v1/evaluate {"genome"} alone exactly
    as /best/life lives it, in a bounded job with several worlds and senses."""

    JOB = {"name": "where-found", "runs": 1, "seed": 5,
           "ga": {"population": 60, "max_generations": 15},
           "agent": {"senses": ["cell", "drive", "neighbours"]},
           "network": {"hidden": 8, "context": 2},
           "worlds": [{"layout": ["H0E0", "0000", "E00H"], "topology": "bounded"},
                      {"generate": {"rows": 5, "cols": 5, "count": 2, "seed": 9},
                       "topology": "bounded"}]}

    def test_best_saved_to_a_file_lives_where_it_was_found(self):
        d = self.daemon().start()
        job_id = d.submit(self.JOB)
        self.assertEqual(d.wait_job(job_id)["status"], "completed")
        status, _, best = d.get("/api/v1/jobs/%d/best" % job_id)
        self.assertEqual(status, 200, best)
        self.assertEqual(best["agent"]["senses"], ["cell", "neighbours", "drive"])
        self.assertEqual(len(best["worlds"]), 3)  # the listed world and the two generated
        ages = []
        for w in range(3):
            status, _, life = d.get("/api/v1/jobs/%d/best/life?world=%d" % (job_id, w))
            self.assertEqual(status, 200, life)
            ages.append(life["age"])
        path = os.path.join(self.workdir, "best.json")
        with open(path, "w") as f:
            json.dump(best, f)
        cli = subprocess.run([ALAD, "evaluate", "--genome", path, "--json"], capture_output=True,
                             text=True, timeout=60)
        self.assertEqual(cli.returncode, 0, cli.stderr)
        self.assertEqual([l["age"] for l in json.loads(cli.stdout)["lives"]], ages)
        status, _, lives = d.post("/api/v1/evaluate", {"genome": best})
        self.assertEqual(status, 200, lives)
        self.assertEqual([l["age"] for l in lives["lives"]], ages)
        self.assertEqual(lives["lives"][0]["inputs"][5], "north_home")
        # Lived in the Table 1 world instead (a genome written without its world), a life
        # would be another: the bounded worlds are what made these ages.
        bare = {k: v for k, v in best.items() if k not in ("worlds", "test_worlds")}
        status, _, other = d.post("/api/v1/evaluate", {"genome": bare})
        self.assertEqual(status, 200, other)
        self.assertIn("age", other)
        # A configuration whose agent senses otherwise is refused, naming the field.
        self.assertError(d.post("/api/v1/evaluate", {"genome": best, "config": {
            "agent": {"senses": ["cell", "drive", "neighbours", "smell"]},
            "network": {"hidden": 8, "context": 2}}}), 400, "invalid_genome",
            "genome.agent.senses")


class CeilingTest(DaemonTestCase):
    """GET /api/v1/jobs/{id}/ceiling: worlds whose ceiling is known by hand, and a big set."""

    # The paper's costs: both levels last 10 steps, and the only energy cell is 4 or 5 steps
    # from home on a ring. At 4 (a ring of 9) the agent eats at step 4 and is home at step 8; at
    # 5 (a ring of 11, 5 steps either way) it would come home at step 10, its maintenance gone.
    CEILING_JOB = {"name": "ceiling", "runs": 1, "ga": {"population": 10, "max_generations": 2},
                   "worlds": [{"layout": ["H000E000000"]}, {"layout": ["H000000E000"]}],
                   "test_worlds": [{"layout": ["H000E0000"]}, {"layout": ["H0000E00000"]}]}

    def test_known_worlds_errors_and_a_kept_answer(self):
        d = self.daemon().start()
        job_id = d.submit(self.CEILING_JOB)
        status, _, ceiling = d.get("/api/v1/jobs/%d/ceiling" % job_id)
        self.assertEqual(status, 200, ceiling)
        # Rings of two sizes: no blind bound.
        self.assertEqual(ceiling, {"set": "test", "worlds": 2, "max_age": 500, "survivable": 1,
                                   "fraction": 0.5, "for_ever": 1, "undecided": 0,
                                   "blind": None})
        self.assertEqual(d.get("/api/v1/jobs/%d/ceiling?worlds=test" % job_id)[2], ceiling)
        # Training: energy 4 steps east of home, or 4 steps west, on one ring of 11. Knowing the
        # world, both live. A blind agent takes one path in both until it finds energy: once it
        # finds one (step 4 at the soonest, or after resting at home), the other cell is 7 steps
        # further round and its energy is gone before it gets there.
        status, _, training = d.get("/api/v1/jobs/%d/ceiling?worlds=training" % job_id)
        self.assertEqual(status, 200, training)
        self.assertEqual(training, {"set": "training", "worlds": 2, "max_age": 500,
                                    "survivable": 2, "fraction": 1.0, "for_ever": 2,
                                    "undecided": 0,
                                    "blind": {"survivable": 1, "fraction": 0.5, "decided": True}})
        self.assertError(d.get("/api/v1/jobs/%d/ceiling?worlds=held-out" % job_id), 400,
                         "invalid_parameter", "worlds")
        self.assertError(d.get("/api/v1/jobs/%d/ceiling?worlds=" % job_id), 400,
                         "invalid_parameter", "worlds")
        self.assertError(d.get("/api/v1/jobs/%d/ceiling" % (job_id + 100)), 404, "not_found")
        self.assertError(d.get("/api/v1/jobs/0/ceiling"), 400, "invalid_id")
        # A job without test worlds: its test ceiling is refused, its training one answered.
        plain = d.submit({"runs": 1, "ga": {"population": 10, "max_generations": 2}})
        self.assertError(d.get("/api/v1/jobs/%d/ceiling" % plain), 400, "invalid_parameter",
                         "worlds")
        status, _, table1 = d.get("/api/v1/jobs/%d/ceiling?worlds=training" % plain)
        self.assertEqual(status, 200, table1)
        self.assertEqual((table1["worlds"], table1["survivable"], table1["for_ever"]), (1, 1, 1))
        self.assertEqual(table1["blind"]["survivable"], 1)  # one world: its path is known

        # 200 random 10x10 worlds: the same figures as `alad worlds --bound`, searched once.
        big = {"runs": 1, "ga": {"population": 10, "max_generations": 2},
               "test_worlds": [{"generate": {"rows": 10, "cols": 10, "homes": 1, "energy": 2,
                                             "count": 200, "seed": 99}}]}
        path = os.path.join(self.workdir, "big.json")
        with open(path, "w") as f:
            json.dump(big, f)
        cli = subprocess.run([ALAD, "worlds", "--config", path, "--test", "--bound", "--json"],
                             capture_output=True, text=True, check=True)
        expected = json.loads(cli.stdout)
        big_id = d.submit(big)
        t0 = time.perf_counter()
        # The first answer is the search (seconds for 200 10x10 worlds, more on a loaded machine).
        status, _, first = d.get("/api/v1/jobs/%d/ceiling" % big_id, timeout=180)
        searched = time.perf_counter() - t0
        self.assertEqual(status, 200, first)
        self.assertEqual((first["worlds"], first["survivable"], first["for_ever"],
                          first["undecided"], first["fraction"]),
                         (200, expected["survivable"], expected["for_ever"],
                          expected["undecided"], expected["survivable_fraction"]))
        self.assertEqual(first["blind"], {k: expected["blind"][k]
                                          for k in ("survivable", "fraction", "decided")})
        self.assertGreater(first["survivable"], 0)
        self.assertLess(first["survivable"], 200)
        # Kept: five more answers, the same, take less time together than the one search.
        t0 = time.perf_counter()
        for _ in range(5):
            self.assertEqual(d.get("/api/v1/jobs/%d/ceiling" % big_id)[2], first)
        self.assertLess(time.perf_counter() - t0, searched)
        # A deleted job's answer is not served from memory.
        d.wait_job(big_id)
        status, _, _ = d.request("DELETE", "/api/v1/jobs/%d" % big_id)
        self.assertEqual(status, 204)
        self.assertError(d.get("/api/v1/jobs/%d/ceiling" % big_id), 404, "not_found")


class DatabaseTest(DaemonTestCase):
    def refused(self, path, word):
        before = sha256(path)
        r = subprocess.run([ALAD, "serve", "--db", path, "--port", str(free_port())],
                           capture_output=True, timeout=20)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(word, r.stderr.decode())
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertEqual(sha256(path), before, "the refused file was modified")
        for suffix in ("-wal", "-shm", "-journal"):
            self.assertFalse(os.path.exists(path + suffix), suffix)

    def test_garbage_file_refused_untouched(self):
        path = os.path.join(self.workdir, "garbage.db")
        with open(path, "wb") as f:
            f.write(os.urandom(8192))
        self.refused(path, "not an ALA database")

    def test_text_file_refused_untouched(self):
        path = os.path.join(self.workdir, "notes.db")
        with open(path, "w") as f:
            f.write("these are my notes, not a database\n" * 50)
        self.refused(path, "not an ALA database")

    def test_other_sqlite_database_refused_untouched(self):
        path = os.path.join(self.workdir, "other.db")
        with sqlite3.connect(path) as db:
            db.execute("CREATE TABLE accounts (id INTEGER PRIMARY KEY, owner TEXT)")
            db.execute("INSERT INTO accounts (owner) VALUES ('alice')")
        self.refused(path, "not an ALA database")

    def test_damaged_ala_database_refused_untouched(self):
        d = self.daemon("damaged.db").start()
        d.wait_job(d.submit(SMALL_JOB))
        d.stop()
        with open(d.db, "r+b") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(4096 * 2)
            f.write(os.urandom(min(16384, size - 8192)))
        self.refused(d.db, "damaged")

    def test_newer_schema_refused_untouched(self):
        d = self.daemon("newer.db").start()
        d.wait_job(d.submit(SMALL_JOB))
        d.stop()
        with sqlite3.connect(d.db) as db:
            db.execute("PRAGMA user_version = 999")
        db.close()
        self.refused(d.db, "newer")

    def test_one_daemon_per_database(self):
        d = self.daemon().start()
        r = subprocess.run([ALAD, "serve", "--db", d.db, "--port", str(free_port())],
                           capture_output=True, timeout=20)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(b"another alad serve", r.stderr)
        self.assertEqual(d.get("/readyz")[0], 200)

    def test_existing_database_kept_across_restarts(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        stats = d.all_stats(job_id)
        d.stop()
        d.start()
        self.assertEqual(d.job(job_id)["status"], "completed")
        self.assertEqual(d.all_stats(job_id), stats)
        with sqlite3.connect(d.db) as db:
            self.assertEqual(db.execute("PRAGMA journal_mode").fetchone()[0], "wal")
            # The schema version is the number of the newest migration file.
            newest = max(int(f.name[:4]) for f in (ROOT / "migrations").glob("[0-9]*_*.sql"))
            self.assertEqual(db.execute("PRAGMA user_version").fetchone()[0], newest)
            self.assertEqual(db.execute("PRAGMA application_id").fetchone()[0], 0x414C4144)


class OpenApiTest(DaemonTestCase):
    def test_serves_the_spec_it_was_built_with(self):
        d = self.daemon(token="t0ken", env={"ALA_TOKEN": "t0ken"}).start()
        status, headers, served = d.get("/api/v1/openapi.json")
        self.assertEqual(status, 200)
        self.assertEqual(headers["Content-Type"], "application/json")
        self.assertEqual(served, OPENAPI.spec)  # docs/openapi.yaml, parsed here by PyYAML
        self.assertError(d.get("/api/v1/openapi.json", auth=False), 401, "unauthorized")
        version = subprocess.run([ALAD, "--version"], capture_output=True, text=True)
        self.assertEqual(version.returncode, 0, version.stderr)
        self.assertEqual(version.stdout.split()[1], served["info"]["version"])


class OperatorsTest(DaemonTestCase):
    """What operators rely on: the build, request ids, transport refusals counted, histograms."""

    def test_version_build_info_request_ids_refusals_and_histograms(self):
        d = self.daemon().start()
        status, _, version = d.get("/api/v1/version")
        self.assertEqual(status, 200, version)
        cli = subprocess.run([ALAD, "--version"], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 0, cli.stderr)
        self.assertIn(version["version"], cli.stdout)
        self.assertIn(version["commit"], cli.stdout)

        # X-Request-Id: a client's own is kept, otherwise one is made, different each time.
        _, headers, _ = d.request("GET", "/livez", headers={"X-Request-Id": "abc-123"})
        self.assertEqual(headers["X-Request-Id"], "abc-123")
        ids = {d.get("/livez")[1]["X-Request-Id"] for _ in range(3)}
        self.assertEqual(len(ids), 3, ids)

        # Refused by the transport before any route, and counted.
        self.assertEqual(raw_request(d.port, b"BREW /livez HTTP/1.1\r\nHost: x\r\n\r\n")[0], 501)
        got, body = raw_request(d.port, b"BREW /livez HTTP/1.1\r\nHost: x\r\n\r\n")
        self.assertEqual((got, body["code"]), (501, "not_implemented"), body)
        self.assertEqual(raw_request(d.port, b"GET /" + b"a" * 9000 + b" HTTP/1.1\r\n\r\n")[0], 414)
        self.assertEqual(raw_request(
            d.port, b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n")[0], 411)
        self.assertEqual(raw_request(
            d.port, b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Content-Length: 99999999999\r\n\r\n{}")[0], 413)

        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        # Wall times to the microsecond.
        for run in d.job(job_id)["runs"]:
            self.assertGreater(run["wall_ms"], 0)
            self.assertEqual(run["wall_ms"], round(run["wall_ms"], 3), run)
            self.assertIsInstance(run["solved"], bool)  # a run's flag; a record's is a count
        text = d.get("/metrics")[2].decode()
        self.assertIn('ala_build_info{version="%s",commit="%s"} 1' % (
            version["version"], version["commit"]), text)
        self.assertIn('ala_http_refusals_total{code="not_implemented"} 2', text)
        self.assertIn('ala_http_refusals_total{code="uri_too_long"} 1', text)
        self.assertIn('ala_http_refusals_total{code="length_required"} 1', text)
        self.assertIn('ala_http_refusals_total{code="body_too_large"} 1', text)
        self.assertIn('ala_http_requests_total{method="POST",route="(transport)",code="411"} 1',
                      text)
        self.assertIn('ala_http_requests_total{method="POST",route="(transport)",code="413"} 1',
                      text)
        # The histograms: every /livez request so far is in the +Inf bucket (4 of them), and
        # each of the job's 80 generations was one step of a unit (2 runs, 40 generations).
        self.assertIn('ala_http_request_duration_seconds_bucket{route="/livez",le="+Inf"} 4',
                      text)
        self.assertIn('ala_http_request_duration_seconds_count{route="/livez"} 4', text)
        steps = re.search(r"^ala_generation_duration_seconds_count (\d+)$", text, re.M)
        self.assertIsNotNone(steps, text)
        self.assertIn(int(steps.group(1)), (40, 80))  # lockstep: 40 steps; one unit per run: 80
        self.assertIn('ala_generation_duration_seconds_bucket{le="+Inf"} %s' % steps.group(1),
                      text)


class LogTest(DaemonTestCase):
    def test_json_logs_in_utc_with_an_access_log_at_debug(self):
        d = self.daemon(extra=["--log-format", "json", "--log-level", "debug"]).start()
        d.request("GET", "/livez", headers={"X-Request-Id": "probe-7"})
        self.assertEqual(d.get("/api/v1/jobs/424242")[0], 404)
        d.stop()
        lines = [json.loads(line) for line in d.output().splitlines() if line.strip()]
        self.assertTrue(lines)
        for line in lines:
            self.assertEqual(set(line), {"time", "level", "message"}, line)
            self.assertRegex(line["time"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$")
        access = [l for l in lines if "request_id=probe-7" in l["message"]]
        self.assertEqual(len(access), 1, lines)
        self.assertEqual(access[0]["level"], "debug")
        self.assertIn("access method=GET route=/livez status=200 bytes=", access[0]["message"])
        self.assertIn("latency_ms=", access[0]["message"])
        # A client error is the client's business: logged at debug, never above.
        missing = [l for l in lines if "/api/v1/jobs/424242 -> 404" in l["message"]]
        self.assertEqual([l["level"] for l in missing], ["debug"], lines)

    def test_text_logs_are_utc_and_4xx_stay_below_info(self):
        d = self.daemon().start()
        self.assertEqual(d.get("/api/v1/jobs/424242")[0], 404)
        d.stop()
        out = d.output()
        first = out.splitlines()[0]
        self.assertRegex(first, r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z info ")
        self.assertNotIn("424242", out)  # at info, a 404 is not logged

    def test_the_start_line_counts_its_workers_in_words(self):
        # Issue 26: "1 workers".
        # The count ends the parenthesis, or is followed by the dashboard's folder when the
        # source tree has a built web/dist.
        for threads, words in (("1", r"\(.*\b1 worker[,)]"), ("3", r"\(.*\b3 workers[,)]")):
            d = self.daemon(name="ala-%s.db" % threads, extra=["--threads", threads]).start()
            d.stop()
            self.assertRegex([l for l in d.output().splitlines() if "listening on" in l][0], words)


class StatsCursorTest(DaemonTestCase):
    def test_a_cursor_pages_through_a_whole_job(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)  # 2 runs of 40 generations: 80 records
        d.wait_job(job_id)
        everything = d.all_stats(job_id)
        self.assertEqual(len(everything), 80)
        for limit, pages_expected in ((7, 12), (40, 2)):
            seen, cursor, pages = [], None, 0
            while True:
                path = "/api/v1/jobs/%d/stats?limit=%d" % (job_id, limit)
                status, _, page = d.get(path + ("&cursor=" + cursor if cursor else ""))
                self.assertEqual(status, 200, page)
                seen += page["stats"]
                pages += 1
                cursor = page["next"]
                if cursor is None:
                    break
            self.assertEqual(pages, pages_expected)  # a full last page has no next page
            self.assertEqual(seen, everything)
        self.assertError(d.get("/api/v1/jobs/%d/stats?cursor=zz" % job_id), 400,
                         "invalid_parameter", "cursor")
        self.assertError(d.get("/api/v1/jobs/%d/stats?cursor=0.1&run=0" % job_id), 400,
                         "invalid_parameter", "cursor")


def raw_head(port, data, timeout=10):
    """Sends one request as bytes; returns the response head's header lines, as sent."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(data)
        got = b""
        while b"\r\n\r\n" not in got:
            chunk = s.recv(65536)
            if not chunk:
                break
            got += chunk
    return got.partition(b"\r\n\r\n")[0].decode("latin-1").split("\r\n")[1:]


class ConnectionHeaderTest(DaemonTestCase):
    def test_an_error_says_connection_close_once_and_no_keep_alive(self):
        # Issue 26: route errors carried "Connection: close" twice and a "Keep-Alive" header.
        d = self.daemon().start()
        requests = [b"GET /api/v1/jobs/999 HTTP/1.1\r\nHost: x\r\n\r\n",  # the route's 404
                    b"GET /api/v1/jobs?limit=0 HTTP/1.1\r\nHost: x\r\n\r\n",  # a 400
                    b"DELETE /api/v1/defaults HTTP/1.1\r\nHost: x\r\n\r\n",  # the router's 405
                    b"GET /nothing/here HTTP/1.1\r\nHost: x\r\n\r\n",  # no such file
                    b"GET /api/v1/jobs/999 HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"]
        for data in requests:
            with self.subTest(request=data.split(b"\r\n")[0]):
                names = [h.split(":")[0].lower() for h in raw_head(d.port, data)]
                self.assertEqual(names.count("connection"), 1, names)
                self.assertNotIn("keep-alive", names)
                self.assertIn("Connection: close", raw_head(d.port, data))
        # A success keeps the connection, and says nothing of closing it.
        head = raw_head(d.port, b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n")
        self.assertEqual([h for h in head if h.lower().startswith("connection")], [])
        head = raw_head(d.port, b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        self.assertEqual([h for h in head if h.lower().startswith(("connection", "keep-alive"))],
                         ["Connection: close"])


class EtagTest(DaemonTestCase):
    def test_genomes_and_the_spec_answer_304_while_their_etag_holds(self):
        # Issue 26: finished genomes and the spec had neither ETag nor Cache-Control.
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        for path in ("/api/v1/jobs/%d/best" % job_id, "/api/v1/jobs/%d/runs/1/best" % job_id,
                     "/api/v1/openapi.json"):
            with self.subTest(path=path):
                status, headers, body = d.get(path)
                self.assertEqual(status, 200)
                tag = headers["ETag"]
                self.assertRegex(tag, r'^"[0-9a-f]{16}"$')
                self.assertEqual(headers["Cache-Control"], "no-cache")
                self.assertEqual(d.get(path)[1]["ETag"], tag)  # the same body, the same tag
                for condition in (tag, "W/" + tag, '"0000000000000000", ' + tag, "*"):
                    status, headers, body = d.get(path, headers={"If-None-Match": condition})
                    self.assertEqual(status, 304, condition)
                    self.assertEqual(body, b"")
                    self.assertEqual(headers["ETag"], tag)
                    self.assertNotIn("Content-Length", headers)
                status, _, again = d.get(path, headers={"If-None-Match": '"0000000000000000"'})
                self.assertEqual(status, 200)
        # Two runs' genomes differ, and so do their tags.
        tags = {d.get("/api/v1/jobs/%d/runs/%d/best" % (job_id, r))[1]["ETag"] for r in (0, 1)}
        self.assertEqual(len(tags), 2)


class DuplicateKeysTest(DaemonTestCase):
    def test_a_key_given_twice_in_one_object_is_refused_naming_it(self):
        # Issue 26: JSON lets the last of two equal keys win; a body with one is refused.
        d = self.daemon().start()
        json_type = {"Content-Type": "application/json"}
        cases = [
            ("/api/v1/jobs", '{"runs": 1, "runs": 50}', "runs"),
            ("/api/v1/jobs", '{"ga": {"population": 50, "max_generations": 3, "population": 9}}',
             "ga.population"),
            ("/api/v1/jobs", '{"worlds": [{"layout": ["HE"]}, {"layout": ["HE"], "layout": ["EH"]}]}',
             "worlds[1].layout"),
            ("/api/v1/evaluate", '{"genome": {}, "genome": {}}', "genome"),
            ("/api/v1/studies", '{"seeds": 2, "variants": {"a": {}, "a": {"runs": 1}}}',
             "variants.a"),
        ]
        for path, body, field in cases:
            with self.subTest(body=body):
                self.assertError(d.post(path, body, headers=json_type), 400, "invalid_json", field)
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])  # nothing was stored
        # The same key in two objects is no repetition.
        job = '{"runs": 1, "ga": {"population": 20, "max_generations": 2}, ' \
              '"worlds": [{"layout": ["HE"]}, {"layout": ["EH"]}]}'
        status, _, created = d.post("/api/v1/jobs", job, headers=json_type)
        self.assertEqual(status, 201, created)
        self.assertEqual(len(created["config"]["worlds"]), 2)


def csv_rows(body):
    """A CSV body: (header, rows), each row a dict; checks its CRLF line ends."""
    text = body.decode("utf-8")
    lines = text.split("\r\n")
    assert lines[-1] == "" and all("\n" not in l for l in lines), repr(text[:200])
    header = lines[0].split(",")
    return header, [dict(zip(header, l.split(","))) for l in lines[1:-1]]


class StatsCsvTest(DaemonTestCase):
    """Issue 26: the statistics as CSV from the API, the same as `alad train --csv` writes."""

    COLUMNS = ["run", "generation", "best", "mean", "min", "median", "std", "solved",
               "agent_steps", "elapsed_ms"]

    def assertSameNumbers(self, rows, records):
        self.assertEqual(len(rows), len(records))
        for row, record in zip(rows, records):
            for k, v in record.items():
                # Numbers as in the JSON: a whole age is an integer there too. The same double,
                # not the same digits: the daemon's writer (Grisu2) may print one digit more
                # than Python's shortest repr (0.032527999952435493 for 0.03252799995243549).
                want = json.loads(json.dumps(v) if k != "median" or v != int(v) else str(int(v)))
                got = json.loads(row[k])
                self.assertEqual((got, type(got)), (want, type(want)), (k, row, record))

    def test_a_job_as_csv(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        records = d.all_stats(job_id)
        status, headers, body = d.get("/api/v1/jobs/%d/stats?format=csv" % job_id)
        self.assertEqual(status, 200, body)
        self.assertEqual(headers["Content-Type"], "text/csv; charset=utf-8")
        self.assertEqual(headers["Content-Disposition"],
                         'attachment; filename="job-%d-stats.csv"' % job_id)
        header, rows = csv_rows(body)
        self.assertEqual(header, self.COLUMNS)
        self.assertSameNumbers(rows, records)
        for column in ("best", "min", "median"):  # whole ages are integers, the median too
            self.assertFalse([r for r in rows if r[column].endswith(".0")], column)
        # One run, after a generation.
        status, headers, body = d.get("/api/v1/jobs/%d/stats?format=csv&run=1&after=37" % job_id)
        self.assertEqual(headers["Content-Disposition"],
                         'attachment; filename="job-%d-run-1-stats.csv"' % job_id)
        _, rows = csv_rows(body)
        self.assertEqual([(r["run"], r["generation"]) for r in rows],
                         [("1", "38"), ("1", "39"), ("1", "40")])
        # `format=json` is the default; the rest is refused, naming the parameter.
        self.assertEqual(d.get("/api/v1/jobs/%d/stats?format=json&limit=10000" % job_id)[2],
                         {"stats": records, "next": None})
        stats = "/api/v1/jobs/%d/stats?format=" % job_id
        self.assertError(d.get(stats + "xml"), 400, "invalid_parameter", "format")
        self.assertError(d.get(stats + "csv&limit=5"), 400, "invalid_parameter", "limit")
        self.assertError(d.get(stats + "csv&cursor=0.1"), 400, "invalid_parameter", "cursor")
        self.assertError(d.get(stats + "csv&run=2"), 404, "not_found", "run")
        self.assertError(d.get("/api/v1/jobs/999/stats?format=csv"), 404, "not_found")

        # `alad train --csv` on the same job writes the same table (but the wall-clock column).
        out = os.path.join(self.workdir, "train")
        config = os.path.join(self.workdir, "job.json")
        with open(config, "w") as f:
            json.dump(SMALL_JOB, f)
        result = subprocess.run([ALAD, "train", "--config", config, "--out", out, "--csv", "-q"],
                                capture_output=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "stats.csv"), "rb") as f:
            trained_header, trained = csv_rows(f.read())
        self.assertEqual(trained_header, self.COLUMNS)
        _, served = csv_rows(d.get("/api/v1/jobs/%d/stats?format=csv" % job_id)[2])

        def key(r):
            return int(r["run"]), int(r["generation"])

        def without_time(rows):
            return sorted(({k: v for k, v in r.items() if k != "elapsed_ms"} for r in rows),
                          key=key)
        self.assertEqual(without_time(trained), without_time(served))

    def test_a_job_with_test_worlds_has_their_columns(self):
        d = self.daemon().start()
        job = {"runs": 1, "seed": 2, "ga": {"population": 30, "max_generations": 8},
               "test_worlds": [{"generate": {"count": 2, "seed": 4}}]}
        job_id = d.submit(job)
        d.wait_job(job_id)
        header, rows = csv_rows(d.get("/api/v1/jobs/%d/stats?format=csv" % job_id)[2])
        self.assertEqual(header, self.COLUMNS + ["test_mean", "test_survived"])
        self.assertSameNumbers(rows, d.all_stats(job_id))


def main():
    global ALAD
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

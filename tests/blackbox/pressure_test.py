#!/usr/bin/env python3
"""Black-box tests of `alad serve` under pressure: slow and idle clients, open event streams, a
taken port, a burst of submissions, pipelining, a bad disk. The real binary on loopback, with a
fresh database each time; Python 3 standard library only. Every wait is bounded.

    python3 pressure_test.py --alad build/server/alad [-v] [TestName ...]

Throughput (requests per second, generations trained under API load) is measured by
scripts/bench-http, never here.
"""

import http.client
import json
import os
import resource
import select
import selectors
import socket
import sqlite3
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import daemon_test as base  # noqa: E402  (the Daemon helper and the shared jobs)

from daemon_test import DaemonTestCase, free_port, LONG_JOB  # noqa: E402

TINY_JOB = {"runs": 1, "ga": {"population": 10, "max_generations": 2}}


def raise_file_limit(n):
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft < n:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(n, hard), hard))


def timed(port, method, path, body=None, headers=None):
    """One request on a fresh connection: (seconds, status)."""
    t0 = time.perf_counter()
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    try:
        c.request(method, path, body=body, headers=headers or {})
        r = c.getresponse()
        r.read()
        return time.perf_counter() - t0, r.status
    finally:
        c.close()


def percentile(values, p):
    s = sorted(values)
    return s[min(len(s) - 1, max(0, int(round(p / 100.0 * len(s) + 0.5)) - 1))]


def read_response(sock, timeout):
    """Reads until the server closes or `timeout`; returns the bytes and whether it closed."""
    sock.settimeout(timeout)
    data = b""
    deadline = time.time() + timeout
    try:
        while time.time() < deadline:
            chunk = sock.recv(65536)
            if not chunk:
                return data, True
            data += chunk
    except socket.timeout:
        pass
    except ConnectionResetError:
        return data, True
    return data, False


class SlowClients:
    """`n` connections that send a request head one header line every `interval` seconds."""

    def __init__(self, port, n, interval=1.0):
        self.socks = []
        for _ in range(n):
            s = socket.create_connection(("127.0.0.1", port), timeout=10)
            s.sendall(b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n")
            self.socks.append(s)
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self.drip, args=(interval,), daemon=True)
        self.thread.start()

    def drip(self, interval):
        line = 0
        while not self.stopping.wait(interval):
            line += 1
            for s in self.socks:
                try:
                    s.sendall(b"X-Slow-%d: y\r\n" % line)
                except OSError:
                    pass

    def close(self):
        self.stopping.set()
        self.thread.join()
        for s in self.socks:
            s.close()


class Streams:
    """`n` event streams of one job, read (and thrown away) by one thread, as browsers would."""

    def __init__(self, port, job_id, n):
        self.selector = selectors.DefaultSelector()
        self.socks = []
        self.heads = {}
        for _ in range(n):
            s = socket.create_connection(("127.0.0.1", port), timeout=10)
            s.sendall(b"GET /api/v1/jobs/%d/events HTTP/1.1\r\nHost: x\r\n\r\n" % job_id)
            s.setblocking(False)
            self.socks.append(s)
            self.heads[s] = b""
            self.selector.register(s, selectors.EVENT_READ)
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        while not self.stopping.is_set():
            for key, _ in self.selector.select(0.1):
                try:
                    data = key.fileobj.recv(65536)
                except (BlockingIOError, ConnectionResetError):
                    continue
                if not data:
                    self.selector.unregister(key.fileobj)
                    continue
                if len(self.heads[key.fileobj]) < 12:
                    self.heads[key.fileobj] += data[:12]

    def accepted(self):
        return sum(1 for h in self.heads.values() if h.startswith(b"HTTP/1.1 200"))

    def close(self):
        self.stopping.set()
        self.thread.join()
        for s in self.socks:
            s.close()


class LoadTest(DaemonTestCase):
    def test_slow_clients_and_streams_do_not_hold_the_api_then_sigterm(self):
        raise_file_limit(4096)
        d = self.daemon(extra=["--request-timeout", "8"]).start()
        job_id = d.submit(LONG_JOB)
        d.wait_job(job_id, statuses=("running",))
        streams = Streams(d.port, job_id, 32)
        slow = SlowClients(d.port, 200)
        # Past the stream cap: refused at once, and closed by the server though the client
        # keeps its socket.
        extra = []
        deadline = time.time() + 10
        while streams.accepted() < 32:
            self.assertLess(time.time(), deadline, "the 32 streams were not all accepted")
            time.sleep(0.05)
        for _ in range(50):
            s = socket.create_connection(("127.0.0.1", d.port), timeout=10)
            s.sendall(b"GET /api/v1/jobs/%d/events HTTP/1.1\r\nHost: x\r\n\r\n" % job_id)
            extra.append(s)
        try:
            livez = [timed(d.port, "GET", "/livez") for _ in range(200)]
            jobs = [timed(d.port, "GET", "/api/v1/jobs") for _ in range(20)]
            self.assertEqual({s for _, s in livez}, {200})
            self.assertEqual({s for _, s in jobs}, {200})
            live = [t for t, _ in livez]
            listing = [t for t, _ in jobs]
            sys.stderr.write("\n  200 slow clients + 32 streams: /livez p50 %.1f ms p99 %.1f ms; "
                             "GET /api/v1/jobs p50 %.1f ms max %.1f ms\n" % (
                                 1000 * percentile(live, 50), 1000 * percentile(live, 99),
                                 1000 * percentile(listing, 50), 1000 * max(listing)))
            self.assertLess(percentile(live, 99), 0.100)
            self.assertLess(max(listing), 0.250)
            for s in extra:
                data, closed = read_response(s, 5)
                self.assertTrue(data.startswith(b"HTTP/1.1 503"), data[:80])
                self.assertIn(b"too_many_streams", data)
                self.assertTrue(closed, "a refused stream was left open")
            # The slow clients are answered 408 once their request deadline passes, and closed.
            for s in slow.socks[:20]:
                data, closed = read_response(s, 12)
                self.assertTrue(data.startswith(b"HTTP/1.1 408"), data[:80])
                self.assertTrue(closed)
        finally:
            for s in extra:
                s.close()
            slow.close()
        self.assertEqual(streams.accepted(), 32)

        # SIGTERM under the same load: out within 10 s, every unfinished run checkpointed.
        slow = SlowClients(d.port, 200)
        try:
            code, seconds = d.terminate()
        finally:
            slow.close()
            streams.close()
        sys.stderr.write("  SIGTERM under load: exit %d after %.2f s\n" % (code, seconds))
        self.assertEqual(code, 0, d.output())
        self.assertLess(seconds, 10)
        with sqlite3.connect(d.db) as db:
            rows = db.execute("SELECT r.status, r.generation, c.generation FROM runs r LEFT JOIN "
                              "checkpoints c USING (job_id, run) WHERE r.job_id = ?",
                              (job_id,)).fetchall()
        self.assertEqual(len(rows), LONG_JOB["runs"])
        for status, generation, checkpoint in rows:
            self.assertEqual(status, "queued", rows)
            self.assertGreater(generation, 0, rows)
            self.assertEqual(checkpoint, generation, rows)

    def test_burst_of_500_submissions(self):
        raise_file_limit(4096)
        d = self.daemon(extra=["--workers", "1"]).start()
        n = 500
        barrier = threading.Barrier(n)
        statuses = [None] * n

        def submit(i):
            body = json.dumps(dict(TINY_JOB, name="burst-%d" % i))
            barrier.wait()
            try:
                c = http.client.HTTPConnection("127.0.0.1", d.port, timeout=60)
                c.request("POST", "/api/v1/jobs", body=body,
                          headers={"Content-Type": "application/json",
                                   "Idempotency-Key": "burst-%d" % i})
                r = c.getresponse()
                r.read()
                statuses[i] = r.status
                c.close()
            except OSError as e:
                statuses[i] = repr(e)

        t0 = time.time()
        threads = [threading.Thread(target=submit, args=(i,)) for i in range(n)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(90)
        sys.stderr.write("\n  500 parallel POSTs answered in %.2f s\n" % (time.time() - t0))
        self.assertEqual([s for s in statuses if s != 201], [])
        with sqlite3.connect(d.db) as db:
            names = db.execute("SELECT name, count(*) FROM jobs GROUP BY name").fetchall()
        self.assertEqual(sorted(names), sorted(("burst-%d" % i, 1) for i in range(n)))


class TransportTest(DaemonTestCase):
    def test_second_daemon_on_a_taken_port_exits_1(self):
        d = self.daemon().start()
        other = os.path.join(self.workdir, "other.db")
        r = subprocess.run([base.ALAD, "serve", "--db", other, "--port", str(d.port)],
                           capture_output=True, timeout=20)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(b"cannot listen on 127.0.0.1:%d" % d.port, r.stderr)
        self.assertIn(b"in use", r.stderr)
        # Every request still reaches the first daemon.
        for _ in range(20):
            self.assertEqual(d.get("/readyz")[0], 200)

    def test_idle_keep_alive_connections_make_room(self):
        # With 200 file descriptors the daemon allows 100 connections (half, below 256).
        port = free_port()
        log = open(os.path.join(self.workdir, "limited.log"), "wb")
        limit = lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (200, 200))  # noqa: E731
        proc = subprocess.Popen([base.ALAD, "serve", "--db", os.path.join(self.workdir, "l.db"),
                                 "--port", str(port), "--workers", "1"],
                                stdout=log, stderr=subprocess.STDOUT, preexec_fn=limit)
        try:
            wait_for(lambda: self.probe(port), 15, "the daemon starts")
            idle = []
            for _ in range(100):
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
                c.request("GET", "/livez")
                c.getresponse().read()
                idle.append(c)
            # 50 new keep-alive clients are served too: for each, the oldest idle connection
            # is closed to make room.
            fresh = []
            for _ in range(50):
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
                c.request("GET", "/livez")
                self.assertEqual(c.getresponse().status, 200)
                fresh.append(c)
            time.sleep(0.5)
            readable = set(select.select([c.sock for c in idle], [], [], 0)[0])
            closed = [c.sock in readable and c.sock.recv(1) == b"" for c in idle]
            sys.stderr.write("\n  idle connections closed for room: %d of 100\n" % sum(closed))
            self.assertGreaterEqual(sum(closed), 45)
            # The oldest first. A connection is idle from when its answer's thread hands it back
            # to the gate, and two threads may hand back neighbours in the other order: so every
            # closed connection is among the oldest, give or take that one swap.
            n = sum(closed)
            self.assertTrue(all(closed[:n - 1]), closed)
            self.assertFalse(any(closed[n + 1:]), closed)
            for c in fresh:
                c.close()
            for c in idle:
                c.close()
        finally:
            proc.terminate()
            proc.wait(15)
            log.close()

    def probe(self, port):
        try:
            return timed(port, "GET", "/readyz")[1] == 200
        except OSError:
            return False

    def test_pipelined_requests_answered_in_order(self):
        d = self.daemon().start()
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /livez HTTP/1.1\r\nHost: x\r\n\r\n"
                      b"GET /api/v1/defaults HTTP/1.1\r\nHost: x\r\n\r\n"
                      b"GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n")
            data = b""
            deadline = time.time() + 10
            while data.count(b"HTTP/1.1 200") < 3 and time.time() < deadline:
                data += s.recv(65536)
        first, second, third = data.find(b"alive"), data.find(b"table-1"), data.find(b"ready")
        self.assertTrue(0 < first < second < third, data)
        # After an error response the rest is refused clearly: the connection is closed.
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /api/v1/jobs/424242 HTTP/1.1\r\nHost: x\r\n\r\n"
                      b"GET /livez HTTP/1.1\r\nHost: x\r\n\r\n")
            data, closed = read_response(s, 5)
        self.assertTrue(closed)
        self.assertTrue(data.startswith(b"HTTP/1.1 404"), data)
        self.assertIn(b"Connection: close", data)
        self.assertNotIn(b"alive", data)

    def test_request_then_half_close_is_answered(self):
        d = self.daemon().start()
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /livez HTTP/1.1\r\nHost: x\r\n\r\n")
            s.shutdown(socket.SHUT_WR)
            data, closed = read_response(s, 5)
        self.assertTrue(data.startswith(b"HTTP/1.1 200"), data)
        self.assertIn(b"alive", data)
        self.assertTrue(closed)

    def test_keep_alive_without_nagle_delay(self):
        d = self.daemon().start()
        c = http.client.HTTPConnection("127.0.0.1", d.port, timeout=10)
        times = []
        for _ in range(50):
            t0 = time.perf_counter()
            c.request("GET", "/livez")
            r = c.getresponse()
            self.assertEqual(r.read(), b'{"status":"alive"}')
            times.append(time.perf_counter() - t0)
        c.close()
        # With Nagle's algorithm every reused-connection request waited ~40 ms for a delayed
        # ACK; the median shows it whatever the machine's load.
        self.assertLess(percentile(times, 50), 0.030, times)

    def test_request_deadline_and_content_length(self):
        d = self.daemon(extra=["--request-timeout", "2"]).start()
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            t0 = time.time()
            s.sendall(b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 10\r\n\r\n{")
            data, closed = read_response(s, 8)
            self.assertTrue(data.startswith(b"HTTP/1.1 408"), data)
            self.assertIn(b"request_timeout", data)
            self.assertTrue(closed)
            self.assertLess(time.time() - t0, 6)
        for value in (b"-1", b"abc", b"1e3"):
            with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
                t0 = time.time()
                s.sendall(b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: "
                          b"application/json\r\nContent-Length: " + value + b"\r\n\r\n{}")
                data, closed = read_response(s, 5)
                self.assertLess(time.time() - t0, 1.5, value)
                self.assertTrue(data.startswith(b"HTTP/1.1 400"), data)
                self.assertIn(b"Content-Length", data)
                self.assertTrue(closed)
        # A head that never ends is cut at its size limit.
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /livez HTTP/1.1\r\n" + b"X-A: " + b"a" * 8000 + b"\r\n" +
                      b"X-B: " + b"b" * 9000 + b"\r\n")
            data, closed = read_response(s, 5)
            self.assertTrue(data.startswith(b"HTTP/1.1 431"), data)

    def test_expect_100_continue(self):
        d = self.daemon().start()
        body = json.dumps(dict(TINY_JOB, name="x" * 100)).encode()
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json"
                      b"\r\nExpect: 100-continue\r\nContent-Length: %d\r\n\r\n" % len(body))
            self.assertEqual(s.recv(100), b"HTTP/1.1 100 Continue\r\n\r\n")
            s.sendall(body)
            data = b""
            while b"\r\n\r\n" not in data:
                data += s.recv(65536)
        self.assertTrue(data.startswith(b"HTTP/1.1 201"), data)
        self.assertNotIn(b"100 Continue", data)

    def test_empty_idempotency_key_refused(self):
        d = self.daemon().start()
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json"
                      b"\r\nIdempotency-Key:\r\nContent-Length: 2\r\n\r\n{}")
            data, _ = read_response(s, 5)
        self.assertTrue(data.startswith(b"HTTP/1.1 400"), data)
        body = json.loads(data.partition(b"\r\n\r\n")[2])
        self.assertEqual(body["field"], "Idempotency-Key")
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])

    def test_job_whose_checkpoint_cannot_be_stored_is_refused(self):
        d = self.daemon().start()
        # The job: it passes the memory check, but one run's checkpoint would be about
        # 1.9 GB, past SQLite's largest value.
        job = {"runs": 1, "network": {"hidden": 100, "context": 100},
               "ga": {"population": 11500, "max_generations": 20}}
        t0 = time.time()
        self.assertError(d.post("/api/v1/jobs", job), 400, "invalid_config", "ga.population")
        self.assertLess(time.time() - t0, 2)
        self.assertIn("checkpoint", d.post("/api/v1/jobs", job)[2]["detail"])
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])
        # A smaller population of the same network fits.
        job["ga"]["population"] = 2000
        job["ga"]["max_generations"] = 1
        self.assertEqual(d.post("/api/v1/jobs", job)[0], 201)

    def test_client_errors_do_not_reach_the_info_log(self):
        d = self.daemon().start()
        before = d.output().count("\n")
        for _ in range(30):
            self.assertEqual(d.get("/api/v1/jobs/424242")[0], 404)
            self.assertEqual(d.post("/api/v1/jobs", "{", headers={
                "Content-Type": "application/json"})[0], 400)
        self.assertEqual(d.output().count("\n"), before, d.output())


def wait_for(predicate, timeout, what):
    deadline = time.time() + timeout
    while not predicate():
        if time.time() > deadline:
            raise AssertionError("not within %ds: %s" % (timeout, what))
        time.sleep(0.1)


class StorageTest(DaemonTestCase):
    def set_read_only(self, paths, read_only):
        """chmod for an ordinary user; root ignores file modes, so chattr's immutable flag.
        Restored last to first (the write-ahead log before the file), so that no moment has the
        file writable and its log not, a second problem the daemon would log."""
        for p in (paths if read_only else list(reversed(paths))):
            if os.geteuid() == 0:
                r = subprocess.run(["chattr", "+i" if read_only else "-i", p], capture_output=True)
                if r.returncode != 0:
                    self.skipTest("chattr does not work here: %s" % r.stderr.decode())
            else:
                os.chmod(p, 0o444 if read_only else 0o644)

    def readyz(self, d):
        status, _, body = d.get("/readyz")
        return status, (body.get("detail", "") if isinstance(body, dict) else "")

    def test_read_only_database(self):
        d = self.daemon().start()
        d.wait_job(d.submit(TINY_JOB))
        running = d.submit(LONG_JOB)
        d.wait_job(running, statuses=("running",))
        paths = [p for p in (d.db, d.db + "-wal") if os.path.exists(p)]
        self.set_read_only(paths, True)
        try:
            wait_for(lambda: self.readyz(d)[0] == 503, 5, "/readyz 503")
            self.assertIn("read-only", self.readyz(d)[1])
            for _ in range(20):
                self.assertError(d.post("/api/v1/jobs", TINY_JOB), 503, "storage_unavailable")
            self.assertError(d.request("DELETE", "/api/v1/jobs/1"), 503, "storage_unavailable")
            self.assertEqual(d.get("/api/v1/jobs")[0], 200)  # reads go on
            time.sleep(1)
            held = max(r["generation"] for r in d.job(running)["runs"])
        finally:
            self.set_read_only(paths, False)
        wait_for(lambda: self.readyz(d)[0] == 200, 5, "/readyz 200 again")
        self.assertEqual(d.post("/api/v1/jobs", TINY_JOB)[0], 201)
        # Training went on from where it was held, and nothing failed.
        wait_for(lambda: max(r["generation"] for r in d.job(running)["runs"]) > held + 5, 20,
                 "training resumed")
        self.assertEqual(d.job(running)["status"], "running")
        self.assertEqual(d.post("/api/v1/jobs/%d/cancel" % running)[0], 200)
        log = d.output()
        self.assertEqual(log.count("is read-only: /readyz and writes answer 503"), 1, log)
        self.assertIn("can be written again", log)
        self.assertNotIn(" -> 500", log)

    def test_vanished_database_file(self):
        d = self.daemon().start()
        d.wait_job(d.submit(TINY_JOB))
        away = d.db + ".away"
        os.rename(d.db, away)
        wait_for(lambda: self.readyz(d)[0] == 503, 5, "/readyz 503")
        self.assertIn("is gone (moved away: move it back)", self.readyz(d)[1])
        for _ in range(5):
            self.assertError(d.post("/api/v1/jobs", TINY_JOB), 503, "storage_unavailable")
        self.assertFalse(os.path.exists(d.db), "an empty database was created in its place")
        # Moved back (the same file): the daemon recovers by itself.
        os.rename(away, d.db)
        wait_for(lambda: self.readyz(d)[0] == 200, 5, "/readyz 200 again")
        self.assertEqual(d.post("/api/v1/jobs", TINY_JOB)[0], 201)
        # Deleted: noticed as a deletion (the daemon's own handle on the file has no link
        # left), logged once, never cleared, and no empty file takes its place.
        os.unlink(d.db)
        wait_for(lambda: self.readyz(d)[0] == 503, 5, "/readyz 503 after deletion")
        time.sleep(1.5)
        status, reason = self.readyz(d)
        self.assertEqual(status, 503)
        self.assertIn("the database file %s was deleted (only the daemon's open handle still "
                      "holds its data, until it stops): restore the file from a backup and "
                      "restart the daemon" % d.db, reason)
        self.assertError(d.post("/api/v1/jobs", TINY_JOB), 503, "storage_unavailable")
        self.assertIn("was deleted", d.post("/api/v1/jobs", TINY_JOB)[2]["detail"])
        self.assertFalse(os.path.exists(d.db))
        log = d.output()
        self.assertEqual(log.count("is gone (moved away: move it back): /readyz"), 1, log)
        self.assertEqual(log.count("restart the daemon: /readyz"), 1, log)
        self.assertNotIn(" -> 500", d.output())


def main():
    import argparse
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    base.ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Black-box tests of the faults issue 24 found under attack, each against the real binary on
loopback with a fresh database: request smuggling through lax header syntax, the token in the
log, a second daemon on a taken port, the small parsing faults, the cost of an evaluation, held
bodies in total, and a PostgreSQL server stopped and started again mid-run (skipped, saying
why, where PostgreSQL is not installed). Python 3 standard library only; every wait is bounded.

    python3 faults_test.py --alad build/server/alad [-v] [TestName ...]
"""

import http.client
import json
import os
import socket
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import daemon_test as base  # noqa: E402  (the Daemon helper and the shared jobs)

from daemon_test import DaemonTestCase, free_port, raw_request, SMALL_JOB  # noqa: E402

JSON = {"Content-Type": "application/json"}


def read_all(sock, timeout=5):
    """Every byte the server sends until it closes the connection (or `timeout`)."""
    sock.settimeout(timeout)
    data = b""
    deadline = time.time() + timeout
    try:
        while time.time() < deadline:
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    except (socket.timeout, ConnectionResetError):
        pass
    return data


class HeaderSyntaxTest(DaemonTestCase):
    """RFC 9112 section 5: the gate and cpp-httplib must agree on where a request ends."""

    def test_a_request_hidden_behind_whitespace_before_a_colon_is_not_run(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        hidden = b"DELETE /api/v1/jobs/%d HTTP/1.1\r\nHost: x\r\n\r\n" % job_id
        d.wait_job(job_id)
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length : %d\r\n\r\n"
                      % len(hidden) + hidden)
            answer = read_all(s)
        self.assertTrue(answer.startswith(b"HTTP/1.1 400 "), answer[:200])
        self.assertEqual(answer.count(b"HTTP/1.1 "), 1, answer)  # one answer, then closed
        self.assertEqual(d.get("/api/v1/jobs/%d" % job_id)[0], 200)  # not deleted

    def test_lax_header_lines_are_refused_with_400(self):
        d = self.daemon().start()
        post = b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        cases = [
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost : x\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost\t: x\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nNo colon here\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n: no name\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n folded: line\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\rX-Other: y\r\n\r\n", None),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nX-Nul: a\x00b\r\n\r\n", "X-Nul"),
            (b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nX-Ctl: a\x01b\r\n\r\n", "X-Ctl"),
            (b"GET /api/v1/jo\x00bs HTTP/1.1\r\nHost: x\r\n\r\n", None),
            # Both framings in one request: refused, whatever their order and spelling.
            (post + b"Transfer-Encoding: chunked\r\nContent-Length: 2\r\n\r\n{}",
             "Transfer-Encoding"),
            (post + b"Content-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n{}",
             "Transfer-Encoding"),
            (post + b"Transfer-Encoding : chunked\r\nContent-Length: 2\r\n\r\n{}", None),
        ]
        for data, field in cases:
            with self.subTest(raw=data[:70]):
                t0 = time.time()
                status, body = raw_request(d.port, data)
                self.assertLess(time.time() - t0, 3)
                self.assertEqual(status, 400, body)
                self.assertEqual(body["code"], "bad_request", body)
                if field:
                    self.assertEqual(body.get("field"), field, body)
        # A lone Transfer-Encoding is still 411, and a well-formed request still answered.
        status, body = raw_request(d.port, post + b"Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n")
        self.assertEqual(status, 411, body)
        status, body = raw_request(d.port, b"GET /api/v1/jobs HTTP/1.1\r\nHost:x\r\nX-Tab:\tv\t\r\n\r\n")
        self.assertEqual(status, 200, body)
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])  # nothing was created


class TokenLogTest(DaemonTestCase):
    def test_the_token_never_reaches_the_log(self):
        token = "tok-never-logged-7f3a"
        d = self.daemon(token=token, env={"ALA_TOKEN": token}, extra=["--log-level", "debug"]).start()
        self.assertEqual(d.get("/api/v1/jobs", auth=False)[0], 401)
        q = ("?token=" + token).encode()
        raw = [
            b"GET /api/v1/jobs/1/events" + q + b" HTTP/1.1\r\nHost : x\r\n\r\n",            # 400
            b"GET /api/v1/jobs/1/events" + q + b" HTTP/1.1\r\nX: " + b"y" * 17000 + b"\r\n\r\n",  # 431
            b"POST /api/v1/jobs" + q + b" HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n",   # 411
            b"POST /api/v1/jobs" + q + b" HTTP/1.1\r\nContent-Length: 9999999999\r\n\r\n",  # 413
            b"BREW /api/v1/jobs" + q + b" HTTP/1.1\r\nHost: x\r\n\r\n",                     # 501
        ]
        answers = []
        for data in raw:
            with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
                s.sendall(data)
                answers.append(read_all(s, 3)[:12])
        # Routes that take the token in the query, answered and refused.
        self.assertEqual(d.get("/api/v1/jobs/424242/events?token=" + token, auth=False)[0], 404)
        self.assertEqual(d.get("/api/v1/jobs/x/events?token=" + token, auth=False)[0], 400)
        d.stop()
        out = d.output()
        self.assertIn("(transport)", out)  # the refusals were logged, at debug
        self.assertNotIn(token, out)
        self.assertEqual(answers, [b"HTTP/1.1 " + s for s in (b"400", b"431", b"411", b"413",
                                                              b"501")])


class StartupTest(DaemonTestCase):
    def test_a_taken_port_fails_before_the_database_is_touched(self):
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen(1)
            port = taken.getsockname()[1]
            db = os.path.join(self.workdir, "untouched.db")
            r = subprocess.run([base.ALAD, "serve", "--db", db, "--port", str(port)],
                               capture_output=True, timeout=20)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(b"in use", r.stderr)
        self.assertEqual(sorted(os.listdir(self.workdir)), [])  # no database, no lock file
        self.assertNotIn(b"schema version", r.stderr)


class SmallFaultsTest(DaemonTestCase):
    def test_strict_parsing_of_queries_numbers_names_keys_and_credentials(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)  # no test worlds
        d.wait_job(job_id)
        life = "/api/v1/jobs/%d/best/life" % job_id
        self.assertEqual(d.get(life)[0], 200)
        self.assertEqual(d.get(life + "?test=0")[0], 200)
        for bad in ("2", "yes", "01", ""):
            with self.subTest(test=bad):
                self.assertError(d.get(life + "?test=" + bad), 400, "invalid_parameter", "test")
        self.assertError(d.get(life + "?test=1"), 400, "invalid_parameter", "test")

        cases = [
            ('{"agent": {"slip_probability": 1e-400}}', "agent.slip_probability", "range"),
            ('{"agent": {"slip_probability": 1e400}}', None, "1e400"),  # nlohmann's own refusal
            ('{"worlds": [{"layout": ["H0", "00"]}, {"layout": ["H0", 1e-999]}]}',
             "worlds[1].layout[1]", "range"),
            ('{"name": "a\\u0000b"}', "name", "NUL"),
            ('{"runs": 1, "runs": 2}', "runs", "twice"),
            ('{"ga": {"population": 10, "max_generations": 2, "population": 20}}',
             "ga.population", "twice"),
        ]
        for body, field, word in cases:
            with self.subTest(body=body):
                response = d.post("/api/v1/jobs", body, headers=JSON)
                self.assertError(response, 400, "invalid_json", field)
                self.assertIn(word, response[2]["detail"])
        # Zero, tiny-but-representable and subnormal numbers are numbers.
        for ok in ('{"runs": 1, "ga": {"population": 10, "max_generations": 2}, '
                   '"agent": {"slip_probability": 0.0e-400}}',
                   '{"runs": 1, "ga": {"population": 10, "max_generations": 2}, '
                   '"agent": {"slip_probability": 4.9e-324}}'):
            self.assertEqual(d.post("/api/v1/jobs", ok, headers=JSON)[0], 201, ok)
        self.assertEqual(d.post("/api/v1/studies", '{"name": "s", "name": "t"}', headers=JSON)[2]
                         .get("field"), "name")

    def test_a_percent_encoded_token_is_not_the_token(self):
        d = self.daemon(token="abc", env={"ALA_TOKEN": "abc"}).start()
        self.assertEqual(d.get("/api/v1/jobs")[0], 200)
        for header in ("Bearer %61bc", "Bearer %61%62%63", "Bearer abc%00"):
            with self.subTest(header=header):
                self.assertError(d.get("/api/v1/jobs", headers={"Authorization": header}), 401,
                                 "unauthorized", "Authorization")
        # Nor behind many header lines: every one is taken as sent, or the request refused.
        junk = b"".join(b"X-%d: y\r\n" % i for i in range(300))
        with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
            s.sendall(b"GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n" + junk +
                      b"Authorization: Bearer %61bc\r\n\r\n")
            answer = read_all(s, 3)
        self.assertTrue(answer.startswith(b"HTTP/1.1 431 "), answer[:300])
        # An Idempotency-Key is taken as sent too: "%41" and "A" are two keys.
        a = d.post("/api/v1/jobs", SMALL_JOB, headers={"Idempotency-Key": "%41"})
        b = d.post("/api/v1/jobs", SMALL_JOB, headers={"Idempotency-Key": "A"})
        self.assertEqual((a[0], b[0]), (201, 201))
        self.assertNotEqual(a[2]["id"], b[2]["id"])


class EvaluateCostTest(DaemonTestCase):
    def test_an_evaluation_past_the_cost_limit_is_refused_naming_the_field(self):
        d = self.daemon().start()
        job_id = d.submit(SMALL_JOB)
        d.wait_job(job_id)
        genome = d.get("/api/v1/jobs/%d/best" % job_id)[2]
        # The attack of issue 24: 60 episodes in 1,000 generated 64x64 worlds, max_age 30
        # (1.8 million agent-steps; a 94 MB answer before the limit).
        worlds = [{"generate": {"rows": 64, "cols": 64, "homes": 8, "energy": 40,
                                "count": 1000, "seed": 1}}]
        attack = {"genome": genome, "worlds": worlds,
                  "config": {"episodes": 60, "agent": {"max_age": 30}}}
        t0 = time.time()
        response = d.post("/api/v1/evaluate", attack)
        self.assertLess(time.time() - t0, 2)
        self.assertError(response, 400, "invalid_config", "worlds")
        self.assertIn("1800000 agent-steps", response[2]["detail"])
        self.assertIn("100000", response[2]["detail"])
        # The other factors named when they are the ones.
        one_world = {"genome": genome, "config": {"episodes": 2, "agent": {"max_age": 60000}}}
        self.assertError(d.post("/api/v1/evaluate", one_world), 400, "invalid_config",
                         "config.episodes")
        # At the limit: answered, and its size measured.
        small = [{"generate": {"rows": 8, "cols": 8, "homes": 2, "energy": 4, "count": 100,
                               "seed": 1}}]
        within = {"genome": genome, "worlds": small, "config": {"episodes": 10,
                                                                  "agent": {"max_age": 100}}}
        t0 = time.time()
        status, _, body = d.post("/api/v1/evaluate", within)
        self.assertEqual(status, 200, body)
        self.assertEqual(len(body["lives"]), 1000)
        sys.stderr.write("\n  evaluate at the limit (1000 lives, max_age 100): %.2f s, %d bytes\n"
                         % (time.time() - t0, len(json.dumps(body))))


def memory_kb(pid, field):
    """A field of /proc/PID/status in kB: VmRSS (resident now), VmHWM (its peak)."""
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise AssertionError("no %s in /proc/%d/status" % (field, pid))


class HeldBodiesTest(DaemonTestCase):
    """Issue 24, point 4: the request bytes held for unfinished requests, in total."""

    def test_2000_connections_each_holding_a_megabyte_less_one_byte(self):
        n, length, budget_mb = 2000, 1000000, 256
        soft, hard = __import__("resource").getrlimit(__import__("resource").RLIMIT_NOFILE)
        if hard < n + 200:
            self.skipTest("the file limit (%d) is below %d connections" % (hard, n))
        __import__("resource").setrlimit(__import__("resource").RLIMIT_NOFILE, (hard, hard))
        d = self.daemon(extra=["--request-timeout", "60"]).start()
        head = (b"POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                b"Content-Length: %d\r\n\r\n" % length)
        socks, left = [], {}
        try:
            for _ in range(n):
                s = socket.create_connection(("127.0.0.1", d.port), timeout=10)
                s.sendall(head)
                s.setblocking(False)
                socks.append(s)
                left[s] = length - 1  # never the last byte
            chunk = b"x" * 65536
            sent, t0 = 0, time.time()
            # Until no socket takes more for a second (the daemon stopped reading them all).
            idle_since = time.time()
            while time.time() - idle_since < 1.0 and time.time() - t0 < 40:
                progressed = False
                for s in socks:
                    if left[s]:
                        try:
                            k = s.send(chunk[:min(left[s], len(chunk))])
                            left[s] -= k
                            sent += k
                            progressed = True
                        except (BlockingIOError, InterruptedError):
                            pass
                if progressed:
                    idle_since = time.time()
            rss_now = memory_kb(d.proc.pid, "VmRSS") / 1024.0
            latencies = []
            for _ in range(200):
                t = time.perf_counter()
                status = d.get("/livez", timeout=5)[0]
                latencies.append(time.perf_counter() - t)
                self.assertEqual(status, 200)
            latencies.sort()
            p99 = latencies[int(len(latencies) * 0.99) - 1]
            peak = memory_kb(d.proc.pid, "VmHWM") / 1024.0
            sys.stderr.write("\n  %d connections, %.0f MB sent in %.1f s; daemon resident %.0f MB "
                             "(peak %.0f MB); /livez p50 %.1f ms, p99 %.1f ms\n" % (
                                 n, sent / 1e6, time.time() - t0, rss_now, peak,
                                 latencies[len(latencies) // 2] * 1000, p99 * 1000))
            self.assertGreater(sent, 64 * 1000000)  # the budget was spent, and then some
            self.assertLess(peak, budget_mb)
            self.assertLess(p99, 0.1)
            # A client whose body fits still gets its job through while the others wait.
            self.assertEqual(d.post("/api/v1/jobs", SMALL_JOB)[0], 201)
        finally:
            for s in socks:
                s.close()
        self.assertEqual(d.get("/readyz")[0], 200)


class FullDiskTest(DaemonTestCase):
    """Issue 24, point 6: on a full disk readiness changes when the state does, not at every
    retry of a write."""

    def small_disk(self, size):
        where = __import__("tempfile").mkdtemp(prefix="ala-full-disk-")
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", where],
                           capture_output=True, text=True)
        if r.returncode != 0:
            os.rmdir(where)
            self.skipTest("cannot mount a small file system here (%s)" % r.stderr.strip())
        self.addCleanup(os.rmdir, where)
        self.addCleanup(subprocess.run, ["umount", "-l", where], capture_output=True)
        return where

    def test_readiness_on_a_full_disk_changes_only_when_the_state_does(self):
        disk = self.small_disk("16m")
        d = base.Daemon(self.workdir, os.path.join(disk, "ala.db"))
        self.daemons.append(d)
        d.start()
        st = os.statvfs(disk)
        filler = os.path.join(disk, "filler")
        with open(filler, "wb") as f:
            f.write(b"\0" * max(0, st.f_bavail * st.f_frsize - 400 * 1024))
        job_id = d.submit(base.LONG_JOB)  # writes every generation, never ends by itself
        deadline = time.time() + 60
        while d.get("/readyz")[0] != 503:
            self.assertLess(time.time(), deadline, "the disk never filled")
            time.sleep(0.05)
        # Full: 503 with the reason, every time, for 3 s of retries.
        statuses, t0 = [], time.time()
        while time.time() - t0 < 3:
            status, headers, body = d.get("/readyz")
            statuses.append(status)
            time.sleep(0.05)
        self.assertEqual(set(statuses), {503}, "readiness flapped on a full disk")
        self.assertIn("full", body["detail"])
        self.assertEqual(headers.get("Retry-After"), "1")
        self.assertEqual(d.output().count("can be written again"), 0, d.output())
        generation = max(r["generation"] for r in d.job(job_id)["runs"])
        # Room again: ready, and the job goes on.
        os.remove(filler)
        deadline = time.time() + 10
        while d.get("/readyz")[0] != 200:
            self.assertLess(time.time(), deadline, "not ready after the disk was freed")
            time.sleep(0.05)
        deadline = time.time() + 20
        while max(r["generation"] for r in d.job(job_id)["runs"]) <= generation:
            self.assertLess(time.time(), deadline, "the job did not resume")
            time.sleep(0.1)
        log = d.output()
        self.assertEqual(log.count("the disk holding the database"), 1, log)
        self.assertEqual(log.count("can be written again"), 1, log)


# Seconds per run on two shared cores: long enough to be cut off by a restart mid-run.
RESTART_JOB = {"name": "restart", "runs": 3, "seed": 1,
               "ga": {"population": 300, "max_generations": 300}}


class PostgresRestartTest(DaemonTestCase):
    """Issue 24, points 1 and 2: a PostgreSQL server stopped for a few seconds mid-run and
    started again."""

    @classmethod
    def setUpClass(cls):
        from temp_postgres import TempPostgres
        cls.pg = TempPostgres().start()  # unittest.SkipTest, saying why, without PostgreSQL

    @classmethod
    def tearDownClass(cls):
        cls.pg.stop()

    def wait_for(self, what, predicate, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            value = predicate()
            if value:
                return value
            time.sleep(0.05)
        raise AssertionError("timed out after %ds waiting for %s" % (timeout, what))

    def readyz(self, d):
        try:
            return d.get("/readyz", timeout=5)
        except OSError as e:
            return (0, {}, str(e))

    def test_runs_finish_once_after_the_server_restarts_mid_run(self):
        url = self.pg.create_database("faults_restart")
        d = base.Daemon(self.workdir, url, extra=["--lease-ms", "2000", "--renew-ms", "500"])
        self.daemons.append(d)
        d.start()
        job_id = d.submit(RESTART_JOB)
        # Mid-run: both workers have written generations, and no run has ended.
        self.wait_for("two runs under way", lambda: sum(
            1 for r in d.job(job_id)["runs"] if r["generation"] >= 10) >= 2, 60)
        # An event stream open through the outage: it may end, the daemon must not.
        stream = http.client.HTTPConnection("127.0.0.1", d.port, timeout=30)
        stream.request("GET", "/api/v1/jobs/%d/events" % job_id)
        streamed = stream.getresponse()
        self.assertEqual(streamed.status, 200)
        streamed.readline()
        self.pg.server_stop()
        down_at = time.time()
        try:
            status, headers, body = self.wait_for(
                "/readyz to answer 503", lambda: (lambda r: r if r[0] == 503 else None)(
                    self.readyz(d)), 5)
            self.assertEqual(headers.get("Retry-After"), "1", headers)
            self.assertEqual(body["code"], "not_ready", body)
            self.assertIn("database", body["detail"])
            # The database's routes answer 503 too, never 500.
            self.assertError(d.get("/api/v1/jobs/%d" % job_id), 503, "storage_unavailable")
            self.assertError(d.get("/api/v1/jobs"), 503, "storage_unavailable")
            time.sleep(max(0.0, 4 - (time.time() - down_at)))  # down for 4 s in all
        finally:
            self.pg.server_start()
        self.wait_for("/readyz to answer 200 again", lambda: self.readyz(d)[0] == 200, 15)
        self.assertIsNone(d.proc.poll(), "alad died during the outage")
        stream.close()
        j = d.wait_job(job_id, timeout=90)
        self.assertEqual(j["status"], "completed", j)
        # Each run finished once, its generations stored once, equal to an uninterrupted run.
        self.assertSameResult(d, job_id, base.train(self.workdir, RESTART_JOB))
        attempts = self.pg.query(url, "SELECT max(attempt) FROM runs WHERE job_id = %d" % job_id)
        self.assertGreaterEqual(int(attempts[0][0]), 2)  # a run was taken again after the outage
        d.stop()
        log = d.output()
        self.assertEqual(log.count("database unavailable"), 1, log)
        self.assertEqual(log.count("database available again"), 1, log)
        self.assertNotIn(" -> 500", log)
        self.assertNotIn("cannot claim work", log)


def main():
    import argparse
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    base.ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Black-box tests of several `alad serve` nodes on one PostgreSQL database: the real binary,
a real PostgreSQL server started in a temporary folder (temp_postgres.py), real HTTP. Skipped,
saying why, where PostgreSQL is not installed.

    python3 postgres_test.py --alad build/server/alad [-v] [TestName ...]

- Three nodes finish 30 jobs: no run lost or run twice, every generation stored exactly once,
  and the same statistics as one node on SQLite.
- A node killed with kill -9 mid-run and a node stalled (SIGSTOP) past its lease: the others take
  their runs over, the stalled node cannot write once it wakes, and the job ends with exactly the
  statistics and best genomes of an uninterrupted run.
- A job submitted on node A streams live from node B.
- Issue 13's job (several worlds, held-out test worlds) on two nodes equals `alad train`.
- A study submitted on node A: its jobs run on A and B, the result read on B equals the figures
  computed from the jobs' statistics and the same study's result on one node with SQLite; a
  cancel sent to B stops the runs on A, and a delete on A removes it for B.
- The API suite of daemon_test.py and the study suite of study_test.py, on PostgreSQL.
"""

import argparse
import os
import re
import signal
import sys
import time
import unittest

import daemon_test as dt
import study_test as st
from temp_postgres import TempPostgres

PG = None  # the one server of this run, started by setUpModule

# Small jobs for the 30-job test: a few tenths of a second each.
def small_job(i):
    return {"name": "small-%d" % i, "runs": 2, "seed": 100 + i,
            "ga": {"population": 30, "max_generations": 25}}

# Long enough (seconds per run on two shared cores) to be interrupted mid-run.
REPAIR_JOB = {"name": "repair", "runs": 3, "seed": 1,
              "ga": {"population": 300, "max_generations": 300}}

LEASE = ["--lease-ms", "2000", "--renew-ms", "300"]

# 2 variants x 4 seeds, one job of 4 runs each: a few seconds on two busy cores. With max_age 40
# some runs solve and some do not, so every figure of the result is exercised.
TWO_NODE_STUDY = {
    "name": "two-nodes",
    "seed": 11,
    "seeds": 4,
    "runs_per_job": 4,
    "base": {"agent": {"max_age": 40}, "ga": {"population": 100, "max_generations": 150}},
    "variants": {"torus": {}, "bounded": {"world": {"topology": "bounded"}}},
    "compare": ["bounded", "torus"],
}


def setUpModule():
    global PG
    PG = TempPostgres().start()


def tearDownModule():
    if PG:
        PG.stop()


class PostgresTestCase(dt.DaemonTestCase):
    def setUp(self):
        super().setUp()
        name = "t_" + self.id().rsplit(".", 2)[-2].lower() + "_" + self.id().rsplit(".", 1)[-1].lower()
        self.url = PG.create_database(name[:63])

    def node(self, workers=1, extra=()):
        d = dt.Daemon(self.workdir, self.url, extra=list(LEASE) + list(extra))
        self.daemons.append(d)
        d.workers = workers
        return d

    def start(self, d, workers):
        # Daemon.start passes --workers 2; a later --workers wins.
        d.extra = [a for a in d.extra] + ["--workers", str(workers)]
        return d.start()

    def sql(self, query):
        return PG.query(self.url, query)

    def wait_for(self, what, predicate, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            value = predicate()
            if value:
                return value
            time.sleep(0.05)
        raise AssertionError("timed out waiting for " + what)

    def assertEveryGenerationOnce(self):
        """Every run's statistics are generations 1..N, each stored once, N its generation
        count, and the event log holds each of them once."""
        gaps = self.sql(
            "SELECT r.job_id, r.run, r.generation, count(s.generation), "
            "coalesce(max(s.generation), 0) FROM runs r LEFT JOIN stats s USING (job_id, run) "
            "GROUP BY r.job_id, r.run, r.generation "
            "HAVING count(s.generation) <> r.generation OR coalesce(max(s.generation), 0) <> r.generation")
        self.assertEqual(gaps, [], "runs whose statistics are not generations 1..N once each")
        twice = self.sql("SELECT job_id, run, generation, count(*) FROM events "
                         "WHERE kind = 'generation' GROUP BY job_id, run, generation "
                         "HAVING count(*) <> 1")
        self.assertEqual(twice, [], "generation events stored more than once")
        missing = self.sql("SELECT count(*) FROM stats s WHERE NOT EXISTS (SELECT 1 FROM events e "
                           "WHERE e.kind = 'generation' AND e.job_id = s.job_id AND e.run = s.run "
                           "AND e.generation = s.generation)")
        self.assertEqual(missing, [["0"]])

    def sqlite_reference(self, jobs):
        """The same jobs on one node with SQLite: {name: (stats, best, [run bests])}."""
        d = self.daemon("reference.db").start()
        ids = [(job["name"], d.submit(job)) for job in jobs]
        result = {}
        for name, job_id in ids:
            d.wait_job(job_id, timeout=300)
            runs = [d.get("/api/v1/jobs/%d/runs/%d/best" % (job_id, r))[2] for r in range(jobs[0]["runs"])]
            result[name] = (d.all_stats(job_id), d.get("/api/v1/jobs/%d/best" % job_id)[2], runs)
        d.stop()
        return result


class MultiNodeTest(PostgresTestCase):
    def test_three_nodes_finish_30_jobs_each_run_once(self):
        jobs = [small_job(i) for i in range(30)]
        nodes = [self.start(self.node(), 1) for _ in range(3)]
        ids = {}
        for i, job in enumerate(jobs):
            ids[job["name"]] = nodes[i % 3].submit(job)
        for job_id in ids.values():
            j = nodes[(job_id + 1) % 3].wait_job(job_id, timeout=300)
            self.assertEqual(j["status"], "completed", j)
        # No run lost, none run twice: each of the 60 runs completed after exactly one claim.
        self.assertEqual(self.sql("SELECT status, count(*), min(attempt), max(attempt) FROM runs "
                                  "GROUP BY status"), [["completed", "60", "1", "1"]])
        self.assertEveryGenerationOnce()
        # All three nodes did some of the work.
        for d in nodes:
            self.assertIn("took run", d.output())
        # The same results as one node on SQLite, whichever node is asked.
        reference = self.sqlite_reference(jobs)
        for job in jobs:
            job_id = ids[job["name"]]
            asked = nodes[job_id % 3]
            self.assertSameResult(asked, job_id, reference[job["name"]])

    def test_killed_and_stalled_nodes_are_repaired(self):
        reference = self.sqlite_reference([REPAIR_JOB])[REPAIR_JOB["name"]]
        doomed = self.start(self.node(), 1)
        stalled = self.start(self.node(), 1)
        job_id = doomed.submit(REPAIR_JOB)

        def owners():
            rows = self.sql("SELECT run, lease_owner, generation, attempt FROM runs "
                            "WHERE job_id = %d ORDER BY run" % job_id)
            return rows

        def owned_by(d):
            return [r for r in owners() if r[1] and (":%d:" % d.proc.pid) in r[1]]

        # Both nodes hold a run and have checkpointed it (every 7 generations).
        self.wait_for("both nodes to work", lambda: all(
            any(int(r[2]) >= 10 for r in owned_by(d)) for d in (doomed, stalled)))
        rescuer = self.start(self.node(), 3)
        killed_runs = [int(r[0]) for r in owned_by(doomed)]
        stalled_runs = [int(r[0]) for r in owned_by(stalled)]
        doomed.kill9()
        os.kill(stalled.proc.pid, signal.SIGSTOP)
        try:
            # After the leases expire, the rescuer claims both nodes' runs (attempt 2) and
            # resumes them from their checkpoints.
            def taken_over():
                rows = {int(r[0]): r for r in owners()}
                return all(int(rows[run][3]) >= 2 for run in killed_runs + stalled_runs)
            try:
                self.wait_for("the runs to be taken over", taken_over, timeout=60)
            except AssertionError:
                raise AssertionError("runs %s, killed %s, stalled %s (pid %d), rescuer:\n%s" % (
                    owners(), killed_runs, stalled_runs, stalled.proc.pid, rescuer.output()))
        finally:
            os.kill(stalled.proc.pid, signal.SIGCONT)
        # The stalled node wakes up, tries to write what it computed meanwhile, and is refused.
        # (Its write is fenced off: "lease lost"; or, if it was stopped inside a transaction, the
        # server ended that session after a lease: "store is unavailable". Nothing is written.)
        self.wait_for("the stalled node to notice", lambda: "lease lost" in stalled.output() or
                      "store is unavailable" in stalled.output(), timeout=30)
        j = rescuer.wait_job(job_id, timeout=300)
        self.assertEqual(j["status"], "completed", j)
        # The runs resumed from their checkpoints (on the rescuer, or on the stalled node once it
        # woke up and found a run free again).
        self.assertIn("resumes after generation", rescuer.output() + stalled.output())
        self.assertEveryGenerationOnce()
        self.assertSameResult(rescuer, job_id, reference)
        self.assertSameResult(stalled, job_id, reference)
        self.assertIsNone(stalled.proc.poll(), "the stalled node should live on")

    def test_submit_on_one_node_stream_from_another(self):
        a = self.start(self.node(), 1)
        job = dict(REPAIR_JOB, runs=1, name="streamed")
        job_id = a.submit(job)
        self.wait_for("node A to run the job", lambda: self.sql(
            "SELECT 1 FROM runs WHERE job_id = %d AND lease_owner LIKE '%%:%d:%%' AND generation > 0"
            % (job_id, a.proc.pid)))
        b = self.start(self.node(), 1)
        conn, resp = dt.open_stream(b, job_id, timeout=60)
        # Read the live stream on B while the job still runs on A.
        live_generation = None
        events = []
        current = {}
        while True:
            line = resp.readline()
            if not line:
                break
            line = line.decode().rstrip("\n")
            if line == "":
                if "event" in current:
                    events.append((int(current["id"]), current["event"], current["data"]))
                    if current["event"] == "generation" and live_generation is None:
                        status = a.job(job_id)
                        if status["status"] == "running":
                            live_generation = status["runs"][0]["generation"]
                    if current["event"] == "end":
                        break
                current = {}
                continue
            if line.startswith(":"):
                continue
            key, _, value = line.partition(": ")
            current[key] = value
        conn.close()
        self.assertIsNotNone(live_generation, "no event arrived while the job ran")
        self.assertEqual(events[-1][1], "end")
        generations = [e for e in events if e[1] == "generation"]
        self.assertEqual(len(generations), a.job(job_id)["runs"][0]["generation"])
        self.assertNotIn("took run", b.output(), "node B should only have streamed")


class WorldsOnTwoNodesTest(PostgresTestCase):
    def test_several_worlds_and_test_worlds_equal_alad_train(self):
        """Issue 13's job (4 worlds, so ages are means over 4 lives and need not be whole; 6
        held-out test worlds) on two nodes: the statistics, test-world figures included, and
        the best genomes of `alad train`."""
        reference = dt.train(self.workdir, dt.WORLDS_JOB)
        a = self.start(self.node(), 1)
        b = self.start(self.node(), 1)
        job_id = a.submit(dt.WORLDS_JOB)
        j = b.wait_job(job_id, timeout=300)
        self.assertEqual(j["status"], "completed", j)
        self.assertSameResult(b, job_id, reference)
        stats = b.all_stats(job_id)
        self.assertTrue(all(0 <= s["test_survived"] <= 1 and s["test_mean"] >= 1 for s in stats))
        self.assertTrue(any(s["best"] != int(s["best"]) for s in stats), "no mean age that is not whole")
        self.assertEveryGenerationOnce()


class StudyOnTwoNodesTest(PostgresTestCase):
    submit_study = st.StudyTest.submit_study
    wait_study = st.StudyTest.wait_study
    recomputed = st.StudyTest.recomputed
    assertSameFigures = st.StudyTest.assertSameFigures

    def jobs_taken(self, d):
        """The jobs whose runs node d took."""
        return {int(j) for j in re.findall(r"job (\d+): worker \d+ took run", d.output())}

    def test_study_on_a_runs_on_both_nodes_and_equals_one_sqlite_node(self):
        a = self.start(self.node(), 1)
        b = self.start(self.node(), 1)
        posted = self.submit_study(a, TWO_NODE_STUDY)
        self.assertEqual([j["arm"] for j in posted["jobs"]], ["torus", "bounded"])
        study = self.wait_study(b, posted["id"])
        self.assertEqual(study["status"], "completed")
        result = study["result"]
        self.assertTrue(result["complete"])
        self.assertEqual(result["runs_finished"], 8)
        job_ids = {j["id"] for j in study["jobs"]}
        # The study's runs ran on both nodes, each claimed once, every generation stored once.
        for d in (a, b):
            self.assertTrue(self.jobs_taken(d) & job_ids, "a node took no run of the study")
        self.assertEqual(self.sql("SELECT status, count(*), min(attempt), max(attempt) FROM runs "
                                  "GROUP BY status"), [["completed", "8", "1", "1"]])
        self.assertEveryGenerationOnce()
        # Its jobs are tagged, as either node shows them.
        for k, ref in enumerate(study["jobs"]):
            for d in (a, b):
                tag = d.job(ref["id"])["study"]
                self.assertEqual((tag["id"], tag["study"], tag["arm"], tag["job"]),
                                 (study["id"], "two-nodes", ref["arm"], k))
        # The result read on B: the figures computed from the jobs' own statistics.
        arms, p = self.recomputed(b, study)
        for served, mine in zip(result["arms"], arms):
            self.assertSameFigures(served, mine)
        for c in result["comparisons"]:
            self.assertAlmostEqual(c["p_value"], p[tuple(c["arms"])], places=12)
        solved = [arm["solved"] for arm in result["arms"]]
        self.assertTrue(0 < sum(solved) < 8, "the study should have solved and failed runs")
        sys.stderr.write("(solved %s of 4 each) " % solved)
        # Both nodes serve the same result, to the last digit of the wall times.
        for path in ("/result.csv", "/runs.csv", "/comparisons.csv"):
            url = "/api/v1/studies/%d%s" % (study["id"], path)
            self.assertEqual(a.get(url)[2], b.get(url)[2], path)
        # The same study on one node with SQLite: the same figures, but the wall times.
        reference = self.daemon("reference.db").start()
        ref_id = self.submit_study(reference, TWO_NODE_STUDY)["id"]
        ref = self.wait_study(reference, ref_id)
        self.assertEqual(st.without_wall_time(result), st.without_wall_time(ref["result"]))
        for mine, theirs in zip(study["jobs"], ref["jobs"]):
            self.assertEqual(dt.outcome(b.all_stats(mine["id"])),
                             dt.outcome(reference.all_stats(theirs["id"])))

    def test_cancel_on_one_node_stops_the_other_then_delete(self):
        a = self.start(self.node(), 1)
        b = self.start(self.node(), 1)
        base = {k: v for k, v in dt.LONG_JOB.items() if k not in ("name", "runs", "seed")}
        s = self.submit_study(a, {"name": "long", "seeds": 1, "base": base,
                                  "variants": {"x": {}, "y": {}}})
        ids = [j["id"] for j in s["jobs"]]
        # One run on each node: A's worker took the first job, B's the second.
        self.wait_for("a run on each node", lambda: len(self.sql(
            "SELECT DISTINCT lease_owner FROM runs WHERE status = 'running' AND generation > 0")) == 2)
        self.assertError(b.request("DELETE", "/api/v1/studies/%d" % s["id"]), 409, "job_running")
        status, _, cancelled = b.post("/api/v1/studies/%d/cancel" % s["id"])
        self.assertEqual(status, 200, cancelled)
        self.assertTrue(cancelled["cancelled"])
        # The jobs never end by themselves (100000 generations): A stopped its run on hearing
        # the cancel B wrote.
        final = self.wait_study(a, s["id"], timeout=60)
        self.assertEqual(final["status"], "cancelled")
        self.assertEqual([j["status"] for j in final["jobs"]], ["cancelled", "cancelled"])
        self.assertEqual(self.sql("SELECT status, count(*) FROM runs GROUP BY status"),
                         [["cancelled", "2"]])
        self.assertEqual(self.jobs_taken(a) | self.jobs_taken(b), set(ids))
        for job_id in ids:  # what the runs computed before the cancel is kept
            self.assertGreater(len(b.all_stats(job_id)), 0)
        status, _, _ = a.request("DELETE", "/api/v1/studies/%d" % s["id"])
        self.assertEqual(status, 204)
        self.assertError(b.get("/api/v1/studies/%d" % s["id"]), 404, "not_found")
        self.assertEqual(b.get("/api/v1/jobs")[2]["jobs"], [])
        self.assertEqual(b.get("/api/v1/studies")[2]["studies"], [])
        self.assertEqual(self.sql("SELECT (SELECT count(*) FROM jobs) + (SELECT count(*) FROM runs) "
                                  "+ (SELECT count(*) FROM stats) + (SELECT count(*) FROM events) "
                                  "+ (SELECT count(*) FROM studies)"), [["0"]])


class PsqlAsSqlite:
    """Just enough of the sqlite3 module for daemon_test's look into the database after a delete:
    connect(url).execute(sql, (ints...)).fetchone(), run through psql."""

    class Connection:
        def __init__(self, url):
            self.url = url

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def execute(self, sql, params=()):
            for p in params:
                sql = sql.replace("?", str(int(p)), 1)
            rows = [[int(v) if v.lstrip("-").isdigit() else v for v in row]
                    for row in PG.query(self.url, sql)]

            class Cursor:
                def fetchone(self):
                    return rows[0] if rows else None
            return Cursor()

    def connect(self, url):
        return self.Connection(url)


class PostgresApiTest(dt.ApiTest):
    """The API suite of daemon_test.py, each daemon on a fresh PostgreSQL database."""

    def daemon(self, name="ala.db", **kw):
        db = PG.create_database(("a_%s_%s" % (self._testMethodName, name.replace(".", "_")))[:63].lower())
        d = dt.Daemon(self.workdir, db, **kw)
        self.daemons.append(d)
        return d

    def test_cancel_keeps_stats_and_best_then_delete(self):
        saved, dt.sqlite3 = dt.sqlite3, PsqlAsSqlite()
        try:
            super().test_cancel_keeps_stats_and_best_then_delete()
        finally:
            dt.sqlite3 = saved


class PostgresStudyApiTest(st.StudyTest):
    """The study suite of study_test.py, each daemon on a fresh PostgreSQL database, with a 2 s
    lease: a daemon killed with SIGKILL and started again (a new node to the database) gets its
    runs back once their lease has expired."""

    def daemon(self, name="ala.db", **kw):
        db = PG.create_database(("s_%s_%s" % (self._testMethodName, name.replace(".", "_")))[:63].lower())
        kw["extra"] = list(LEASE) + list(kw.get("extra", ()))
        d = dt.Daemon(self.workdir, db, **kw)
        self.daemons.append(d)
        return d

    def test_bad_studies_refused_with_the_field_before_any_job(self):
        saved, st.sqlite3 = st.sqlite3, PsqlAsSqlite()
        try:
            super().test_bad_studies_refused_with_the_field_before_any_job()
        finally:
            st.sqlite3 = saved


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    dt.ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

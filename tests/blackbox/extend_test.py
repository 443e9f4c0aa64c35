#!/usr/bin/env python3
"""Black-box tests of extending a job (POST /api/v1/jobs/{id}/extend) through `alad serve`: a
job of 100 generations extended to 300 equals, statistics and genomes, a job that had 300 from
the start; its event stream goes on past the first `end`; the refusals name what was wrong.
Python 3 standard library only (and the OpenAPI checker of daemon_test.py).

    python3 extend_test.py --alad build/server/alad [-v] [TestName ...]
"""

import argparse
import os
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import daemon_test as dt  # noqa: E402  (the Daemon helper and the test case base)

# Two runs; with 60 genomes neither solves (age 500) within 300 generations, so both stop at
# their limit and both are extended. The lockstep variant is extended whole.
JOB = {"name": "extend", "runs": 2, "seed": 3, "ga": {"population": 60, "max_generations": 100}}


class ExtendTest(dt.DaemonTestCase):
    def reference(self, d, job, generations=300):
        ref_id = d.submit(dict(job, name="from-the-start",
                               ga=dict(job["ga"], max_generations=generations)))
        self.assertEqual(d.wait_job(ref_id, timeout=300)["status"], "completed")
        runs = [d.get("/api/v1/jobs/%d/runs/%d/best" % (ref_id, r))[2] for r in range(job["runs"])]
        return d.all_stats(ref_id), d.get("/api/v1/jobs/%d/best" % ref_id)[2], runs

    def extend_and_compare(self, d, job):
        job_id = d.submit(job)
        # Refused while it runs (or is queued), naming why.
        self.assertError(d.post("/api/v1/jobs/%d/extend" % job_id, {"max_generations": 300}),
                         409, "job_running")
        self.assertEqual(d.wait_job(job_id, timeout=300)["status"], "completed")
        first = dt.read_events(d, job_id)
        self.assertEqual(first[-1][1], "end")
        status, _, extended = d.post("/api/v1/jobs/%d/extend" % job_id, {"max_generations": 300})
        self.assertEqual(status, 200, extended)
        self.assertEqual(extended["config"]["ga"]["max_generations"], 300)
        self.assertIn(extended["status"], ("queued", "running"))
        done = d.wait_job(job_id, timeout=300)
        self.assertEqual(done["status"], "completed")
        reference = self.reference(d, job)
        self.assertSameResult(d, job_id, reference)
        # The stream read from the start goes past the first end to the last.
        events = dt.read_events(d, job_id)
        ends = [e for e in events if e[1] == "end"]
        self.assertEqual(len(ends), 2)
        self.assertEqual(events[-1][1], "end")
        return job_id, [r["generation"] for r in done["runs"]]

    def test_a_job_extended_to_300_equals_one_of_300_from_the_start(self):
        d = self.daemon().start()
        job_id, generations = self.extend_and_compare(d, JOB)
        self.assertEqual(generations, [300, 300])  # neither run solved: both went the distance
        # What an extension refuses, naming the field.
        url = "/api/v1/jobs/%d/extend" % job_id
        self.assertError(d.post(url, {"max_generations": 300}), 400, "invalid_parameter",
                         "max_generations")
        self.assertError(d.post(url, {"max_generations": "400"}), 400, "invalid_parameter",
                         "max_generations")
        self.assertError(d.post(url, {"max_generations": 400, "runs": 3}), 400,
                         "invalid_parameter", "runs")
        self.assertError(d.post(url, [400]), 400, "invalid_json")
        self.assertError(d.post("/api/v1/jobs/999/extend", {"max_generations": 400}), 404,
                         "not_found")

    def test_a_lockstep_job_is_extended_whole(self):
        d = self.daemon().start()
        # (Seed 8 solves after the extension, at generation 115: both runs stop there, as in the
        # job that had 300 from the start.)
        self.extend_and_compare(d, dict(JOB, name="lockstep", stop_when_solved="job", seed=8))

    def test_a_solved_job_has_nothing_to_extend(self):
        d = self.daemon().start()
        # A lockstep job that stopped when one of its runs solved: no run stopped at its limit.
        # (The lockstep job above: a run of seed 8 solves at generation 115.)
        job_id = d.submit(dict(JOB, name="solved", stop_when_solved="job", seed=8,
                               ga=dict(JOB["ga"], max_generations=200)))
        job = d.wait_job(job_id, timeout=300)
        self.assertTrue(any(r["solved"] for r in job["runs"]), job)
        self.assertLess(job["runs"][0]["generation"], 200, job)
        self.assertError(d.post("/api/v1/jobs/%d/extend" % job_id, {"max_generations": 400}),
                         409, "job_finished")

    def test_a_job_cancelled_while_it_ran_goes_on_when_extended(self):
        # Issue 26: the daemon kept the cancel and stopped the extension's runs as soon as they
        # were claimed; the job was "cancelled" again at once, where it had stopped.
        d = self.daemon().start()
        job = dict(JOB, name="cancelled", ga=dict(JOB["ga"], max_generations=2000))
        job_id = d.submit(job)
        while min(r["generation"] for r in d.job(job_id)["runs"]) < 5:
            time.sleep(0.02)
        status, _, cancelled = d.post("/api/v1/jobs/%d/cancel" % job_id)
        self.assertEqual(status, 200, cancelled)
        self.assertEqual(d.wait_job(job_id, timeout=60)["status"], "cancelled")
        status, _, extended = d.post("/api/v1/jobs/%d/extend" % job_id,
                                     {"max_generations": 2001})
        self.assertEqual(status, 200, extended)
        done = d.wait_job(job_id, timeout=300)
        self.assertEqual(done["status"], "completed", done)
        self.assertSameResult(d, job_id, self.reference(d, job, generations=2001))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    dt.ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The Python client (clients/python/ala) against the real daemon: `alad serve` on a free port
with a fresh database, every call over real HTTP. Standard library only (pandas where installed).

    python3 client_test.py --alad build/server/alad [-v] [TestName ...]
"""

import argparse
import csv
import http.client
import io
import json
import os
import socket
import sys
import threading
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # the package from this source tree
sys.path.insert(0, HERE)

import ala  # noqa: E402
from alad_process import AladProcess  # noqa: E402

ALAD = None  # from the command line
DAEMON = None  # one daemon for the module; tests that need their own start it

SMALL_JOB = {"name": "client-small", "runs": 2, "seed": 3,
             "ga": {"population": 50, "max_generations": 30}}
# Runs until cancelled: a world without energy cells, where nothing can be solved.
LONG_JOB = {"name": "client-long", "runs": 1, "seed": 2, "world": {"layout": ["H0", "00"]},
            "ga": {"population": 200, "max_generations": 100000}}
STUDY = {"name": "client-study", "seeds": 2, "runs_per_job": 2,
         "base": {"ga": {"population": 40, "max_generations": 20}},
         "variants": {"torus": {}, "bounded": {"world": {"topology": "bounded"}}}}


def setUpModule():
    global DAEMON
    DAEMON = AladProcess(ALAD).__enter__()


def tearDownModule():
    DAEMON.__exit__(None, None, None)


def raw_get(port, path):
    """A GET without the client: (status, headers, body bytes)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    try:
        conn.request("GET", path)
        r = conn.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        conn.close()


class CuttingProxy:
    """A TCP proxy in front of the daemon that drops the first `cuts` connections after
    `after_bytes` bytes of their answer, and keeps every request head it forwarded."""

    def __init__(self, port, cuts, after_bytes):
        self.upstream = port
        self.cuts = cuts
        self.after_bytes = after_bytes
        self.requests = []
        self.listener = socket.create_server(("127.0.0.1", 0))
        self.url = "http://127.0.0.1:%d" % self.listener.getsockname()[1]
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        while True:
            try:
                client, _ = self.listener.accept()
            except OSError:
                return
            cut = len(self.requests) < self.cuts
            self.requests.append(b"")
            threading.Thread(target=self._serve, args=(client, len(self.requests) - 1, cut),
                             daemon=True).start()

    def _serve(self, client, index, cut):
        server = socket.create_connection(("127.0.0.1", self.upstream))
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = client.recv(65536)
            if not chunk:
                break
            head += chunk
        self.requests[index] = head
        server.sendall(head)
        sent = 0
        try:
            while True:
                chunk = server.recv(65536)
                if not chunk:
                    break
                if cut and sent + len(chunk) >= self.after_bytes:
                    client.sendall(chunk[:self.after_bytes - sent])
                    break
                client.sendall(chunk)
                sent += len(chunk)
        finally:
            try:
                client.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass  # the client hung up first
            client.close()
            server.close()

    def last_event_ids(self):
        """The Last-Event-ID of each request forwarded (None where it had none)."""
        ids = []
        for head in self.requests:
            found = None
            for line in head.decode("latin-1").split("\r\n"):
                name, _, value = line.partition(":")
                if name.lower() == "last-event-id":
                    found = value.strip()
            ids.append(found)
        return ids

    def close(self):
        self.listener.close()


class ClientTestCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = ala.Client(DAEMON.url)

    def assertProblem(self, call, status, code, field=None):
        with self.assertRaises(ala.ApiError) as caught:
            call()
        e = caught.exception
        self.assertEqual((e.status, e.code), (status, code), e)
        self.assertEqual(e.problem["status"], status)
        self.assertEqual(e.type, "https://ala.invalid/problems/" + code)
        self.assertTrue(e.title)
        self.assertTrue(e.detail)
        if field is not None:
            self.assertEqual(e.field, field, e)
        return e


class JobTest(ClientTestCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.submitted = cls.client.submit(SMALL_JOB)
        cls.job = cls.client.wait(cls.submitted.id, timeout=60)

    def test_submit_answers_a_queued_job_with_its_whole_configuration(self):
        j = self.submitted
        self.assertIsInstance(j, ala.Job)
        self.assertEqual(j.name, "client-small")
        self.assertIn(j.status, ("queued", "running"))
        self.assertEqual(j.config["ga"]["population"], 50)
        self.assertEqual(j.config["agent"]["max_age"], 500)  # a default, filled in
        self.assertEqual(len(j.runs), 2)
        self.assertIsInstance(j.runs[0], ala.Run)

    def test_wait_returns_the_finished_job(self):
        j = self.job
        self.assertEqual(j.status, "completed")
        self.assertTrue(j.done)
        self.assertEqual([r.status for r in j.runs], ["completed", "completed"])
        self.assertEqual([r.seed for r in j.runs], [3, 4])
        self.assertEqual(j.best, max(r.best for r in j.runs))
        self.assertIsNotNone(j.finished_at)
        self.assertEqual(j.raw["id"], j.id)

    def test_wait_times_out(self):
        job = self.client.submit(LONG_JOB)
        try:
            with self.assertRaises(TimeoutError):
                self.client.wait(job.id, timeout=0.3)
        finally:
            self.client.cancel(job.id)

    def test_list_pages_and_filters(self):
        page = self.client.jobs(limit=1)
        self.assertIsInstance(page, ala.JobList)
        self.assertEqual(len(page.jobs), 1)
        ids = [j.id for j in self.client.iter_jobs()]
        self.assertIn(self.job.id, ids)
        self.assertEqual(ids, sorted(ids, reverse=True))
        completed = self.client.jobs(status="completed").jobs
        self.assertTrue(all(j.status == "completed" for j in completed))
        self.assertIn(self.job.id, [j.id for j in completed])

    def test_idempotency_key_replays_and_conflicts(self):
        config = dict(SMALL_JOB, name="client-idem")
        first = self.client.submit(config, idempotency_key="client-test-1")
        again = self.client.submit(config, idempotency_key="client-test-1")
        self.assertEqual(first.id, again.id)
        e = self.assertProblem(
            lambda: self.client.submit(dict(config, seed=99), idempotency_key="client-test-1"),
            409, "idempotency_conflict", "Idempotency-Key")
        self.assertIn("Idempotency-Key", str(e))

    def test_errors_carry_the_problem_details(self):
        e = self.assertProblem(lambda: self.client.submit({"ga": {"population": 1}}), 400,
                               "invalid_config", "ga.population")
        self.assertIn("between 2 and 100000", e.detail)
        self.assertIn("ga.population", str(e))
        self.assertProblem(lambda: self.client.job(999999), 404, "not_found")
        self.assertProblem(lambda: self.client.jobs(status="finished"), 400,
                           "invalid_parameter", "status")
        self.assertProblem(lambda: self.client.stats(self.job.id, run=7), 404, "not_found", "run")
        self.assertProblem(lambda: self.client.best_life(self.job.id, world=3), 400,
                           "invalid_parameter", "world")

    def test_cancel_then_delete(self):
        job = self.client.submit(LONG_JOB)
        cancelled = self.client.cancel(job.id)
        self.assertEqual(cancelled.status, "cancelled")
        self.assertProblem(lambda: self.client.cancel(self.job.id), 409, "job_finished")
        self.client.delete(job.id)
        self.assertProblem(lambda: self.client.job(job.id), 404, "not_found")

    def test_extend(self):
        job = self.client.submit({"runs": 1, "seed": 2, "ga": {"population": 20, "max_generations": 5}})
        self.client.wait(job.id, timeout=60)
        extended = self.client.extend(job.id, 12)
        self.assertEqual(extended.config["ga"]["max_generations"], 12)
        done = self.client.wait(job.id, timeout=60)
        self.assertEqual(done.status, "completed")
        self.assertEqual(done.runs[0].generation, 12)
        self.assertProblem(lambda: self.client.extend(job.id, 12), 400, "invalid_parameter",
                           "max_generations")

    def test_tags_filter_the_list_and_the_summary_is_light(self):
        tagged = self.client.submit({"name": "client-tagged", "runs": 1, "tags": ["x-1", "shared"],
                                     "metadata": {"by": "client_test"},
                                     "ga": {"population": 10, "max_generations": 2}})
        self.assertEqual(tagged.config["metadata"], {"by": "client_test"})
        page = self.client.jobs(tag="x-1")
        self.assertEqual([j.id for j in page.jobs], [tagged.id])
        brief = self.client.jobs(name="client-tagged", summary=True).jobs
        self.assertEqual([(j.id, j.tags, j.runs) for j in brief], [(tagged.id, ["x-1", "shared"], 1)])
        self.assertEqual(self.client.jobs(tag="no-such-tag").jobs, [])

    def test_service_routes(self):
        self.assertTrue(self.client.live())
        self.assertTrue(self.client.ready())
        self.assertEqual(self.client.defaults()["ga"]["population"], 500)
        self.assertEqual(set(self.client.version()), {"version", "commit"})
        self.assertEqual(self.client.openapi()["openapi"][:4], "3.1.")
        self.assertIn("ala_generations_total", self.client.metrics())


def free_closed_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class StatsTest(ClientTestCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.job = cls.client.wait(cls.client.submit(dict(SMALL_JOB, name="stats")).id, 60)
        status, _, body = raw_get(DAEMON.port, "/api/v1/jobs/%d/stats?limit=10000" % cls.job.id)
        assert status == 200
        cls.expected = json.loads(body)["stats"]  # what the daemon holds, straight from it

    def test_stats_are_every_generation_in_order(self):
        stats = self.client.stats(self.job.id)
        self.assertEqual(len(stats), 60)
        self.assertIsInstance(stats[0], ala.Generation)
        self.assertEqual([g.record() for g in stats], self.expected)
        self.assertEqual([(g.run, g.generation) for g in stats],
                         [(r, g) for r in range(2) for g in range(1, 31)])

    def test_paging_gives_the_same_records(self):
        self.assertEqual(self.client.stats_records(self.job.id, page_size=7), self.expected)
        self.assertEqual(self.client.stats_records(self.job.id, run=1, page_size=4),
                         [s for s in self.expected if s["run"] == 1])
        self.assertEqual(self.client.stats_records(self.job.id, after=25, page_size=2),
                         [s for s in self.expected if s["generation"] > 25])

    def test_frame_has_a_row_a_generation(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            self.skipTest("pandas is not installed")
        frame = self.client.stats_frame(self.job.id)
        self.assertEqual(len(frame), 60)
        self.assertEqual(list(frame.columns[:4]), ["run", "generation", "best", "mean"])
        self.assertEqual(frame.groupby("run").generation.max().tolist(), [30, 30])
        self.assertEqual(frame.best.max(), self.job.best)

    def test_csv_holds_the_same_numbers(self):
        text = self.client.stats_csv(self.job.id)
        rows = list(csv.DictReader(io.StringIO(text)))
        self.assertEqual(len(rows), 60)
        for row, record in zip(rows, self.expected):
            self.assertEqual(set(row), set(record))
            for k, v in record.items():
                self.assertEqual(float(row[k]), float(v), k)
        one_run = list(csv.DictReader(io.StringIO(self.client.stats_csv(self.job.id, run=1,
                                                                       after=28))))
        self.assertEqual([(r["run"], r["generation"]) for r in one_run], [("1", "29"), ("1", "30")])


class EventsTest(ClientTestCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.job = cls.client.wait(cls.client.submit(dict(SMALL_JOB, name="events")).id, 60)
        cls.events = list(cls.client.events(cls.job.id))

    def test_a_finished_job_replays_its_events_and_ends(self):
        kinds = [e.kind for e in self.events]
        self.assertEqual(kinds[-1], "end")
        self.assertEqual(self.events[-1].data, {"job": self.job.id, "status": "completed",
                                                "best": self.job.best})
        ids = [e.id for e in self.events]
        self.assertEqual(ids, sorted(set(ids)))
        generations = [e.data for e in self.events if e.kind == "generation"]
        # Each generation once (the runs' generations interleave in the stream).
        self.assertEqual(sorted((g.record() for g in generations),
                                key=lambda r: (r["run"], r["generation"])),
                         [g.record() for g in self.client.stats(self.job.id)])

    def test_generations_follow_a_running_job_live(self):
        job = self.client.submit(dict(SMALL_JOB, name="live", ga={"population": 100,
                                                                  "max_generations": 60}))
        seen = [(g.run, g.generation) for g in self.client.generations(job.id)]
        self.assertEqual(sorted(seen), [(r, g) for r in range(2) for g in range(1, 61)])
        self.assertEqual(self.client.job(job.id).status, "completed")

    def test_last_event_id_starts_after_it(self):
        middle = self.events[len(self.events) // 2]
        rest = list(self.client.events(self.job.id, last_event_id=middle.id))
        self.assertEqual([e.id for e in rest], [e.id for e in self.events if e.id > middle.id])

    def test_a_dropped_stream_resumes_with_last_event_id(self):
        # The proxy drops the first two connections part-way (mid-event: 3000 bytes is not on an
        # event's boundary); the client reconnects with the last id it completed each time.
        proxy = CuttingProxy(DAEMON.port, cuts=2, after_bytes=3000)
        try:
            got = list(ala.Client(proxy.url).events(self.job.id))
        finally:
            proxy.close()
        self.assertEqual([(e.id, e.kind, e.data) for e in got],
                         [(e.id, e.kind, e.data) for e in self.events])
        resumed = proxy.last_event_ids()
        self.assertEqual(len(resumed), 3, resumed)
        self.assertIsNone(resumed[0])
        ids = [e.id for e in self.events]
        self.assertIn(int(resumed[1]), ids)
        self.assertLess(int(resumed[1]), int(resumed[2]))

    def test_a_stream_that_never_comes_back_raises(self):
        proxy = CuttingProxy(DAEMON.port, cuts=100, after_bytes=10)
        try:
            with self.assertRaises((ConnectionError, http.client.HTTPException, OSError)):
                list(ala.Client(proxy.url).events(self.job.id, reconnects=1))
        finally:
            proxy.close()
        self.assertEqual(len(proxy.requests), 2)  # the first try and one reconnection

    def test_a_deleted_job_raises_not_found(self):
        self.assertProblem(lambda: list(self.client.events(999999)), 404, "not_found")


class GenomeTest(ClientTestCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.job = cls.client.wait(cls.client.submit(dict(SMALL_JOB, name="genomes")).id, 60)

    def test_best_genome_is_a_genome_file_of_the_job(self):
        best = self.client.best(self.job.id)
        self.assertEqual((best["format"], best["version"]), ("ala-genome", 1))
        self.assertEqual(best["fitness"], self.job.best)
        self.assertEqual(best["run"], self.job.best_run)
        run1 = self.client.best(self.job.id, run=1)
        self.assertEqual(run1["run"], 1)
        self.assertEqual(run1["fitness"], self.job.runs[1].best)

    def test_evaluate_lives_the_best_genome_as_best_life_does(self):
        best = self.client.best(self.job.id)
        life = self.client.best_life(self.job.id)
        self.assertEqual(life["age"], best["fitness"])
        self.assertEqual(len(life["steps"]), life["age"])
        again = self.client.evaluate(best, config=self.job.config)
        self.assertEqual(again, life)
        self.assertEqual(self.client.evaluate(best)["age"], life["age"])  # Table 1's world
        e = self.assertProblem(lambda: self.client.evaluate(dict(best, genes=[1.0])), 400,
                               "invalid_genome")
        self.assertTrue(e.field.startswith("genome"), e.field)

    def test_ceiling_of_the_training_world_and_no_test_worlds(self):
        # Table 1's world: an agent that knows it lives for ever; the one world's path is known.
        c = self.client.ceiling(self.job.id, worlds="training")
        self.assertEqual((c["set"], c["worlds"], c["survivable"], c["for_ever"]),
                         ("training", 1, 1, 1))
        self.assertEqual(c["blind"]["survivable"], 1)
        self.assertProblem(lambda: self.client.ceiling(self.job.id), 400, "invalid_parameter")

    def test_evaluate_in_several_worlds(self):
        best = self.client.best(self.job.id)
        lives = self.client.evaluate(best, worlds=[{"generate": {"count": 3, "seed": 5}}])
        self.assertEqual(len(lives["lives"]), 3)
        self.assertEqual(lives["mean_age"], sum(l["age"] for l in lives["lives"]) / 3)


class StudyTest(ClientTestCase):
    def test_a_study_from_submit_to_result(self):
        submitted = self.client.submit_study(STUDY, idempotency_key="client-study-1")
        self.assertIsInstance(submitted, ala.Study)
        self.assertEqual(len(submitted.jobs), 2)
        self.assertEqual({j.variant for j in submitted.jobs}, {"torus", "bounded"})
        replay = self.client.submit_study(STUDY, idempotency_key="client-study-1")
        self.assertEqual(replay.id, submitted.id)
        study = self.client.wait_study(submitted.id, timeout=60)
        self.assertEqual(study.status, "completed")
        self.assertEqual(study.definition["seeds"], {"torus": 2, "bounded": 2})
        result = self.client.study_result(study.id)
        self.assertEqual(result["runs_finished"], 4)
        self.assertEqual([a["arm"] for a in result["arms"]], ["torus", "bounded"])
        flipped = self.client.study_result(study.id, compare=("bounded", "torus"))
        self.assertEqual(flipped["verdict"]["arms"], ["bounded", "torus"])
        rows = list(csv.DictReader(io.StringIO(self.client.study_csv(study.id))))
        self.assertEqual([r["arm"] for r in rows], ["torus", "bounded"])
        runs = list(csv.DictReader(io.StringIO(self.client.study_csv(study.id, "runs"))))
        self.assertEqual(len(runs), 4)
        listed, _ = self.client.studies()
        self.assertIn(study.id, [s.id for s in listed])
        for job in study.jobs:
            self.assertEqual(self.client.job(job.id).study["id"], study.id)
        self.assertProblem(lambda: self.client.cancel_study(study.id), 409, "job_finished")
        self.client.delete_study(study.id)
        self.assertProblem(lambda: self.client.study(study.id), 404, "not_found")

    def test_a_bad_study_names_its_field(self):
        self.assertProblem(lambda: self.client.submit_study({"seeds": 0}), 400, "invalid_study",
                           "seeds")

    def test_study_tags_filter_the_list_and_pass_to_its_jobs(self):
        labelled = dict(STUDY, name="client-labelled", tags=["client-s1", "shared"],
                        metadata={"by": "client_test"})
        study = self.client.submit_study(labelled)
        self.assertEqual(study.tags, ["client-s1", "shared"])
        self.assertEqual(study.metadata, {"by": "client_test"})
        listed, _ = self.client.studies(tag="client-s1")
        self.assertEqual([(s.id, s.tags) for s in listed], [(study.id, ["client-s1", "shared"])])
        self.assertEqual([s.id for s in self.client.studies(name="client-labelled")[0]],
                         [study.id])
        self.assertEqual(self.client.studies(tag="client-s1", name="client-study")[0], [])
        jobs = self.client.jobs(tag="client-s1", summary=True).jobs
        self.assertEqual(sorted(j.id for j in jobs), sorted(j.id for j in study.jobs))
        self.assertEqual({tuple(j.tags) for j in jobs}, {("client-s1", "shared")})
        self.assertProblem(lambda: self.client.submit_study(dict(STUDY, tags=["a b"])), 400,
                           "invalid_study", "tags[0]")
        plain = self.client.submit_study(dict(STUDY, name="client-plain"))
        self.assertEqual((plain.tags, plain.metadata), ([], None))
        for s in (study, plain):
            self.client.wait_study(s.id, timeout=60)
            self.client.delete_study(s.id)


class TokenTest(unittest.TestCase):
    def test_the_token_is_sent_and_a_missing_one_is_unauthorized(self):
        with AladProcess(ALAD, token="client-secret-token") as d:
            anonymous = ala.Client(d.url)
            with self.assertRaises(ala.ApiError) as caught:
                anonymous.jobs()
            self.assertEqual((caught.exception.status, caught.exception.code),
                             (401, "unauthorized"))
            self.assertEqual(caught.exception.field, "Authorization")
            client = ala.Client(d.url, token="client-secret-token")
            job = client.wait(client.submit(dict(SMALL_JOB, runs=1)).id, timeout=60)
            self.assertEqual(job.status, "completed")
            self.assertEqual(sum(1 for _ in client.generations(job.id)), 30)


class BaseUrlTest(unittest.TestCase):
    def test_a_url_that_is_not_http_is_refused(self):
        with self.assertRaises(ValueError):
            ala.Client("ftp://example.invalid")
        with self.assertRaises(ValueError):
            ala.Client("localhost:8080")

    def test_a_daemon_that_is_not_there_is_an_os_error(self):
        client = ala.Client("http://127.0.0.1:%d" % free_closed_port(), timeout=5)
        with self.assertRaises(OSError):
            client.jobs()
        self.assertFalse(client.live())
        self.assertFalse(client.ready())


def main():
    global ALAD
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

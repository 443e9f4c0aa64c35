#!/usr/bin/env python3
"""Black-box tests of studies through `alad serve` (docs/studies.md, "Through the daemon"): the
real binary on a fresh database, spoken to over real HTTP. The result the daemon serves is
checked against figures recomputed here from the jobs' own statistics (GET /jobs/{id}/stats),
and against the same study on a daemon that was killed with SIGKILL while it ran. Python 3
standard library only.

    python3 study_test.py --alad build/server/alad [-v] [TestName ...]
"""

import argparse
import csv
import io
import math
import os
import sqlite3
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import daemon_test as dt  # noqa: E402  (the Daemon helper and the test case base)

# 3 variants x 5 seeds, one job of 5 runs each: about 8 s on two busy cores, long enough for
# kills in the middle. With max_age 40 the torus solves 3 of these 5 runs and the other arms
# none, so solved and failed figures and a p-value below 1 are all exercised.
STUDY = {
    "name": "blackbox",
    "seed": 7,
    "seeds": 5,
    "runs_per_job": 5,
    "base": {"agent": {"max_age": 40}, "ga": {"population": 150, "max_generations": 200}},
    "variants": {
        "torus": {},
        "bounded": {"world": {"topology": "bounded"}},
        "mutation": {"ga": {"gene_mutation_probability": 0.05}},
    },
    "compare": ["bounded", "torus"],
}
# Issue 16: an arm with held-out test worlds beside one without. The test worlds are the
# training world (Table 1's), the same layout bounded, and two generated 4x4 worlds, so that some
# best genomes survive some of them (seed 3: 1 of 4 for two runs, none for the third).
TABLE1_LAYOUT = ["H000", "0000", "000E", "0E00"]
TESTED_STUDY = {
    "name": "tested",
    "seed": 3,
    "seeds": 3,
    "runs_per_job": 3,
    "base": {"agent": {"max_age": 15}, "ga": {"population": 60, "max_generations": 40}},
    "variants": {
        "held-out": {"test_worlds": [
            {"layout": TABLE1_LAYOUT}, {"layout": TABLE1_LAYOUT, "topology": "bounded"},
            {"generate": {"rows": 4, "cols": 4, "count": 2, "seed": 9}}]},
        "plain": {},
    },
}
Z = 1.959963984540054


def wilson(solved, n):
    if n == 0:
        return [0.0, 1.0]
    p = solved / n
    denom = 1 + Z * Z / n
    centre = (p + Z * Z / (2 * n)) / denom
    half = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / denom
    return [max(0.0, centre - half), min(1.0, centre + half)]


def fisher(a, b, c, d):
    """Two-sided Fisher's exact test of [[a, b], [c, d]], as R's fisher.test computes it."""
    row1, col1, n = a + b, a + c, a + b + c + d

    def prob(x):
        return math.comb(col1, x) * math.comb(n - col1, row1 - x) / math.comb(n, row1)

    observed = prob(a)
    lo, hi = max(0, row1 - (n - col1)), min(row1, col1)
    return min(1.0, sum(prob(x) for x in range(lo, hi + 1) if prob(x) <= observed * (1 + 1e-7)))


def spread(values):
    if not values:
        return None
    v = sorted(values)
    m = len(v) // 2
    median = v[m] if len(v) % 2 else (v[m - 1] + v[m]) / 2
    return {"min": v[0], "median": median, "max": v[-1]}


def without_wall_time(result):
    """The result with every wall-clock figure taken out."""
    return {**result, "arms": [{k: v for k, v in a.items() if k != "wall_ms_to_solution"}
                               for a in result["arms"]]}


class StudyTest(dt.DaemonTestCase):
    def submit_study(self, d, study):
        status, headers, body = d.post("/api/v1/studies", study)
        self.assertEqual(status, 201, body)
        self.assertEqual(headers["Location"], "/api/v1/studies/%d" % body["id"])
        return body

    def wait_study(self, d, study_id, timeout=300):
        deadline = time.time() + timeout
        while time.time() < deadline:
            status, _, s = d.get("/api/v1/studies/%d" % study_id)
            self.assertEqual(status, 200, s)
            if s["status"] in ("completed", "cancelled", "failed"):
                return s
            time.sleep(0.1)
        raise AssertionError("study %d still %s" % (study_id, s["status"]))

    def recomputed(self, d, study):
        """The arms' figures and every p-value, from each job's own statistics."""
        arms = []
        for job in study["jobs"]:
            stats = d.all_stats(job["id"])
            runs = {}
            for s in stats:
                runs.setdefault(s["run"], []).append(s)
            solved, generations, failed_best, steps = 0, [], [], 0
            for rows in runs.values():
                rows.sort(key=lambda s: s["generation"])
                steps += sum(s["agent_steps"] for s in rows)
                if rows[-1]["solved"] > 0:
                    solved += 1
                    generations.append(rows[-1]["generation"])
                else:
                    failed_best.append(max(s["best"] for s in rows))
            n = len(d.job(job["id"])["runs"])  # one job per arm here: the arm's runs
            self.assertEqual(len(runs), n)
            arms.append({"arm": job["arm"], "planned": n, "finished": n, "solved": solved,
                         "rate": solved / n, "wilson_95": wilson(solved, n),
                         "generations_to_solution": spread(generations),
                         "failed_best_age": spread(failed_best), "agent_steps": steps})
        p = {}
        for i in range(len(arms)):
            for j in range(i + 1, len(arms)):
                a, b = arms[i]["solved"], arms[j]["solved"]
                na, nb = arms[i]["finished"], arms[j]["finished"]
                p[(arms[i]["arm"], arms[j]["arm"])] = fisher(a, na - a, b, nb - b)
        return arms, p

    def assertSameFigures(self, served, recomputed):
        self.assertIsNone(served["test"])  # STUDY has no test worlds
        self.assertEqual(served.keys() - {"wall_ms_to_solution", "test"}, recomputed.keys())
        for k, v in recomputed.items():
            if k == "wilson_95":
                for x, y in zip(served[k], v):
                    self.assertAlmostEqual(x, y, places=12, msg=k)
            elif isinstance(v, dict):
                for q in ("min", "median", "max"):
                    self.assertEqual(served[k][q], v[q], (k, q))
            else:
                self.assertEqual(served[k], v, (served["arm"], k))

    def test_study_completes_tagged_with_figures_from_the_jobs_stats(self):
        d = self.daemon().start()
        posted = self.submit_study(d, STUDY)
        self.assertEqual([j["arm"] for j in posted["jobs"]], ["torus", "bounded", "mutation"])
        self.assertEqual(posted["result"]["runs_planned"], 15)
        study = self.wait_study(d, posted["id"])
        self.assertEqual(study["status"], "completed")
        result = study["result"]
        self.assertTrue(result["complete"])
        self.assertEqual(result["runs_finished"], 15)

        # Every job is an ordinary job, in /jobs, tagged with the study and its variant.
        status, _, listing = d.get("/api/v1/jobs?limit=100")
        self.assertEqual(status, 200)
        listed = {j["id"]: j for j in listing["jobs"]}
        seeds = []
        for k, ref in enumerate(study["jobs"]):
            job = listed[ref["id"]]
            self.assertEqual(job["status"], "completed")
            self.assertEqual(job["name"], "blackbox/" + ref["variant"])
            tag = job["study"]
            self.assertEqual(tag["id"], study["id"])
            self.assertEqual(tag["study"], "blackbox")
            self.assertEqual(tag["variant"], ref["variant"])
            self.assertEqual(tag["arm"], ref["arm"])
            self.assertEqual(tag["job"], k)
            seeds += [r["seed"] for r in job["runs"]]
        # No two runs share a seed: the study's 15 runs have the seeds 7 .. 21.
        self.assertEqual(sorted(seeds), list(range(7, 22)))

        arms, p = self.recomputed(d, study)
        self.assertEqual(len(result["arms"]), 3)
        for served, mine in zip(result["arms"], arms):
            self.assertSameFigures(served, mine)
        for c in result["comparisons"]:
            self.assertAlmostEqual(c["p_value"], p[tuple(c["arms"])], places=12)
        self.assertEqual(result["verdict"]["arms"], ["bounded", "torus"])
        self.assertIn("bounded solved %d of 5" % arms[1]["solved"], result["verdict"]["text"])
        # Another pair on request, and the result as CSV.
        status, _, other = d.get("/api/v1/studies/%d?compare=torus,mutation" % study["id"])
        self.assertEqual(status, 200)
        self.assertEqual(other["result"]["verdict"]["arms"], ["torus", "mutation"])
        status, headers, csv = d.get("/api/v1/studies/%d/result.csv" % study["id"])
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/csv"))
        rows = csv.decode().strip().split("\n")
        self.assertEqual(len(rows), 4)
        self.assertTrue(rows[1].startswith("torus,torus,5,5,%d," % arms[0]["solved"]), rows[1])
        status, _, same = d.get("/api/v1/studies/%d?format=csv" % study["id"])
        self.assertEqual(same, csv)
        status, _, runs_csv = d.get("/api/v1/studies/%d/runs.csv" % study["id"])
        self.assertEqual(len(runs_csv.decode().strip().split("\n")), 16)
        # Listed, and a running study's job cannot be deleted alone: deleting the study removes
        # its jobs.
        status, _, studies = d.get("/api/v1/studies")
        self.assertEqual([s["id"] for s in studies["studies"]], [study["id"]])
        status, _, _ = d.request("DELETE", "/api/v1/studies/%d" % study["id"])
        self.assertEqual(status, 204)
        self.assertEqual(d.get("/api/v1/studies/%d" % study["id"])[0], 404)
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])

    def test_test_world_figures_equal_those_from_the_jobs_stats(self):
        d = self.daemon().start()
        study = self.wait_study(d, self.submit_study(d, TESTED_STUDY)["id"])
        self.assertEqual(study["status"], "completed")
        arms = {a["arm"]: a for a in study["result"]["arms"]}
        self.assertEqual(list(arms), ["held-out", "plain"])
        per_run = {}  # (arm, job index, run) -> (test_mean, test_survived) of the last generation
        for job in study["jobs"]:
            runs = {}
            for s in d.all_stats(job["id"]):
                runs.setdefault(s["run"], []).append(s)
            for run, rows in runs.items():
                last = max(rows, key=lambda s: s["generation"])
                if job["arm"] == "plain":
                    self.assertTrue(all("test_mean" not in s for s in rows), rows[0])
                else:
                    per_run[(job["arm"], job["job"], run)] = (last["test_mean"],
                                                              last["test_survived"])
        means = [m for m, _ in per_run.values()]
        survived = [f for _, f in per_run.values()]
        self.assertEqual(len(per_run), 3)
        self.assertEqual(arms["held-out"]["test"], {
            "lives": 4, "runs": 3, "mean_age": spread(means), "survived": spread(survived),
            "all_survived": sum(1 for f in survived if f == 1)})
        self.assertIsNone(arms["plain"]["test"])  # no test worlds: no figures, not zeros
        # Not a trivial sample: some test lives survived, not all, and the runs differ.
        self.assertGreater(sum(survived), 0)
        self.assertLess(max(survived), 1)
        self.assertGreater(len(set(means)), 1)
        sys.stderr.write("(held-out: test mean ages %s, survived %s) " % (means, survived))

        # The CSV forms: the same figures, empty cells for the arm without test worlds.
        status, _, text = d.get("/api/v1/studies/%d/result.csv" % study["id"])
        self.assertEqual(status, 200)
        rows = {r["arm"]: r for r in csv.DictReader(io.StringIO(text.decode()))}
        held = arms["held-out"]["test"]
        self.assertEqual(float(rows["held-out"]["test_mean_median"]), held["mean_age"]["median"])
        self.assertEqual(float(rows["held-out"]["test_survived_max"]), held["survived"]["max"])
        self.assertEqual(int(rows["held-out"]["test_lives"]), 4)
        self.assertEqual(int(rows["held-out"]["test_all_survived"]), held["all_survived"])
        self.assertEqual({k: v for k, v in rows["plain"].items() if k.startswith("test_")},
                         {k: "" for k in rows["plain"] if k.startswith("test_")})
        status, _, text = d.get("/api/v1/studies/%d/runs.csv" % study["id"])
        runs = list(csv.DictReader(io.StringIO(text.decode())))
        self.assertEqual(len(runs), 6)
        for r in runs:
            key = (r["arm"], int(r["job"]), int(r["run"]))
            if r["arm"] == "plain":
                self.assertEqual((r["test_mean"], r["test_survived"]), ("", ""))
            else:
                self.assertEqual((float(r["test_mean"]), float(r["test_survived"])),
                                 per_run[key])

    def test_kill9_in_the_middle_changes_nothing(self):
        clean = self.daemon("clean.db").start()
        clean_id = self.submit_study(clean, STUDY)["id"]
        reference = self.wait_study(clean, clean_id)  # the daemon stays up, idle

        d = self.daemon().start()
        study_id = self.submit_study(d, STUDY)["id"]
        kills = 0
        for wanted in (2, 7, 11):  # runs finished before each kill
            deadline = time.time() + 120
            while True:
                s = d.get("/api/v1/studies/%d" % study_id)[2]
                if s["status"] == "completed" or s["result"]["runs_finished"] >= wanted:
                    break
                self.assertLess(time.time(), deadline)
                time.sleep(0.02)
            if s["status"] != "completed":
                kills += 1
                d.kill9()
                d.start()
        self.assertGreaterEqual(kills, 2, "the kills should land while the study runs")
        sys.stderr.write("(%d kills landed while the study ran) " % kills)
        study = self.wait_study(d, study_id)
        logs = ""
        for name in os.listdir(self.workdir):
            if name.endswith(".log"):
                with open(os.path.join(self.workdir, name), errors="replace") as f:
                    logs += f.read()
        self.assertIn("resumes after generation", logs)
        self.assertEqual(study["status"], "completed")
        self.assertEqual(without_wall_time(study["result"]),
                         without_wall_time(reference["result"]))
        # The jobs' statistics agree generation by generation too.
        for mine, theirs in zip(study["jobs"], reference["jobs"]):
            self.assertEqual(dt.outcome(d.all_stats(mine["id"])),
                             dt.outcome(clean.all_stats(theirs["id"])))

    def test_bad_studies_refused_with_the_field_before_any_job(self):
        d = self.daemon(extra=["--max-study-jobs", "2"]).start()
        bad = [
            ({"variants": {"a": {}, "b": {"ga": {"populaton": 10}}}}, "variants.b.ga.populaton"),
            ({"variants": {"klein": {"world": {"topology": "klein"}}}},
             "variants.klein.world.topology"),
            ({"variants": {"small": {"ga": {"population": 3, "tournament_size": 5}}}},
             "variants.small.ga.tournament_size"),
            (STUDY, "runs_per_job"),  # 3 jobs, more than --max-study-jobs 2
            ({"variants": {"a": {}}, "seedz": 3}, "seedz"),
        ]
        for study, field in bad:
            response = d.post("/api/v1/studies", study)
            self.assertError(response, 400, "invalid_study", field)
            self.assertIn(field, response[2]["detail"])
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])
        self.assertEqual(d.get("/api/v1/studies")[2]["studies"], [])
        with sqlite3.connect(d.db) as db:
            self.assertEqual(db.execute("SELECT count(*) FROM jobs").fetchone()[0], 0)
            self.assertEqual(db.execute("SELECT count(*) FROM runs").fetchone()[0], 0)
            self.assertEqual(db.execute("SELECT count(*) FROM studies").fetchone()[0], 0)
        # Within the limit it is accepted: 2 jobs.
        ok = dict(STUDY, variants={"torus": {}, "bounded": {"world": {"topology": "bounded"}}})
        posted = self.submit_study(d, ok)
        self.assertEqual(len(posted["jobs"]), 2)

    def test_cancel_and_delete(self):
        d = self.daemon().start()
        base = {k: v for k, v in dt.LONG_JOB.items() if k not in ("name", "runs", "seed")}
        long_study = {"name": "long", "seeds": 2, "base": base, "variants": {"a": {}, "b": {}}}
        s = self.submit_study(d, long_study)
        deadline = time.time() + 30
        while d.get("/api/v1/studies/%d" % s["id"])[2]["status"] != "running":
            self.assertLess(time.time(), deadline)
            time.sleep(0.02)
        self.assertError(d.request("DELETE", "/api/v1/studies/%d" % s["id"]), 409, "job_running")
        status, _, cancelled = d.post("/api/v1/studies/%d/cancel" % s["id"])
        self.assertEqual(status, 200, cancelled)
        self.assertTrue(cancelled["cancelled"])
        final = self.wait_study(d, s["id"])
        self.assertEqual(final["status"], "cancelled")
        self.assertEqual([j["status"] for j in final["jobs"]], ["cancelled", "cancelled"])
        self.assertEqual(d.request("DELETE", "/api/v1/studies/%d" % s["id"])[0], 204)
        self.assertEqual(d.get("/api/v1/jobs")[2]["jobs"], [])
        self.assertError(d.get("/api/v1/studies/%d" % s["id"]), 404, "not_found")
        self.assertError(d.get("/api/v1/studies/abc"), 400, "invalid_id")

    def test_csv_downloads_replays_and_an_arm_that_never_solves(self):
        # Issue 26: CSVs say their charset and a file name; a replay is 201 as a job's is; an
        # arm of 0 solved of 3 has a Wilson lower bound of exactly 0 (it was 5.55e-17).
        d = self.daemon().start()
        study = {"name": "small", "seed": 2, "seeds": 3, "runs_per_job": 3,
                 "base": {"ga": {"population": 30, "max_generations": 10}},
                 "variants": {"starved": {"world": {"layout": ["H0", "00"]}}, "plain": {}}}
        headers = {"Idempotency-Key": "study-replay-1"}
        status, first_headers, first = d.post("/api/v1/studies", study, headers=headers)
        self.assertEqual(status, 201, first)
        self.assertNotIn("Idempotent-Replayed", first_headers)
        status, again_headers, again = d.post("/api/v1/studies", study, headers=headers)
        self.assertEqual(status, 201, again)
        self.assertEqual(again["id"], first["id"])
        self.assertEqual(again_headers["Idempotent-Replayed"], "true")
        self.assertEqual(again_headers["Location"], "/api/v1/studies/%d" % first["id"])
        self.assertEqual(len(d.get("/api/v1/studies")[2]["studies"]), 1)
        done = self.wait_study(d, first["id"])
        starved = done["result"]["arms"][0]
        self.assertEqual((starved["arm"], starved["solved"], starved["finished"]),
                         ("starved", 0, 3))
        self.assertEqual(starved["wilson_95"][0], 0)
        self.assertGreater(starved["wilson_95"][1], 0)
        for path, table in (("result.csv", "result"), ("comparisons.csv", "comparisons"),
                            ("runs.csv", "runs"), ("?format=csv", "result")):
            url = "/api/v1/studies/%d%s" % (first["id"], ("/" if "." in path else "") + path)
            status, got, body = d.get(url)
            self.assertEqual(status, 200, url)
            self.assertEqual(got["Content-Type"], "text/csv; charset=utf-8", url)
            self.assertEqual(got["Content-Disposition"],
                             'attachment; filename="study-%d-%s.csv"' % (first["id"], table))
            self.assertTrue(body.decode("utf-8").endswith("\r\n"))
        rows = list(csv.DictReader(io.StringIO(d.get("/api/v1/studies/%d/result.csv" %
                                                     first["id"])[2].decode())))
        self.assertEqual(rows[0]["wilson_low"], "0")

    def test_tags_and_metadata_find_the_study_and_its_jobs(self):
        # Issue 26: a study's tags and metadata; its jobs carry its tags, then their own.
        d = self.daemon().start()
        small = {"seeds": 1, "base": {"tags": ["own"], "ga": {"population": 10,
                                                               "max_generations": 3}}}
        tagged = self.submit_study(d, dict(small, name="tagged", tags=["senses", "v2"],
                                           metadata={"by": "ana", "round": 2}))
        self.assertEqual(tagged["tags"], ["senses", "v2"])
        self.assertEqual(tagged["metadata"], {"by": "ana", "round": 2})
        self.assertEqual(tagged["definition"]["tags"], ["senses", "v2"])
        plain = self.submit_study(d, dict(small, name="plain"))
        self.assertNotIn("tags", plain)
        self.assertNotIn("metadata", plain)
        self.assertNotIn("tags", plain["definition"])
        listed = lambda q: [s["id"] for s in d.get("/api/v1/studies" + q)[2]["studies"]]
        self.assertEqual(listed(""), [plain["id"], tagged["id"]])
        self.assertEqual(listed("?tag=senses"), [tagged["id"]])
        self.assertEqual(listed("?tag=own"), [])  # a tag of its jobs, not of the study
        self.assertEqual(listed("?name=plain"), [plain["id"]])
        self.assertEqual(listed("?name=plain&tag=v2"), [])
        self.assertEqual(d.get("/api/v1/studies?tag=v2")[2]["studies"][0]["tags"],
                         ["senses", "v2"])
        job_ids = [j["id"] for j in tagged["jobs"]]
        for job_id in job_ids:
            self.assertEqual(d.job(job_id)["config"]["tags"], ["senses", "v2", "own"])
        self.assertEqual(d.job(plain["jobs"][0]["id"])["config"]["tags"], ["own"])
        found = d.get("/api/v1/jobs?tag=senses&view=summary")[2]["jobs"]
        self.assertEqual([j["id"] for j in found], sorted(job_ids, reverse=True))
        self.assertEqual(len(d.get("/api/v1/jobs?tag=own")[2]["jobs"]), 2)
        # Refusals name the field, and nothing is stored.
        many = ["t%d" % i for i in range(20)]
        bad = [
            ({"tags": "senses"}, "tags"),
            ({"tags": ["two words"]}, "tags[0]"),
            ({"tags": ["a", "a"]}, "tags[1]"),
            ({"tags": ["x" * 65]}, "tags[0]"),
            ({"metadata": [1]}, "metadata"),
            ({"metadata": {"k": "v" * 4100}}, "metadata"),
            ({"tags": many, "base": {"tags": ["u%d" % i for i in range(13)]}}, "tags"),
        ]
        for study, field in bad:
            response = d.post("/api/v1/studies", dict(small, **study))
            self.assertError(response, 400, "invalid_study", field)
        self.assertEqual(len(d.get("/api/v1/studies")[2]["studies"]), 2)
        self.assertError(d.get("/api/v1/studies?tga=senses"), 400, "invalid_parameter", "tga")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    dt.ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

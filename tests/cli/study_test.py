#!/usr/bin/env python3
"""Black-box tests of `alad study`: the real binary, real files. Every figure of the study's
result is recomputed here from the jobs' own stats.jsonl and summary.json files.

Usage: study_test.py PATH_TO_ALAD
"""
import csv
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import unittest

ALAD = None
# 3 variants x 5 seeds, small enough to take well under a second; max_age 15 makes the torus
# and p05 arms solve often and the bounded one never.
STUDY = {
    "name": "demo",
    "seed": 11,
    "seeds": 5,
    "base": {"ga": {"population": 60, "max_generations": 40}, "agent": {"max_age": 15}},
    "variants": {
        "torus": {},
        "bounded": {"world": {"topology": "bounded"}},
        "p05": {"ga": {"gene_mutation_probability": 0.05}},
    },
    "compare": ["torus", "bounded"],
}
Z = 1.959963984540054


def alad(*args):
    return subprocess.run([ALAD, *args], capture_output=True, text=True, timeout=300)


def wilson(k, n):
    if n == 0:
        return (0.0, 1.0)
    p, d = k / n, 1 + Z * Z / n
    c = (p + Z * Z / (2 * n)) / d
    h = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def fisher(a, b, c, d):
    """Two-sided, as R's fisher.test: every table with these margins no more likely."""
    r1, c1, n = a + b, a + c, a + b + c + d

    def p(x):
        return math.comb(r1, x) * math.comb(n - r1, c1 - x) / math.comb(n, c1)
    lo, hi = max(0, c1 - (n - r1)), min(r1, c1)
    return min(1.0, sum(p(x) for x in range(lo, hi + 1) if p(x) <= p(a) * (1 + 1e-7)))


def spread(values):
    if not values:
        return None
    return {"min": min(values), "median": statistics.median(values), "max": max(values)}


def write_study(folder, name, study):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(study if isinstance(study, str) else json.dumps(study))
    return path


class StudyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.config = write_study(cls.tmp.name, "study.json", STUDY)
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = alad("study", "--config", cls.config, "--out", cls.out, "--threads", "2")
        with open(os.path.join(cls.out, "study.json")) as f:
            cls.doc = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def jobs(self):
        """Each job folder's summary and its stats records, by run."""
        out = []
        for j in range(len(self.doc["plan"]["jobs"])):
            folder = os.path.join(self.out, "jobs", str(j))
            with open(os.path.join(folder, "summary.json")) as f:
                summary = json.load(f)
            stats = {}
            with open(os.path.join(folder, "stats.jsonl")) as f:
                for line in f:
                    r = json.loads(line)
                    stats.setdefault(r["run"], []).append(r)
            out.append((summary, stats))
        return out

    def test_completes_and_prints_the_table_and_verdict(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for arm in ("torus", "bounded", "p05"):
            self.assertRegex(self.result.stdout, rf"(?m)^{arm} +\d+/5 ")
        self.assertIn("Verdict: torus solved", self.result.stdout)
        self.assertIn('study "demo": 15 of 15 runs finished in 3 jobs', self.result.stdout)
        self.assertIn("job 3/3: p05, seeds 21-25", self.result.stderr)

    def test_every_job_is_tagged_with_its_study_and_variant(self):
        variants = list(STUDY["variants"])
        for j, (summary, _) in enumerate(self.jobs()):
            tag = summary["study"]
            self.assertEqual(tag["study"], "demo")
            self.assertEqual(tag["variant"], variants[j])
            self.assertEqual(tag["arm"], variants[j])
            self.assertEqual(tag["job"], j)
            self.assertEqual(summary["config"]["name"], f"demo/{variants[j]}")
            self.assertEqual(summary["config"]["runs"], 5)
            self.assertEqual(summary["config"]["ga"]["population"], 60)
            self.assertEqual(set(summary["config"]),
                             {"name", "seed", "runs", "stop_when_solved", "world", "agent",
                              "network", "ga"})  # an ordinary job configuration
        self.assertEqual(self.jobs()[1][0]["config"]["world"]["topology"], "bounded")
        self.assertEqual(self.jobs()[2][0]["config"]["ga"]["gene_mutation_probability"], 0.05)

    def test_no_two_runs_share_a_seed(self):
        seeds = [r["seed"] for summary, _ in self.jobs() for r in summary["runs"]]
        self.assertEqual(sorted(seeds), list(range(11, 26)))

    def test_figures_equal_those_recomputed_from_the_jobs_own_stats(self):
        max_age = STUDY["base"]["agent"]["max_age"]
        arms = {}
        for summary, stats in self.jobs():
            for run in summary["runs"]:
                recs = stats[run["run"]]
                # the run's outcome from its own generation records
                self.assertEqual([r["generation"] for r in recs], list(range(1, len(recs) + 1)))
                solved = recs[-1]["best"] == max_age
                self.assertEqual(run["solved"], solved)
                self.assertEqual(run["generations"], len(recs))
                self.assertEqual(run["best"], max(r["best"] for r in recs))
                self.assertEqual(run["agent_steps"], sum(r["agent_steps"] for r in recs))
                arms.setdefault(summary["study"]["arm"], []).append(
                    dict(run, solved=solved, generations=len(recs)))
        result = self.doc["result"]
        self.assertTrue(result["complete"])
        self.assertEqual(result["runs_finished"], 15)
        by_label = {a["arm"]: a for a in result["arms"]}
        self.assertEqual(list(by_label), ["torus", "bounded", "p05"])
        for label, runs in arms.items():
            got = by_label[label]
            k, n = sum(r["solved"] for r in runs), len(runs)
            self.assertEqual((got["solved"], got["finished"], got["planned"]), (k, n, 5))
            self.assertAlmostEqual(got["rate"], k / n, places=12)
            for g, w in zip(got["wilson_95"], wilson(k, n)):
                self.assertAlmostEqual(g, w, places=12)
            self.assertEqual(got["generations_to_solution"],
                             spread([r["generations"] for r in runs if r["solved"]]))
            self.assertEqual(got["wall_ms_to_solution"],
                             spread([r["wall_ms"] for r in runs if r["solved"]]))
            self.assertEqual(got["failed_best_age"],
                             spread([r["best"] for r in runs if not r["solved"]]))
            self.assertEqual(got["agent_steps"], sum(r["agent_steps"] for r in runs))
        # the study is not trivial: some arms solve and some do not
        self.assertGreater(sum(a["solved"] for a in result["arms"]), 0)
        self.assertLess(sum(a["solved"] for a in result["arms"]), 15)
        for c in result["comparisons"]:
            a, b = (by_label[x] for x in c["arms"])
            p = fisher(a["solved"], a["finished"] - a["solved"], b["solved"],
                       b["finished"] - b["solved"])
            self.assertAlmostEqual(c["p_value"], p, places=12)
        self.assertEqual([c["arms"] for c in result["comparisons"]],
                         [["torus", "bounded"], ["torus", "p05"], ["bounded", "p05"]])
        verdict = result["verdict"]
        self.assertEqual(verdict["arms"], ["torus", "bounded"])
        self.assertIn(f"p = {verdict['p_value']:.3g}", verdict["text"])
        self.assertIn(verdict["text"], self.result.stdout)

    def test_each_job_is_an_ordinary_job_that_alad_train_repeats(self):
        for j, tag in enumerate(self.doc["plan"]["jobs"]):
            config = write_study(self.tmp.name, f"job{j}.json", tag["config"])
            out = os.path.join(self.tmp.name, f"train{j}")
            res = alad("train", "--config", config, "--out", out, "--threads", "2")
            self.assertEqual(res.returncode, 0, res.stderr)

            def records(folder):
                with open(os.path.join(folder, "stats.jsonl")) as f:
                    rows = [json.loads(line) for line in f]
                for r in rows:
                    del r["elapsed_ms"]
                return rows
            self.assertEqual(records(out), records(os.path.join(self.out, "jobs", str(j))))
            with open(os.path.join(out, "best.json")) as f, \
                    open(os.path.join(self.out, "jobs", str(j), "best.json")) as g:
                self.assertEqual(json.load(f), json.load(g))

    def test_csv_holds_the_same_figures(self):
        with open(os.path.join(self.out, "study.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        by_label = {a["arm"]: a for a in self.doc["result"]["arms"]}
        self.assertEqual([r["arm"] for r in rows], ["torus", "bounded", "p05"])
        for r in rows:
            a = by_label[r["arm"]]
            self.assertEqual(int(r["solved"]), a["solved"])
            self.assertEqual(int(r["finished"]), a["finished"])
            self.assertAlmostEqual(float(r["wilson_low"]), a["wilson_95"][0], places=12)
            self.assertEqual(int(r["agent_steps"]), a["agent_steps"])
            g = a["generations_to_solution"]
            self.assertEqual(r["generations_median"], "" if g is None else f"{g['median']:g}")
        with open(os.path.join(self.out, "runs.csv"), newline="") as f:
            runs = list(csv.DictReader(f))
        self.assertEqual(sorted(int(r["seed"]) for r in runs), list(range(11, 26)))
        with open(os.path.join(self.out, "comparisons.csv"), newline="") as f:
            self.assertEqual(len(list(csv.DictReader(f))), 3)

    def test_same_study_same_results_at_one_thread_and_compare_option(self):
        other = os.path.join(self.tmp.name, "one-thread")
        res = alad("study", "--config", self.config, "--out", other, "--threads", "1",
                   "--compare", "bounded,p05")
        self.assertEqual(res.returncode, 0, res.stderr)

        def outcome(folder):
            with open(os.path.join(folder, "runs.csv"), newline="") as f:
                return [{k: v for k, v in r.items() if k != "wall_ms"} for r in csv.DictReader(f)]
        self.assertEqual(outcome(self.out), outcome(other))
        with open(os.path.join(other, "study.json")) as f:
            self.assertEqual(json.load(f)["result"]["verdict"]["arms"], ["bounded", "p05"])

    def test_bad_studies_are_refused_with_the_field_before_any_output(self):
        cases = [
            ({"variants": {"bounded": {"world": {"topolgy": "bounded"}}}},
             "variants.bounded.world.topolgy: unknown field"),
            ({"variants": {"bounded": {"world": {"topology": "klein"}}}},
             "variants.bounded.world.topology: must be one of"),
            ({"variants": {"small": {"ga": {"population": 3}}}},
             "variants.small.ga.tournament_size: must be at most ga.population (3)"),
            ({"seeds": 50, "variants": {"a": {}, "b": {}}}, "seeds: the study makes 100 runs"),
            ({"grid": {"ga.gene_mutation_probability": [0.01, 2]}},
             "grid.ga.gene_mutation_probability[1]: must be between 0 and 1"),
            ({"base": {"runs": 3}}, "base.runs: set by the study"),
            ({"budget": 1}, "budget: unknown field"),
            ("{\"seeds\": ", "not valid JSON"),
        ]
        for i, (study, expected) in enumerate(cases):
            with self.subTest(expected=expected):
                path = write_study(self.tmp.name, f"bad{i}.json", study)
                out = os.path.join(self.tmp.name, f"bad-out{i}")
                res = alad("study", "--config", path, "--out", out, "--max-runs", "60")
                self.assertEqual(res.returncode, 2, res.stderr)
                self.assertIn(f"alad study: {path}: {expected}", res.stderr)
                self.assertEqual(res.stderr.count("\n"), 1, res.stderr)
                self.assertFalse(os.path.exists(out), "output created for a refused study")

    def test_a_folder_with_results_in_it_is_refused_untouched(self):
        before = sorted(os.listdir(self.out))
        res = alad("study", "--config", self.config, "--out", self.out)
        self.assertEqual(res.returncode, 2)
        self.assertIn("exists and is not an empty folder", res.stderr)
        self.assertEqual(sorted(os.listdir(self.out)), before)

    def test_unknown_compare_arm_is_refused(self):
        res = alad("study", "--config", self.config, "--out", os.path.join(self.tmp.name, "c"),
                   "--compare", "torus,klein")
        self.assertEqual(res.returncode, 2)
        self.assertIn("--compare: must be two different arms", res.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "c")))


class TestWorldsStudyTest(unittest.TestCase):
    """Issue 16: an arm with held-out test worlds reports its best genomes' figures there, taken
    from each run's last generation in stats.jsonl; an arm without them reports none."""

    def test_test_world_figures_equal_those_from_the_jobs_stats(self):
        study = {"name": "tested", "seed": 3, "seeds": 4,
                 "base": {"agent": {"max_age": 15}, "ga": {"population": 60, "max_generations": 40},
                          "episodes": 2},
                 "variants": {"plain": {},
                              "held-out": {"test_worlds": [
                                  {"layout": ["H000", "0000", "000E", "0E00"]},
                                  {"generate": {"rows": 4, "cols": 4, "count": 2, "seed": 9}}]}}}
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            res = alad("study", "--config", write_study(tmp, "s.json", study), "--out", out,
                       "--threads", "2")
            self.assertEqual(res.returncode, 0, res.stderr)
            with open(os.path.join(out, "study.json")) as f:
                arms = {a["arm"]: a for a in json.load(f)["result"]["arms"]}
            lasts, summaries = [], []
            with open(os.path.join(out, "jobs", "1", "stats.jsonl")) as f:
                records = [json.loads(line) for line in f]
            with open(os.path.join(out, "jobs", "1", "summary.json")) as f:
                summary = json.load(f)
            for run in summary["runs"]:
                last = max((r for r in records if r["run"] == run["run"]),
                           key=lambda r: r["generation"])
                self.assertEqual((run["test_mean"], run["test_survived"]),
                                 (last["test_mean"], last["test_survived"]))
                lasts.append(last)
            means = [r["test_mean"] for r in lasts]
            survived = [r["test_survived"] for r in lasts]
            self.assertEqual(arms["held-out"]["test"], {
                "lives": 6, "runs": 4, "mean_age": spread(means), "survived": spread(survived),
                "all_survived": sum(1 for x in survived if x == 1)})
            self.assertIsNone(arms["plain"]["test"])
            self.assertGreater(sum(survived), 0, survived)  # some test lives survived
            with open(os.path.join(out, "jobs", "0", "stats.jsonl")) as f:
                self.assertNotIn("test_mean", f.read())
            self.assertIn("Test worlds (each run's best genome):", res.stdout)
            self.assertRegex(res.stdout, r"(?m)^held-out +6 +4/4 ")
            self.assertNotRegex(res.stdout, r"(?m)^plain +6 ")
            with open(os.path.join(out, "study.csv"), newline="") as f:
                rows = {r["arm"]: r for r in csv.DictReader(f)}
            self.assertEqual(float(rows["held-out"]["test_mean_min"]), min(means))
            self.assertEqual(rows["plain"]["test_mean_min"], "")
            with open(os.path.join(out, "runs.csv"), newline="") as f:
                runs = list(csv.DictReader(f))
            self.assertEqual([float(r["test_mean"]) for r in runs if r["arm"] == "held-out"],
                             means)
            self.assertEqual({r["test_mean"] for r in runs if r["arm"] == "plain"}, {""})


class StudyOptionsTest(unittest.TestCase):
    """Issue 26: --json, -q and --force as `alad train` has them; Ctrl-C exits 130."""

    SMALL = {"name": "opts", "seed": 3, "seeds": 2, "runs_per_job": 2,
             "base": {"ga": {"population": 20, "max_generations": 5}},
             "variants": {"a": {}, "b": {"world": {"topology": "bounded"}}}}

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.config = write_study(self.tmp.name, "s.json", self.SMALL)
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def test_json_prints_the_study_json_with_its_totals(self):
        res = alad("study", "--config", self.config, "--out", self.out, "--json", "--threads", "1")
        self.assertEqual(res.returncode, 0, res.stderr)
        doc = json.loads(res.stdout)  # the whole of stdout is one JSON document
        with open(os.path.join(self.out, "study.json")) as f:
            written = json.load(f)
        self.assertEqual({k: doc[k] for k in written}, written)
        self.assertEqual(doc["out"], self.out)
        self.assertIs(doc["interrupted"], False)
        self.assertGreater(doc["wall_ms"], 0)
        self.assertEqual(doc["result"]["runs_finished"], 4)
        self.assertIn('study "opts": 2 arms, 4 runs in 2 jobs, 1 thread\n', res.stderr)

    def test_quiet_prints_nothing_and_force_replaces_an_earlier_study(self):
        res = alad("study", "--config", self.config, "--out", self.out, "-q")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual((res.stdout, res.stderr), ("", ""))
        with open(os.path.join(self.out, "notes.txt"), "w") as f:
            f.write("mine")
        res = alad("study", "--config", self.config, "--out", self.out, "--quiet")
        self.assertEqual(res.returncode, 2)
        self.assertIn("--force", res.stderr)
        one_arm = write_study(self.tmp.name, "one.json", dict(self.SMALL, variants={"a": {}}))
        res = alad("study", "--config", one_arm, "--out", self.out, "--quiet", "--force")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(self.out, "jobs"))), ["0"])  # not 0, 1
        with open(os.path.join(self.out, "notes.txt")) as f:
            self.assertEqual(f.read(), "mine")  # not the study's: left alone

    def test_ctrl_c_exits_130_and_the_study_json_says_interrupted(self):
        long_study = write_study(self.tmp.name, "long.json", {
            "seeds": 1, "base": {"world": {"layout": ["H0", "00"]},
                                 "ga": {"population": 100, "max_generations": 100000}}})
        proc = subprocess.Popen([ALAD, "study", "--config", long_study, "--out", self.out,
                                 "--threads", "1", "-q"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        stats = os.path.join(self.out, "jobs", "0", "stats.jsonl")
        deadline = time.time() + 30
        while not (os.path.exists(stats) and os.path.getsize(stats) > 0):
            self.assertLess(time.time(), deadline, "no generation written")
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=30)
        self.assertEqual(proc.returncode, 130, stderr)
        with open(os.path.join(self.out, "study.json")) as f:
            self.assertIs(json.load(f)["interrupted"], True)


if __name__ == "__main__":
    ALAD = sys.argv.pop(1)
    unittest.main(verbosity=2)

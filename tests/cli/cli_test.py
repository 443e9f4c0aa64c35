#!/usr/bin/env python3
"""Black-box tests of `alad train` and `alad evaluate`: the real binary, real files.

Usage: cli_test.py PATH_TO_ALAD
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ALAD = None
SOURCE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SMALL = {"runs": 3, "seed": 4, "ga": {"population": 60, "max_generations": 25}}


def alad(*args, stdin=None):
    return subprocess.run([ALAD, *args], input=stdin, capture_output=True, text=True, timeout=300)


class TrainTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.config = os.path.join(cls.tmp.name, "job.json")
        with open(cls.config, "w") as f:
            json.dump(SMALL, f)
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = alad("train", "--config", cls.config, "--out", cls.out, "--threads", "2")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def read(self, *parts):
        with open(os.path.join(self.out, *parts)) as f:
            return f.read()

    def test_exits_zero_and_prints_a_table_2_summary(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        out = self.result.stdout
        self.assertIn("Run", out)
        self.assertIn("Running time", out)
        self.assertIn("Generations", out)
        self.assertIn("Average age", out)
        self.assertIn("Best age", out)
        self.assertIn("agent-steps/s", out)
        table = [l for l in out.splitlines() if l[:1].isdigit()]
        self.assertEqual(len(table), 3)
        # The paper's network and body say nothing more.
        self.assertNotIn("network:", out)
        self.assertNotIn("variables:", out)

    def test_progress_without_a_terminal_is_plain_lines(self):
        self.assertNotIn("\x1b[", self.result.stderr)
        self.assertIn("run 0: generation 25/25", self.result.stderr)

    def test_stats_hold_every_generation_of_every_run(self):
        records = [json.loads(l) for l in self.read("stats.jsonl").splitlines()]
        summary = json.loads(self.read("summary.json"))
        for run in summary["runs"]:
            mine = [r for r in records if r["run"] == run["run"]]
            self.assertEqual([r["generation"] for r in mine], list(range(1, run["generations"] + 1)))
            self.assertEqual(sum(r["agent_steps"] for r in mine), run["agent_steps"])
            self.assertEqual(max(r["best"] for r in mine), run["best"])
            self.assertEqual(mine[-1]["mean"], run["mean"])
        keys = {"run", "generation", "best", "mean", "min", "median", "std", "solved",
                "agent_steps", "elapsed_ms"}
        self.assertEqual(set(records[0]), keys)

    def test_summary_has_the_full_config_and_one_entry_per_run(self):
        summary = json.loads(self.read("summary.json"))
        self.assertEqual(summary["config"]["ga"]["population"], 60)
        self.assertEqual(summary["config"]["ga"]["tournament_size"], 5)  # default filled in
        self.assertEqual(summary["config"]["world"]["layout"], ["H000", "0000", "000E", "0E00"])
        self.assertEqual([r["run"] for r in summary["runs"]], [0, 1, 2])
        self.assertEqual([r["seed"] for r in summary["runs"]], [4, 5, 6])
        for r in summary["runs"]:
            self.assertEqual(set(r), {"run", "seed", "generations", "solved", "best", "mean",
                                      "agent_steps", "wall_ms"})

    def test_best_genomes_live_their_recorded_fitness(self):
        summary = json.loads(self.read("summary.json"))
        best = json.loads(self.read("best.json"))
        self.assertEqual(best["format"], "ala-genome")
        self.assertEqual(len(best["genes"]), 540)
        self.assertEqual(best["fitness"], max(r["best"] for r in summary["runs"]))
        for r in summary["runs"]:
            path = os.path.join(self.out, "runs", str(r["run"]), "best.json")
            life = alad("evaluate", "--genome", path)
            self.assertEqual(life.returncode, 0, life.stderr)
            record = json.loads(life.stdout)
            self.assertEqual(record["age"], r["best"])
            self.assertEqual(len(record["steps"]), record["age"])

    def test_same_job_same_results_at_any_thread_count(self):
        other = os.path.join(self.tmp.name, "one-thread")
        res = alad("train", "--config", self.config, "--out", other, "--threads", "1")
        self.assertEqual(res.returncode, 0, res.stderr)

        def outcome(folder):
            with open(os.path.join(folder, "stats.jsonl")) as f:
                rows = [json.loads(l) for l in f]
            for r in rows:
                del r["elapsed_ms"]
            with open(os.path.join(folder, "best.json")) as f:
                return rows, json.load(f)

        self.assertEqual(outcome(self.out), outcome(other))


class TwoLayerTest(unittest.TestCase):
    """network.hidden as a list: train, the genome file's shape, evaluate and its refusals."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.config = os.path.join(cls.tmp.name, "job.json")
        with open(cls.config, "w") as f:
            json.dump({**SMALL, "runs": 2, "network": {"hidden": [6, 4], "context": 3}}, f)
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = alad("train", "--config", cls.config, "--out", cls.out, "--threads", "2")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_train_writes_the_layer_sizes_and_the_best_lives_its_fitness(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("network: hidden [6,4], context 3, linear; 110 genes", self.result.stdout)
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["config"]["network"]["hidden"], [6, 4])
        best_path = os.path.join(self.out, "best.json")
        with open(best_path) as f:
            best = json.load(f)
        self.assertEqual(best["network"]["hidden"], [6, 4])
        self.assertEqual(best["layout"], ["w_in", "w_ctx", "b_hidden", "w_2", "b_2", "w_out",
                                          "b_out", "context_init"])
        # 6*5 + 6*3 + 6 + 4*6 + 4 + 5*4 + 5 + 3
        self.assertEqual(len(best["genes"]), 110)
        for args in (["--genome", best_path], ["--genome", best_path, "--config", self.config]):
            life = alad("evaluate", *args)
            self.assertEqual(life.returncode, 0, life.stderr)
            self.assertEqual(json.loads(life.stdout)["age"], best["fitness"])

    def test_evaluate_refuses_a_config_of_another_shape(self):
        other = os.path.join(self.tmp.name, "other.json")
        with open(other, "w") as f:
            json.dump({"network": {"hidden": [6, 5], "context": 3}}, f)
        res = alad("evaluate", "--genome", os.path.join(self.out, "best.json"), "--config", other)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("network", res.stderr)
        self.assertIn("[6, 5] hidden", res.stderr)

    def test_activations_per_layer_are_recorded_and_must_match(self):
        mixed = os.path.join(self.tmp.name, "mixed.json")
        network = {"hidden": [6, 4], "context": 3, "activation": ["tanh", "relu", "linear"]}
        with open(mixed, "w") as f:
            json.dump({**SMALL, "runs": 1, "network": network}, f)
        out = os.path.join(self.tmp.name, "mixed-out")
        res = alad("train", "--config", mixed, "--out", out, "--threads", "2")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn('network: hidden [6,4], context 3, ["tanh","relu","linear"]; 110 genes',
                      res.stdout)
        best_path = os.path.join(out, "best.json")
        with open(best_path) as f:
            best = json.load(f)
        self.assertEqual(best["network"]["activation"], ["tanh", "relu", "linear"])
        with open(os.path.join(out, "summary.json")) as f:
            self.assertEqual(json.load(f)["config"]["network"]["activation"],
                             ["tanh", "relu", "linear"])
        for args in (["--genome", best_path], ["--genome", best_path, "--config", mixed]):
            life = alad("evaluate", *args)
            self.assertEqual(life.returncode, 0, life.stderr)
            self.assertEqual(json.loads(life.stdout)["age"], best["fitness"])
        # The job's layer sizes with one activation everywhere are another network.
        other = os.path.join(self.tmp.name, "tanh.json")
        with open(other, "w") as f:
            json.dump({"network": {**network, "activation": "tanh"}}, f)
        res = alad("evaluate", "--genome", best_path, "--config", other)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("network: the configuration's network ([6, 4] hidden, 3 context, tanh) is "
                      "not the genome's ([6, 4] hidden, 3 context, [tanh, relu, linear])",
                      res.stderr)
        # A list of the wrong length, and an unknown name, are refused naming the field.
        with open(other, "w") as f:
            json.dump({"network": {**network, "activation": ["tanh", "relu"]}}, f)
        res = alad("train", "--config", other, "--out", os.path.join(self.tmp.name, "y"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("network.activation: must be one name or a list of 3 names", res.stderr)
        with open(other, "w") as f:
            json.dump({"network": {**network, "activation": ["tanh", "relu", "gelu"]}}, f)
        res = alad("train", "--config", other, "--out", os.path.join(self.tmp.name, "y"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("network.activation[2]", res.stderr)

    def test_train_refuses_a_bad_layer_naming_it(self):
        bad = os.path.join(self.tmp.name, "bad.json")
        with open(bad, "w") as f:
            json.dump({"network": {"hidden": [20, 0]}}, f)
        res = alad("train", "--config", bad, "--out", os.path.join(self.tmp.name, "x"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("network.hidden[1]", res.stderr)


class WaterTest(unittest.TestCase):
    """agent.variables: train, the genome file's inputs, evaluate's record and its refusals."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.config = os.path.join(cls.tmp.name, "job.json")
        cls.job = {**SMALL, "runs": 2, "world": {"layout": ["H0W0", "0000", "000E", "0E00"]},
                   "agent": {"variables": [{"name": "water", "cell": "W", "cost": 0.2}]}}
        with open(cls.config, "w") as f:
            json.dump(cls.job, f)
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = alad("train", "--config", cls.config, "--out", cls.out, "--threads", "2")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_train_records_the_inputs_and_evaluate_names_the_variable(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        # Like a non-default network, the declared variables are named under the table.
        self.assertIn("variables: water on W (initial 1, max 1, cost 0.2, refill 1, regrowth "
                      "delay 0); 7 network inputs\n", self.result.stdout)
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["config"]["agent"]["variables"],
                         [{"name": "water", "cell": "W", "initial": 1.0, "max": 1.0, "cost": 0.2,
                           "refill": 1.0, "regrowth_delay": 0}])
        best_path = os.path.join(self.out, "best.json")
        with open(best_path) as f:
            best = json.load(f)
        self.assertEqual(best["network"]["inputs"], 7)
        self.assertEqual(len(best["genes"]), 580)  # 540 + 20 hidden x 2 water inputs
        life = alad("evaluate", "--genome", best_path, "--config", self.config, "--json")
        self.assertEqual(life.returncode, 0, life.stderr)
        record = json.loads(life.stdout)
        self.assertEqual(record["age"], best["fitness"])
        self.assertIn(record["cause"], ["energy", "maintenance", "brain", "max_age", "water"])
        self.assertEqual(set(record["steps"][0]["variables"]), {"water"})
        # Staying put at home: water (cost 0.2) runs out at step 5, before energy.
        stay = {"format": "ala-genome", "version": 1,
                "network": {"inputs": 7, "hidden": 20, "context": 15, "outputs": 5,
                            "activation": "linear"}, "genes": [0.0] * 580}
        stay["genes"][580 - 15 - 5] = 1.0  # b_out[stay]: b_out (5) and c0 (15) end the genome
        life = alad("evaluate", "--genome", "-", "--config", self.config, "--json",
                    stdin=json.dumps(stay))
        self.assertEqual(life.returncode, 0, life.stderr)
        record = json.loads(life.stdout)
        self.assertEqual((record["age"], record["cause"]), (5, "water"))
        self.assertAlmostEqual(record["steps"][1]["variables"]["water"], 0.6, places=12)

    def test_evaluate_lives_a_genome_where_it_was_found_and_refuses_one_of_other_inputs(self):
        # The genome file names its agent (water among it) and worlds: it lives there.
        best = os.path.join(self.out, "best.json")
        res = alad("evaluate", "--genome", best, "--json")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("water", json.loads(res.stdout)["steps"][0]["variables"])
        # Written by hand without them, it would live in Table 1's world with the paper's agent.
        with open(best) as f:
            bare = json.load(f)
        for key in ("agent", "worlds", "test_worlds"):
            bare.pop(key, None)
        path = os.path.join(self.tmp.name, "bare.json")
        with open(path, "w") as f:
            json.dump(bare, f)
        res = alad("evaluate", "--genome", path)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("agent.variables", res.stderr)
        self.assertIn("the genome has 7", res.stderr)

    def test_train_json_carries_the_variables_in_its_config(self):
        out = os.path.join(self.tmp.name, "json-out")
        res = alad("train", "--config", self.config, "--out", out, "--threads", "2", "--json")
        self.assertEqual(res.returncode, 0, res.stderr)
        doc = json.loads(res.stdout)
        self.assertEqual([v["name"] for v in doc["config"]["agent"]["variables"]], ["water"])
        self.assertEqual(doc["config"]["agent"]["variables"][0]["cost"], 0.2)

    def test_train_refuses_a_bad_variable_naming_it(self):
        bad = os.path.join(self.tmp.name, "bad.json")
        with open(bad, "w") as f:
            json.dump({"agent": {"variables": [{"name": "water", "cell": "H"}]}}, f)
        res = alad("train", "--config", bad, "--out", os.path.join(self.tmp.name, "x"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("agent.variables[0].cell", res.stderr)


class OptimiserTest(unittest.TestCase):
    def train(self, tmp, config, threads):
        path = os.path.join(tmp, "job.json")
        with open(path, "w") as f:
            json.dump(config, f)
        out = os.path.join(tmp, f"out-{threads}")
        res = alad("train", "--config", path, "--out", out, "--threads", str(threads))
        self.assertEqual(res.returncode, 0, res.stderr)
        return res, out

    def test_train_names_the_optimiser_and_keeps_it_in_the_summary(self):
        with tempfile.TemporaryDirectory() as tmp:
            res, out = self.train(tmp, {**SMALL, "optimiser": {"kind": "ga_plus"}}, 2)
            self.assertIn("optimiser: ga_plus ((mu + lambda) = (60 + 60), gaussian mutation, "
                          "sigma 0.5)", res.stderr)
            with open(os.path.join(out, "summary.json")) as f:
                summary = json.load(f)
            self.assertEqual(summary["config"]["optimiser"],
                             {"kind": "ga_plus", "mutation": "gaussian", "sigma": 0.5})
            res, _ = self.train(tmp, SMALL, 1)
            self.assertIn("optimiser: ga (the paper's GA", res.stderr)

    def test_an_evolution_strategy_gives_the_same_results_at_any_thread_count(self):
        with tempfile.TemporaryDirectory() as tmp:
            config = {**SMALL, "optimiser": {"kind": "snes", "population": 60}}
            res, one = self.train(tmp, config, 1)
            self.assertIn("optimiser: snes (lambda 60, sigma 0.5)", res.stderr)
            _, two = self.train(tmp, config, 2)
            def outcome(folder):
                with open(os.path.join(folder, "stats.jsonl")) as f:
                    rows = [json.loads(l) for l in f]
                for r in rows:
                    del r["elapsed_ms"]
                with open(os.path.join(folder, "best.json")) as f:
                    return rows, json.load(f)

            rows, best = outcome(one)
            self.assertEqual(len(rows), 3 * 25)
            self.assertEqual(len(best["genes"]), 540)
            self.assertEqual((rows, best), outcome(two))

    def test_a_bad_optimiser_exits_2_naming_the_field(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "bad.json")
            with open(path, "w") as f:
                json.dump({"optimiser": {"kind": "cma_es", "mutation": "replace"}}, f)
            res = alad("train", "--config", path, "--out", tmp)
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn('optimiser.mutation: is not a setting of kind "cma_es"', res.stderr)
class TrainOptionsTest(unittest.TestCase):
    TINY = {"runs": 2, "seed": 9, "ga": {"population": 20, "max_generations": 6}}

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.config = os.path.join(self.tmp.name, "job.json")
        with open(self.config, "w") as f:
            json.dump(self.TINY, f)
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def train(self, *extra):
        return alad("train", "--config", self.config, "--out", self.out, "--threads", "1", *extra)

    def test_json_is_the_summary_and_the_totals(self):
        res = self.train("--json")
        self.assertEqual(res.returncode, 0, res.stderr)
        doc = json.loads(res.stdout)  # the whole of stdout is one JSON document
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(doc["config"], summary["config"])
        self.assertEqual(doc["runs"], summary["runs"])
        self.assertEqual(doc["config"]["ga"]["population"], 20)
        self.assertEqual([r["run"] for r in doc["runs"]], [0, 1])
        self.assertEqual(doc["best"], max(r["best"] for r in doc["runs"]))
        self.assertEqual(doc["runs"][doc["best_run"]]["best"], doc["best"])
        self.assertEqual(doc["solved"], sum(r["solved"] for r in doc["runs"]))
        self.assertEqual(doc["agent_steps"], sum(r["agent_steps"] for r in doc["runs"]))
        self.assertEqual(doc["out"], self.out)
        self.assertIs(doc["interrupted"], False)
        self.assertGreater(doc["wall_ms"], 0)
        self.assertIn("run 0: generation 6/6", res.stderr)  # progress still on stderr

    def test_quiet_prints_nothing(self):
        res = self.train("--quiet")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual((res.stdout, res.stderr), ("", ""))
        self.assertTrue(os.path.exists(os.path.join(self.out, "best.json")))
        res = alad("train", "--config", self.config, "--out", self.out + "2", "-q", "--json")
        self.assertEqual(res.stderr, "")
        self.assertEqual(len(json.loads(res.stdout)["runs"]), 2)

    def test_a_folder_with_results_is_refused_unless_force(self):
        self.assertEqual(self.train().returncode, 0)
        with open(os.path.join(self.out, "notes.txt"), "w") as f:
            f.write("mine")
        os.makedirs(os.path.join(self.out, "runs", "7"))  # as an earlier 8-run job leaves
        before = sorted(os.listdir(os.path.join(self.out, "runs")))
        res = self.train()
        self.assertEqual(res.returncode, 2)
        self.assertIn("--force", res.stderr)
        self.assertEqual(len(res.stderr.strip().splitlines()), 1, res.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(self.out, "runs"))), before)
        res = self.train("--force")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(self.out, "runs"))), ["0", "1"])
        with open(os.path.join(self.out, "notes.txt")) as f:
            self.assertEqual(f.read(), "mine")  # not ours: left alone
        with open(os.path.join(self.out, "stats.jsonl")) as f:
            self.assertEqual(len(f.read().splitlines()), 12)  # 2 runs x 6, not appended

    def test_an_empty_folder_is_fine(self):
        os.makedirs(self.out)
        self.assertEqual(self.train().returncode, 0)


class ResumeTest(unittest.TestCase):
    """`alad train --resume DIR --max-generations N` takes a finished job on from its
    checkpoints: 100 generations resumed to 300 equal 300 from the start, record for record."""

    JOB = {"runs": 2, "seed": 3, "ga": {"population": 60, "max_generations": 100}}

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, *parts):
        return os.path.join(self.tmp.name, *parts)

    def train(self, job, out, *extra):
        config = self.path(out + ".json")
        with open(config, "w") as f:
            json.dump(job, f)
        return alad("train", "--config", config, "--out", self.path(out), "--threads", "2", *extra)

    @staticmethod
    def records(folder):
        with open(os.path.join(folder, "stats.jsonl")) as f:
            rows = [json.loads(line) for line in f]
        for r in rows:
            r.pop("elapsed_ms")
        return sorted(rows, key=lambda r: (r["run"], r["generation"]))

    def test_resumed_to_300_equals_300_from_the_start(self):
        res = self.train(self.JOB, "short", "--csv", "-q")
        self.assertEqual(res.returncode, 0, res.stderr)
        res = alad("train", "--resume", self.path("short"), "--max-generations", "300", "-q",
                   "--threads", "2")
        self.assertEqual(res.returncode, 0, res.stderr)
        full = dict(self.JOB, ga=dict(self.JOB["ga"], max_generations=300))
        self.assertEqual(self.train(full, "long", "-q").returncode, 0)
        self.assertEqual(self.records(self.path("short")), self.records(self.path("long")))
        self.assertEqual(len(self.records(self.path("short"))), 600)
        for name in ("best.json", os.path.join("runs", "1", "best.json")):
            with open(self.path("short", name)) as a, open(self.path("long", name)) as b:
                self.assertEqual(json.load(a)["genes"], json.load(b)["genes"], name)
        with open(self.path("short", "summary.json")) as a, open(self.path("long", "summary.json")) as b:
            sa, sb = json.load(a), json.load(b)
        self.assertEqual(sa["config"], sb["config"])
        for ra, rb in zip(sa["runs"], sb["runs"]):
            for k in ("generations", "best", "mean", "agent_steps", "solved"):
                self.assertEqual(ra[k], rb[k], k)
        with open(self.path("short", "stats.csv")) as f:
            lines = f.read().splitlines()
        self.assertEqual(len(lines), 601)  # one header, then every generation
        # Resumed again to the same limit: nothing to do, refused naming the option.
        res = alad("train", "--resume", self.path("short"), "--max-generations", "300")
        self.assertEqual(res.returncode, 2)
        self.assertIn("--max-generations", res.stderr)

    def test_refusals_name_what_is_wrong(self):
        res = alad("train", "--resume", self.path("nothing"), "--max-generations", "300")
        self.assertEqual(res.returncode, 2)
        self.assertIn("summary.json", res.stderr)
        tiny = {"runs": 1, "ga": {"population": 10, "max_generations": 3}}
        self.assertEqual(self.train(tiny, "tiny", "-q").returncode, 0)
        res = alad("train", "--resume", self.path("tiny"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("--max-generations", res.stderr)
        res = alad("train", "--max-generations", "9", "--out", self.path("x"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("--resume", res.stderr)
        os.remove(self.path("tiny", "runs", "0", "checkpoint.bin"))
        res = alad("train", "--resume", self.path("tiny"), "--max-generations", "5")
        self.assertEqual(res.returncode, 2)
        self.assertIn("checkpoint.bin", res.stderr)


class EvaluateTest(unittest.TestCase):
    def genome(self, **changes):
        g = {"format": "ala-genome", "version": 1,
             "network": {"inputs": 5, "hidden": 20, "context": 15, "outputs": 5,
                         "activation": "linear"},
             "genes": [0.0] * 540}
        g["genes"][535 - 5] = 1.0  # b_out[stay] (b_out starts at 530): always stay
        g.update(changes)
        return json.dumps(g)

    def test_always_staying_dies_of_energy_at_age_10_from_stdin(self):
        res = alad("evaluate", "--genome", "-", stdin=self.genome())
        self.assertEqual(res.returncode, 0, res.stderr)
        record = json.loads(res.stdout)
        self.assertEqual(record["age"], 10)
        self.assertEqual(record["cause"], "energy")
        self.assertEqual(record["steps"][0], {"t": 1, "action": "stay", "row": 0, "col": 0,
                                              "energy": 0.9, "maintenance": 1.0})

    def test_json_is_one_line_and_the_default_one_step_a_line(self):
        res = alad("evaluate", "--genome", "-", "--json", stdin=self.genome())
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(len(res.stdout.splitlines()), 1)
        record = json.loads(res.stdout)
        readable = alad("evaluate", "--genome", "-", stdin=self.genome()).stdout
        self.assertEqual(json.loads(readable), record)
        self.assertEqual(len(readable.splitlines()), 2 + record["age"])

    def test_config_changes_the_world(self):
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump({"agent": {"max_age": 4}}, f)
        try:
            res = alad("evaluate", "--genome", "-", "--config", f.name, stdin=self.genome())
            self.assertEqual(json.loads(res.stdout)["cause"], "max_age")
            self.assertEqual(json.loads(res.stdout)["age"], 4)
        finally:
            os.unlink(f.name)

    def test_bad_genomes_exit_2_with_one_line_naming_the_fault(self):
        cases = {
            "short genes": (self.genome(genes=[0.0] * 539), "genes"),
            "not json": ("{", "not valid JSON"),
            # Found by fuzz_study: a number past a double's range was exit 1, not 2.
            "number past a double": ('{"genes": [1e400]}', "not valid JSON"),
            "wrong format": (self.genome(format="x"), "format"),
        }
        for name, (text, needle) in cases.items():
            res = alad("evaluate", "--genome", "-", stdin=text)
            self.assertEqual(res.returncode, 2, name)
            self.assertEqual(len(res.stderr.strip().splitlines()), 1, res.stderr)
            self.assertIn(needle, res.stderr, name)

    def test_missing_genome_option(self):
        res = alad("evaluate")
        self.assertEqual(res.returncode, 2)
        self.assertIn("--genome", res.stderr)


WORLDS = {"runs": 2, "seed": 3, "ga": {"population": 60, "max_generations": 12},
          "worlds": [{"generate": {"rows": 6, "cols": 6, "homes": 4, "energy": 8, "count": 3,
                                   "seed": 5}}],
          "test_worlds": [{"generate": {"rows": 10, "cols": 10, "homes": 10, "energy": 20,
                                        "count": 4, "seed": 6}, "topology": "bounded"}],
          "agent": {"slip_probability": 0.05}, "episodes": 2}


class WorldsTest(unittest.TestCase):
    """Issue 13 on the command line: several worlds, test worlds, slips."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.config = os.path.join(cls.tmp.name, "job.json")
        with open(cls.config, "w") as f:
            json.dump(WORLDS, f)
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = alad("train", "--config", cls.config, "--out", cls.out, "--threads", "2")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def load(self, *parts):
        with open(os.path.join(self.out, *parts)) as f:
            return json.load(f)

    def test_table_adds_test_columns(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("Test age", self.result.stdout)
        self.assertIn("Test survived", self.result.stdout)

    def test_summary_shows_the_generated_layouts_and_repeats_the_job(self):
        summary = self.load("summary.json")
        config = summary["config"]
        self.assertEqual(len(config["worlds"]), 3)
        self.assertEqual(len(config["test_worlds"]), 4)
        for w in config["worlds"]:
            self.assertEqual(len(w["layout"]), 6)
            self.assertEqual(sum(row.count("H") for row in w["layout"]), 4)
            self.assertEqual(w["layout"][w["start"][0]][w["start"][1]], "H")
        # The canonical configuration, trained again, gives the same statistics.
        again = os.path.join(self.tmp.name, "again.json")
        with open(again, "w") as f:
            json.dump(config, f)
        out2 = os.path.join(self.tmp.name, "out2")
        r = alad("train", "--config", again, "--out", out2, "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)

        def records(folder):
            with open(os.path.join(folder, "stats.jsonl")) as f:
                return [{k: v for k, v in json.loads(line).items() if k != "elapsed_ms"}
                        for line in f]
        first = records(self.out)
        self.assertEqual(first, records(out2))
        self.assertTrue(all("test_mean" in s and 0 <= s["test_survived"] <= 1 for s in first))

    def test_best_genome_records_its_test_results_and_evaluate_repeats_them(self):
        best = self.load("best.json")
        self.assertIn("test_mean", best)
        self.assertIn("test_survived", best)
        path = os.path.join(self.out, "best.json")
        r = alad("evaluate", "--genome", path, "--config", self.config, "--test")
        self.assertEqual(r.returncode, 0, r.stderr)
        lives = json.loads(r.stdout)
        self.assertEqual(len(lives["lives"]), 4 * 2)  # 4 test worlds, 2 episodes
        self.assertEqual({l["world"] for l in lives["lives"]}, {0, 1, 2, 3})
        ages = [l["age"] for l in lives["lives"]]
        self.assertAlmostEqual(lives["mean_age"], sum(ages) / len(ages))
        for l in lives["lives"]:
            self.assertEqual(len(l["steps"]), l["age"])

    def test_evaluate_in_any_world_list(self):
        path = os.path.join(self.out, "best.json")
        worlds = os.path.join(self.tmp.name, "worlds.json")
        with open(worlds, "w") as f:
            json.dump([{"layout": ["H0E"]}, {"generate": {"rows": 16, "cols": 16, "count": 2}}], f)
        r = alad("evaluate", "--genome", path, "--world", worlds)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(json.loads(r.stdout)["lives"]), 3)
        one = os.path.join(self.tmp.name, "one.json")
        with open(one, "w") as f:
            json.dump({"layout": ["H0E"]}, f)
        r = alad("evaluate", "--genome", path, "--world", one)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("steps", json.loads(r.stdout))  # one life: a plain life record
        with open(worlds, "w") as f:
            json.dump([{"generate": {"rows": 2, "cols": 2, "homes": 2, "energy": 3}}], f)
        r = alad("evaluate", "--genome", path, "--world", worlds)
        self.assertEqual(r.returncode, 2)
        self.assertIn("worlds[0].generate.energy", r.stderr)
        # The genome file carries its job's test worlds: --test lives in them.
        r = alad("evaluate", "--genome", path, "--test")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(json.loads(r.stdout)["lives"]), 4)
        with open(path) as f:
            bare = json.load(f)
        del bare["test_worlds"]
        with open(one, "w") as f:
            json.dump(bare, f)
        r = alad("evaluate", "--genome", one, "--test")
        self.assertEqual(r.returncode, 2)
        self.assertIn("test_worlds", r.stderr)


class SensesTest(unittest.TestCase):
    """Issue 22 on the command line: the recipe, its genome in unseen worlds, the ceiling."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_the_recipe_trains_and_its_genome_lives_in_any_world_given(self):
        with open(os.path.join(SOURCE_DIR, "examples", "generalise-6x6.json")) as f:
            recipe = json.load(f)
        recipe["ga"]["max_generations"] = 8  # the recipe as it is, but short
        config = os.path.join(self.tmp.name, "recipe.json")
        with open(config, "w") as f:
            json.dump(recipe, f)
        out = os.path.join(self.tmp.name, "out")
        res = alad("train", "--config", config, "--out", out, "--threads", "2")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn('senses: ["cell","drive"]; 10 network inputs', res.stdout + res.stderr)
        self.assertIn("worlds: 16 of 6x6 drawn anew every generation", res.stdout + res.stderr)
        with open(os.path.join(out, "best.json")) as f:
            best = json.load(f)
        self.assertEqual(best["agent"]["senses"], ["cell", "drive"])
        self.assertEqual(best["worlds"][0]["resample_every"], 1)
        worlds = os.path.join(self.tmp.name, "unseen.json")
        with open(worlds, "w") as f:
            json.dump([{"generate": {"rows": 9, "cols": 7, "count": 5, "seed": 77}},
                       {"layout": ["H00E", "0000"], "topology": "bounded"}], f)
        r = alad("evaluate", "--genome", os.path.join(out, "best.json"), "--world", worlds)
        self.assertEqual(r.returncode, 0, r.stderr)
        lives = json.loads(r.stdout)["lives"]
        self.assertEqual(len(lives), 6)
        self.assertEqual(lives[0]["inputs"][5:], ["drive_here", "drive_north", "drive_east",
                                                  "drive_south", "drive_west"])
        # Every step says what was sensed; each drive input is 0 or 1.
        for life in lives:
            for step in life["steps"]:
                self.assertEqual(len(step["inputs"]), 10)
                self.assertTrue(all(x in (0, 1) for x in step["inputs"][5:]))
        # A configuration whose agent senses otherwise is refused, naming the field.
        other = os.path.join(self.tmp.name, "other.json")
        with open(other, "w") as f:
            json.dump({"agent": {"senses": ["cell", "smell"]},
                       "network": recipe["network"]}, f)
        r = alad("evaluate", "--genome", os.path.join(out, "best.json"), "--config", other)
        self.assertEqual(r.returncode, 2)
        self.assertIn("agent.senses", r.stderr)

    def test_worlds_bound_knows_what_any_agent_could_do(self):
        worlds = os.path.join(self.tmp.name, "rings.json")
        with open(worlds, "w") as f:
            json.dump([{"layout": ["H000E0000"]}, {"layout": ["H0000E00000"]},
                       {"layout": ["H000"]}], f)
        r = alad("worlds", "--bound", "--world", worlds, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        b = json.loads(r.stdout)
        # Energy 4 steps from home is enough, 5 is not, none is not.
        self.assertEqual(b["each"], [True, False, False])
        self.assertEqual(b["survivable"], 1)
        self.assertEqual(b["blind"]["survivable"], 1)
        r = alad("worlds", "--bound", "--world", worlds)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 survivable (33.3%)", r.stdout)
        r = alad("worlds", "--world", worlds)
        self.assertIn("world 2 (torus, start [0, 0])", r.stdout)
        r = alad("worlds", "--test")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--test needs --config with test_worlds", r.stderr)


class CommandLineTest(unittest.TestCase):
    def test_help_on_every_subcommand(self):
        for args in (["--help"], ["train", "--help"], ["evaluate", "--help"], ["serve", "--help"],
                     ["-h"], ["train", "-h"], ["evaluate", "-h"], ["serve", "-h"], ["help"]):
            res = alad(*args)
            self.assertEqual(res.returncode, 0, args)
            self.assertIn("usage: alad", res.stdout, args)
        for command in ("train", "evaluate", "serve"):
            self.assertIn("usage: alad " + command, alad(command, "-h").stdout)
            self.assertIn(command, alad("--help").stdout)

    def test_version_is_cmakes_project_version_and_a_commit(self):
        with open(os.path.join(SOURCE_DIR, "CMakeLists.txt")) as f:
            declared = re.search(r"project\(ala VERSION ([0-9.]+)", f.read()).group(1)
        res = alad("--version")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertRegex(res.stdout.strip(), r"^alad ([0-9.]+) \(commit ([0-9a-f]{7,40}|unknown)\)$")
        self.assertEqual(res.stdout.split()[1], declared)

    def test_bad_input_exits_2_naming_what_was_wrong(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.json")
            with open(bad, "w") as f:
                json.dump({"ga": {"population": 1}}, f)
            cases = [
                (["train", "--config", bad, "--out", tmp], "ga.population: must be between 2"),
                (["train", "--config", os.path.join(tmp, "missing.json")], "cannot be read"),
                (["train", "--threads", "zero"], "--threads"),
                (["train", "--colour", "red"], "--colour"),
                (["train", "--threads", "0x10"], "--threads"),
                (["serve", "--threads", "0"], "--threads"),
                (["serve", "--workers", "0"], "--workers"),
                (["evaluate", "--genome"], "--genome"),
                (["frobnicate"], "frobnicate"),
            ]
            for args, needle in cases:
                res = alad(*args)
                self.assertEqual(res.returncode, 2, (args, res.stderr))
                self.assertIn(needle, res.stderr, args)
                self.assertEqual(len(res.stderr.strip().splitlines()), 1, res.stderr)

    def test_unwritable_output_is_a_failure_not_a_crash(self):
        with tempfile.TemporaryDirectory() as tmp:
            blocker = os.path.join(tmp, "file")
            open(blocker, "w").close()
            res = alad("train", "--out", os.path.join(blocker, "sub"))
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn("cannot create", res.stderr)


class Issue26Test(unittest.TestCase):
    """Issue 26: --csv, stdin read once, exit 130 on Ctrl-C, counts in words, unnamed jobs."""

    TINY = {"runs": 2, "seed": 9, "ga": {"population": 20, "max_generations": 6}}

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.config = self.write("job.json", self.TINY)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, doc):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def test_csv_holds_what_stats_jsonl_holds(self):
        out = os.path.join(self.tmp.name, "out")
        res = alad("train", "--config", self.config, "--out", out, "--csv", "--threads", "2")
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(out, "stats.csv"), newline="") as f:
            text = f.read()
        lines = text.split("\r\n")
        self.assertEqual(lines[0], "run,generation,best,mean,min,median,std,solved,agent_steps,"
                                   "elapsed_ms")
        self.assertEqual(lines[-1], "")
        with open(os.path.join(out, "stats.jsonl")) as f:
            records = [json.loads(l) for l in f]
        self.assertEqual(len(lines) - 2, len(records))
        header = lines[0].split(",")
        for line, record in zip(lines[1:], records):  # the same order as stats.jsonl
            row = dict(zip(header, line.split(",")))
            self.assertEqual({k: float(v) for k, v in row.items()},
                             {k: float(v) for k, v in record.items()})
        self.assertIn("stats.csv", alad("train", "--help").stdout)
        # Without --csv there is none; --force replaces an earlier one.
        res = alad("train", "--config", self.config, "--out", out, "--force", "-q")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "stats.csv")))

    def test_evaluate_reads_a_config_from_stdin_once(self):
        genome = EvaluateTest().genome()
        gpath = os.path.join(self.tmp.name, "g.json")
        with open(gpath, "w") as f:
            f.write(genome)
        config = json.dumps({"agent": {"max_age": 4}})
        res = alad("evaluate", "--genome", gpath, "--config", "-", stdin=config)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual((json.loads(res.stdout)["age"], json.loads(res.stdout)["cause"]),
                         (4, "max_age"))
        # A bad configuration on stdin is named as such.
        res = alad("evaluate", "--genome", gpath, "--config", "-", stdin='{"agent": 1}')
        self.assertEqual(res.returncode, 2)
        self.assertIn("<stdin>: agent", res.stderr)
        # Two files from one standard input cannot be.
        res = alad("evaluate", "--genome", "-", "--config", "-", stdin=genome)
        self.assertEqual(res.returncode, 2)
        self.assertIn("only one of --genome, --config and --world can be -", res.stderr)

    def test_train_reads_a_config_from_stdin_and_names_an_unnamed_job_by_its_file(self):
        out = os.path.join(self.tmp.name, "out")
        res = alad("train", "--config", self.config, "--out", out, "--threads", "1")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("training %s (no name): 2 runs, population 20, up to 6 generations, "
                      "1 thread\n" % self.config, res.stderr)
        one = self.write("one.json", dict(self.TINY, name="quick", runs=1,
                                          ga={"population": 20, "max_generations": 1}))
        res = alad("train", "--config", one, "--out", out + "-1", "--threads", "3")
        self.assertIn('training "quick": 1 run, population 20, up to 1 generation, 3 threads\n',
                      res.stderr)
        res = alad("train", "--config", "-", "--out", out + "-stdin", "--threads", "1",
                   stdin=json.dumps(self.TINY))
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("training standard input (no name):", res.stderr)

    def test_ctrl_c_exits_130_and_the_summary_says_interrupted(self):
        long_job = self.write("long.json", {"runs": 1, "world": {"layout": ["H0", "00"]},
                                            "ga": {"population": 100, "max_generations": 100000}})
        out = os.path.join(self.tmp.name, "out")
        proc = subprocess.Popen([ALAD, "train", "--config", long_job, "--out", out, "--threads",
                                 "1", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        stats = os.path.join(out, "stats.jsonl")
        deadline = time.time() + 30
        while not (os.path.exists(stats) and os.path.getsize(stats) > 0):
            self.assertLess(time.time(), deadline, "no generation written")
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=30)
        self.assertEqual(proc.returncode, 130, stderr)
        self.assertIn("interrupted", stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertIs(summary["interrupted"], True)
        self.assertIs(json.loads(stdout)["interrupted"], True)
        self.assertLess(summary["runs"][0]["generations"], 100000)
        # A job that ran to its end says so too.
        done = os.path.join(self.tmp.name, "done")
        self.assertEqual(alad("train", "--config", self.config, "--out", done, "-q").returncode, 0)
        with open(os.path.join(done, "summary.json")) as f:
            self.assertIs(json.load(f)["interrupted"], False)


if __name__ == "__main__":
    ALAD = sys.argv.pop(1)
    unittest.main(verbosity=2)

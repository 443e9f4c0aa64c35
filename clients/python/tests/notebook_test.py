#!/usr/bin/env python3
"""examples/notebook.ipynb executed top to bottom by `jupyter nbconvert --execute` against a
daemon of its own, with the client from this source tree; every cell must run without an error,
and the plots and the replay must be there.

    python3 notebook_test.py --alad build/server/alad --jupyter jupyter --notebook NB
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from alad_process import AladProcess  # noqa: E402

ARGS = None


class NotebookTest(unittest.TestCase):
    def test_the_notebook_runs_and_shows_its_curves_and_replay(self):
        with tempfile.TemporaryDirectory(prefix="ala-notebook-") as tmp, \
                AladProcess(ARGS.alad) as daemon:
            notebook = os.path.join(tmp, "notebook.ipynb")
            shutil.copy(ARGS.notebook, notebook)
            env = dict(os.environ, ALA_URL=daemon.url,
                       PYTHONPATH=PACKAGE + os.pathsep + os.environ.get("PYTHONPATH", ""))
            env.pop("ALA_TOKEN", None)
            env.pop("MPLBACKEND", None)  # the kernel's inline backend, which keeps the figures
            run = subprocess.run(
                [ARGS.jupyter, "nbconvert", "--to", "notebook", "--execute",
                 "--ExecutePreprocessor.timeout=180", "--output", "executed.ipynb", notebook],
                capture_output=True, text=True, env=env, cwd=tmp, timeout=280)
            self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
            with open(os.path.join(tmp, "executed.ipynb")) as f:
                executed = json.load(f)
        outputs = [o for c in executed["cells"] if c["cell_type"] == "code"
                   for o in c.get("outputs", [])]
        self.assertFalse([o for o in outputs if o["output_type"] == "error"])
        images = [o for o in outputs if "image/png" in o.get("data", {})]
        self.assertEqual(len(images), 2, "the curves and the replay")
        text = "".join("".join(o.get("text", "")) for o in outputs)
        self.assertIn("completed - best age", text)
        self.assertRegex(text, r"lived \d+ steps, died of \w+")
        self.assertIn("actions:", text)


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    parser.add_argument("--jupyter", default="jupyter")
    parser.add_argument("--notebook", required=True)
    ARGS, rest = parser.parse_known_args()
    ARGS.alad = os.path.abspath(ARGS.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

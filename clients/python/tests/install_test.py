#!/usr/bin/env python3
"""`pip install` of the client into a fresh virtual environment, offline, then a call of the
installed package against the real daemon: what README.md tells a user to do.

    python3 install_test.py --alad build/server/alad
"""

import argparse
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

ALAD = None


class InstallTest(unittest.TestCase):
    def test_pip_installs_the_package_into_a_venv(self):
        with tempfile.TemporaryDirectory(prefix="ala-client-install-") as tmp:
            # A copy: setuptools writes build/ and *.egg-info beside the sources.
            source = os.path.join(tmp, "python")
            shutil.copytree(PACKAGE, source, ignore=shutil.ignore_patterns(
                "build", "*.egg-info", "__pycache__"))
            venv = os.path.join(tmp, "venv")
            # Debian's setuptools and wheel, seen from the venv, build the package offline.
            subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv],
                           check=True)
            python = os.path.join(venv, "bin", "python")
            pip = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation",
                                  "--no-index", source], capture_output=True, text=True)
            self.assertEqual(pip.returncode, 0, pip.stdout + pip.stderr)
            with AladProcess(ALAD) as daemon:
                # Run from elsewhere, so that the package imported is the installed one.
                check = subprocess.run(
                    [python, "-c", "import ala, sys; c = ala.Client(sys.argv[1]); "
                     "print(ala.__file__); print(c.defaults()['ga']['population'])", daemon.url],
                    capture_output=True, text=True, cwd=tmp)
            self.assertEqual(check.returncode, 0, check.stderr)
            where, population = check.stdout.split()
            self.assertTrue(where.startswith(venv), where)
            self.assertEqual(population, "500")


def main():
    global ALAD
    parser = argparse.ArgumentParser()
    parser.add_argument("--alad", required=True)
    args, rest = parser.parse_known_args()
    ALAD = os.path.abspath(args.alad)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()

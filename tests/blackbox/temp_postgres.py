"""A throwaway PostgreSQL server for the black-box suites: tests/postgres/temp-postgres started in
a temporary folder (as an unprivileged user when we are root), one fresh database per test, and
psql for looking into it. Python 3 standard library only.

    with TempPostgres() as pg:          # raises unittest.SkipTest if PostgreSQL is not installed
        url = pg.create_database("t1")  # postgresql://ala@127.0.0.1:PORT/t1
        pg.query(url, "SELECT count(*) FROM stats")
"""

import glob
import os
import pwd
import shutil
import subprocess
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "postgres", "temp-postgres")


class TempPostgres:
    def __init__(self, durable=False):
        self.durable = durable
        self.dir = None
        self.url = None

    def start(self):
        self.dir = tempfile.mkdtemp(prefix="ala-pg-")
        env = dict(os.environ)
        if self.durable:
            env["TEMP_PG_DURABLE"] = "1"
        r = subprocess.run([SCRIPT, "start", self.dir, str(os.getpid())], capture_output=True,
                           text=True, env=env, timeout=120)
        if r.returncode == 77:
            shutil.rmtree(self.dir, ignore_errors=True)
            raise unittest.SkipTest("PostgreSQL is not installed: " + r.stderr.strip())
        if r.returncode != 0:
            shutil.rmtree(self.dir, ignore_errors=True)
            raise RuntimeError("cannot start PostgreSQL:\n" + r.stderr)
        self.url = r.stdout.strip().splitlines()[-1]
        return self

    def stop(self):
        if self.dir:
            subprocess.run([SCRIPT, "stop", self.dir], capture_output=True, timeout=120)
            self.dir = None

    def pg_ctl(self, *args):
        """Runs the server's pg_ctl on its data folder (as the user the server runs as)."""
        bins = sorted(glob.glob("/usr/lib/postgresql/*/bin/pg_ctl"))
        pg_ctl = os.environ.get("TEMP_PG_BIN", "") and os.path.join(os.environ["TEMP_PG_BIN"], "pg_ctl")
        pg_ctl = pg_ctl or (bins[-1] if bins else shutil.which("pg_ctl"))
        prefix = []
        if os.getuid() == 0:
            owner = pwd.getpwuid(os.stat(self.dir).st_uid).pw_name
            prefix = ["runuser", "-u", owner, "--"]
        r = subprocess.run(prefix + [pg_ctl, "-D", os.path.join(self.dir, "data")] + list(args),
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise RuntimeError("pg_ctl %s: %s%s" % (" ".join(args), r.stdout, r.stderr))

    def server_stop(self):
        """Stops the server as an administrator would (fast shutdown), keeping its data."""
        self.pg_ctl("-m", "fast", "-w", "stop")

    def server_start(self):
        """Starts the stopped server again, on the same port with the same settings (pg_ctl
        restart takes them from postmaster.opts)."""
        self.pg_ctl("-w", "-t", "60", "-l", os.path.join(self.dir, "server.log"), "restart")

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

    def database_url(self, name):
        return self.url.rsplit("/", 1)[0] + "/" + name

    def create_database(self, name):
        self.query(self.url, 'DROP DATABASE IF EXISTS "%s" WITH (FORCE)' % name)
        self.query(self.url, 'CREATE DATABASE "%s"' % name)
        return self.database_url(name)

    def query(self, url, sql):
        """Runs sql with psql; returns the rows as lists of strings."""
        r = subprocess.run(["psql", "-X", "-q", "-A", "-t", "-F", "\t", "-v", "ON_ERROR_STOP=1",
                            "-d", url, "-c", sql], capture_output=True, text=True, timeout=60)
        if r.returncode != 0:
            raise RuntimeError("psql: %s: %s" % (sql, r.stderr))
        return [line.split("\t") for line in r.stdout.splitlines() if line]

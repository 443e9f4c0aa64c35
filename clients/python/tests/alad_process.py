"""One real `alad serve` for a test: a free port on loopback, a database in a temporary folder.

    with AladProcess(alad_path) as daemon:
        client = ala.Client(daemon.url)
"""

import http.client
import os
import signal
import socket
import subprocess
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class AladProcess:
    def __init__(self, alad, token=None, threads=2):
        self.alad = alad
        self.token = token
        self.threads = threads
        self.proc = None

    def __enter__(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="ala-client-")
        self.port = free_port()
        self.url = "http://127.0.0.1:%d" % self.port
        args = [self.alad, "serve", "--db", os.path.join(self.tmp.name, "ala.db"), "--port",
                str(self.port), "--threads", str(self.threads), "--log-level", "warn"]
        env = dict(os.environ)
        env.pop("ALA_TOKEN", None)
        if self.token:
            env["ALA_TOKEN"] = self.token
        self.log = open(os.path.join(self.tmp.name, "alad.log"), "wb")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT, env=env)
        self._wait_ready()
        return self

    def _wait_ready(self, timeout=15):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError("alad exited with %d: %s" % (self.proc.returncode,
                                                                self.output()))
            conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=2)
            try:
                conn.request("GET", "/readyz")
                if conn.getresponse().status == 200:
                    return
            except OSError:
                pass
            finally:
                conn.close()
            time.sleep(0.05)
        raise RuntimeError("alad not ready after %ds: %s" % (timeout, self.output()))

    def output(self):
        self.log.flush()
        with open(self.log.name, "rb") as f:
            return f.read().decode("utf-8", "replace")

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        self.tmp.cleanup()

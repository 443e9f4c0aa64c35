"""Client: the daemon's HTTP API (docs/api.md, docs/openapi.yaml) from Python.

Standard library only; pandas is imported only by stats_frame(). Each call opens a connection
of its own, so one Client may be shared by threads.
"""

import http.client
import json
import socket
import time
import urllib.parse

from .errors import ApiError
from .models import Event, Generation, Job, JobList, Study, StudySummary
from .routes import ROUTES
from .sse import SseParser

# What a dropped event stream looks like to http.client and the socket layer.
_DROPPED = (OSError, http.client.HTTPException, socket.timeout)


class Client:
    """A connection to `alad serve`.

    >>> c = Client("http://127.0.0.1:8080")
    >>> job = c.submit({"runs": 2, "ga": {"max_generations": 50}})
    >>> job = c.wait(job.id)
    >>> c.stats_frame(job.id).groupby("run").best.max()

    `token`: the daemon's API token (sent as `Authorization: Bearer`). `timeout`: seconds a
    request may wait for the daemon's answer (an event stream: for its next line; the daemon
    sends a keep-alive comment every 15 s). Every error answer raises ApiError.
    """

    def __init__(self, base_url="http://127.0.0.1:8080", token=None, timeout=60.0):
        url = urllib.parse.urlsplit(base_url)
        if url.scheme not in ("http", "https") or not url.hostname:
            raise ValueError("base_url: must be http://HOST[:PORT][/PREFIX] (got %r)" % base_url)
        self.base_url = base_url
        self.token = token
        self.timeout = timeout
        self._https = url.scheme == "https"
        self._host = url.hostname
        self._port = url.port
        self._prefix = url.path.rstrip("/")

    def __repr__(self):
        return "Client(%r)" % self.base_url

    # --- the transport -----------------------------------------------------------------------

    def _connection(self, timeout=None):
        cls = http.client.HTTPSConnection if self._https else http.client.HTTPConnection
        return cls(self._host, self._port, timeout=timeout or self.timeout)

    def _target(self, operation, path_params, query):
        method, path, allowed = ROUTES[operation]
        for name, value in path_params.items():
            path = path.replace("{%s}" % name, urllib.parse.quote(str(value), safe=""))
        query = {k: v for k, v in (query or {}).items() if v is not None}
        unknown = set(query) - set(allowed)
        if unknown:  # a slip of this file, not of its caller: routes.py lists what is sent
            raise AssertionError("%s takes no %s" % (operation, ", ".join(sorted(unknown))))
        if query:
            path += "?" + urllib.parse.urlencode(
                {k: _query_value(v) for k, v in query.items()})
        return method, self._prefix + path

    def _headers(self, extra=None):
        headers = {"Accept": "application/json"}
        if self.token:
            headers["Authorization"] = "Bearer " + self.token
        headers.update({k: v for k, v in (extra or {}).items() if v is not None})
        return headers

    def _send(self, operation, path_params=None, query=None, body=None, headers=None):
        """One request: (status, headers, body bytes), or ApiError for a status of 400 or more."""
        method, target = self._target(operation, path_params or {}, query)
        headers = self._headers(headers)
        data = None
        if body is not None:
            data = json.dumps(body).encode("utf-8")
            headers["Content-Type"] = "application/json"
        elif method == "POST":
            data = b""  # a Content-Length of 0: the daemon wants one on every POST
        conn = self._connection()
        try:
            conn.request(method, target, body=data, headers=headers)
            resp = conn.getresponse()
            payload = resp.read()
            got = resp.getheaders()
        finally:
            conn.close()
        if resp.status >= 400:
            raise ApiError.from_response(resp.status, got, payload)
        return resp.status, {k.lower(): v for k, v in got}, payload

    def _json(self, operation, **kw):
        _, _, payload = self._send(operation, **kw)
        return json.loads(payload) if payload else None

    def _text(self, operation, **kw):
        _, _, payload = self._send(operation, **kw)
        return payload.decode("utf-8")

    # --- the service -------------------------------------------------------------------------

    def defaults(self):
        """The default job configuration, every field present (a dict)."""
        return self._json("getDefaults")

    def version(self):
        """{"version", "commit"} of the daemon."""
        return self._json("getVersion")

    def openapi(self):
        """The daemon's API description (docs/openapi.yaml as a dict)."""
        return self._json("getOpenApi")

    def live(self):
        """Whether the daemon's process answers (/livez); False when nothing listens."""
        return self._probe("getLiveness")

    def ready(self):
        """Whether the daemon takes work (/readyz): its database open and writable."""
        return self._probe("getReadiness")

    def _probe(self, operation):
        try:
            self._send(operation)
            return True
        except (ApiError, OSError):
            return False

    def metrics(self):
        """The Prometheus text of /metrics."""
        return self._text("getMetrics")

    # --- jobs --------------------------------------------------------------------------------

    def submit(self, config=None, idempotency_key=None):
        """Submits a job configuration (a dict; every field optional): the Job, queued.

        With `idempotency_key`, a repeat of the same submission creates nothing and answers
        the first one's job again (a different configuration under the same key: ApiError 409).
        """
        return Job.from_json(self._json("submitJob", body=config or {},
                                        headers={"Idempotency-Key": idempotency_key}))

    def job(self, job_id):
        """The Job with its runs."""
        return Job.from_json(self._json("getJob", path_params={"id": job_id}))

    def jobs(self, status=None, limit=None, before=None, tag=None, name=None, study=None,
             summary=False):
        """One page of jobs, newest first: a JobList (its `next_before` for the next page).
        Only those with `status`, `tag` among their tags, the whole `name`, of `study`; with
        `summary`, each a JobBrief (no configuration, no runs) rather than a Job."""
        return JobList.from_json(self._json(
            "listJobs", query={"status": status, "limit": limit, "before": before, "tag": tag,
                               "name": name, "study": study,
                               "view": "summary" if summary else None}))

    def iter_jobs(self, status=None):
        """Every job, newest first, page after page."""
        before = None
        while True:
            page = self.jobs(status=status, limit=100, before=before)
            yield from page.jobs
            if page.next_before is None:
                return
            before = page.next_before

    def wait(self, job_id, timeout=None, interval=0.2):
        """Polls the job until it has ended (completed, cancelled or failed): the Job.

        Raises TimeoutError when `timeout` seconds pass first (None: wait for ever).
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            job = self.job(job_id)
            if job.done:
                return job
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError("job %s still %s after %gs" % (job_id, job.status, timeout))
            time.sleep(interval)

    def cancel(self, job_id):
        """Cancels a job (its running runs stop after their generation): the Job."""
        return Job.from_json(self._json("cancelJob", path_params={"id": job_id}))

    def extend(self, job_id, max_generations):
        """Takes a finished job on to `max_generations` from its checkpoints (the result equals
        a job that had that many from the start): the Job, queued again."""
        return Job.from_json(self._json("extendJob", path_params={"id": job_id},
                                        body={"max_generations": max_generations}))

    def delete(self, job_id):
        """Deletes a job that is not running, with everything it stored."""
        self._send("deleteJob", path_params={"id": job_id})

    # --- statistics --------------------------------------------------------------------------

    def stats(self, job_id, run=None, after=None, page_size=10000):
        """Every generation record of the job (or of one `run`, or after generation `after`),
        in (run, generation) order: a list of Generation, paged through as needed."""
        if run is not None:
            return list(self._run_stats(job_id, run, after, page_size))
        if after is not None:
            runs = len(self.job(job_id).runs)
            return [g for r in range(runs) for g in self._run_stats(job_id, r, after, page_size)]
        records, cursor = [], None
        while True:
            page = self._json("getStats", path_params={"id": job_id},
                              query={"limit": page_size, "cursor": cursor})
            records += [Generation.from_json(s) for s in page["stats"]]
            cursor = page.get("next")
            if cursor is None:
                return records

    def _run_stats(self, job_id, run, after, page_size):
        while True:
            page = self._json("getStats", path_params={"id": job_id},
                              query={"run": run, "after": after, "limit": page_size})["stats"]
            yield from (Generation.from_json(s) for s in page)
            if len(page) < page_size:
                return
            after = page[-1]["generation"]

    def stats_records(self, job_id, **kw):
        """stats() as plain dicts, one a generation, as the daemon sent them."""
        return [g.record() for g in self.stats(job_id, **kw)]

    def stats_frame(self, job_id, **kw):
        """stats() as a pandas DataFrame, one row a generation (needs pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("stats_frame needs pandas (Debian: python3-pandas; or pip "
                              "install pandas); stats_records gives the same as dicts") from e
        columns = [f for f in Generation.__dataclass_fields__ if f != "raw"]
        frame = pandas.DataFrame.from_records(self.stats_records(job_id, **kw))
        return frame.reindex(columns=[c for c in columns if c in frame.columns]
                             + [c for c in frame.columns if c not in columns])

    def stats_csv(self, job_id, run=None, after=None):
        """The job's generation records as CSV text (the daemon's `?format=csv`)."""
        return self._text("getStats", path_params={"id": job_id},
                          query={"run": run, "after": after, "format": "csv"})

    # --- the event stream --------------------------------------------------------------------

    def events(self, job_id, last_event_id=None, reconnects=10):
        """The job's events (Server-Sent Events) as Event values, until its `end` event.

        Replays the job's events from the start (or after `last_event_id`), then follows new
        ones live. A dropped connection is opened again with `Last-Event-ID`, so no event is
        lost or seen twice, after the delay the stream asked for (`retry:`); up to `reconnects`
        times in a row without an event in between (then the last error is raised). An error
        answer (the job deleted: 404) raises ApiError, except 503s, which are retried.
        """
        parser = SseParser()
        if last_event_id is not None:
            parser.last_id = str(last_event_id)
            parser.discard()
        failures = 0
        while True:
            try:
                for line in self._stream_lines(job_id, parser.last_id):
                    done = parser.feed(line)
                    if done is None:
                        continue
                    failures = 0
                    event = _event(*done)
                    yield event
                    if event.kind == "end":
                        return
                error = ConnectionError("the event stream of job %s ended before its end "
                                        "event" % job_id)
            except ApiError as e:
                if e.status != 503:
                    raise
                error = e
            except _DROPPED as e:
                error = e
            failures += 1
            if failures > reconnects:
                raise error
            parser.discard()  # an event cut off mid-way comes again after Last-Event-ID
            time.sleep((parser.retry_ms if parser.retry_ms is not None else 2000) / 1000.0
                       if failures > 1 else 0.05)

    def generations(self, job_id, last_event_id=None, reconnects=10):
        """The job's generations as they are stored (Generation values), until it ends."""
        for event in self.events(job_id, last_event_id, reconnects):
            if event.kind == "generation":
                yield event.data

    def _stream_lines(self, job_id, last_id):
        method, target = self._target("streamEvents", {"id": job_id}, None)
        headers = self._headers({"Accept": "text/event-stream", "Last-Event-ID": last_id})
        conn = self._connection()
        try:
            conn.request(method, target, headers=headers)
            resp = conn.getresponse()
            if resp.status >= 400:
                raise ApiError.from_response(resp.status, resp.getheaders(), resp.read())
            while True:
                line = resp.readline()
                if not line.endswith(b"\n"):
                    return  # the end, or a line cut off by a dropped connection
                yield line.decode("utf-8")
        finally:
            conn.close()

    # --- genomes -----------------------------------------------------------------------------

    def best(self, job_id, run=None):
        """The best genome so far of the job, or of one run: a genome file (a dict, SPEC.md
        section 10, with `fitness`, `job`, `run`, `generation`), to save with json.dump."""
        if run is None:
            return self._json("getBestGenome", path_params={"id": job_id})
        return self._json("getRunBestGenome", path_params={"id": job_id, "run": run})

    def best_life(self, job_id, world=None, test=False):
        """The life of the job's best genome in training world `world` (default 0), or in test
        world `world` with test=True: a life record (SPEC.md section 11), step by step."""
        return self._json("getBestLife", path_params={"id": job_id},
                          query={"world": world, "test": 1 if test else None})

    def ceiling(self, job_id, worlds=None):
        """How many of the job's test worlds (worlds="training": its training worlds) any agent
        could live in to max_age: {"worlds", "survivable", "fraction", "for_ever", "undecided",
        "blind"} (a dict; "blind", the most an agent with the paper's senses could, is None
        unless the worlds share one size and topology). A job without test worlds asked for
        them is a 400 naming `worlds`."""
        return self._json("getCeiling", path_params={"id": job_id}, query={"worlds": worlds})

    def evaluate(self, genome, config=None, worlds=None):
        """Lives `genome` (a genome file) once: its life record, or with several lives
        {"lives", "mean_age", "survived"}. `config` supplies the world and agent (defaults
        otherwise); `worlds` replaces the configuration's worlds."""
        body = {"genome": genome}
        if config is not None:
            body["config"] = config
        if worlds is not None:
            body["worlds"] = worlds
        return self._json("evaluateGenome", body=body)

    # --- studies -----------------------------------------------------------------------------

    def submit_study(self, study, idempotency_key=None):
        """Submits a study (docs/studies.md): the Study, its jobs queued."""
        return Study.from_json(self._json("submitStudy", body=study,
                                          headers={"Idempotency-Key": idempotency_key}))

    def study(self, study_id, compare=None):
        """The Study with its definition, plan and result so far. `compare`: two arm labels
        (a pair) for the verdict instead of the study's own."""
        return Study.from_json(self._json("getStudy", path_params={"id": study_id},
                                          query={"compare": _pair(compare)}))

    def study_result(self, study_id, compare=None):
        """The study's result so far (a dict: schema StudyResult)."""
        return self.study(study_id, compare).result

    def study_csv(self, study_id, table="result", compare=None):
        """One of the study's CSV tables as text: "result" (per arm), "comparisons" or "runs"."""
        operations = {"result": "getStudyResultCsv", "comparisons": "getStudyComparisonsCsv",
                      "runs": "getStudyRunsCsv"}
        if table not in operations:
            raise ValueError("table: must be result, comparisons or runs (got %r)" % table)
        return self._text(operations[table], path_params={"id": study_id},
                          query={"compare": _pair(compare)})

    def studies(self, limit=None, before=None, tag=None, name=None):
        """One page of studies, newest first: (list of StudySummary, next_before). Only those
        with `tag` among their own tags, and of the whole `name`."""
        page = self._json("listStudies", query={"limit": limit, "before": before, "tag": tag,
                                                "name": name})
        return [StudySummary.from_json(s) for s in page["studies"]], page["next_before"]

    def wait_study(self, study_id, timeout=None, interval=0.2):
        """Polls the study until every job has ended: the Study. TimeoutError as wait()."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            study = self.study(study_id)
            if study.done:
                return study
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError("study %s still %s after %gs" % (study_id, study.status,
                                                                    timeout))
            time.sleep(interval)

    def cancel_study(self, study_id):
        """Cancels every unfinished job of the study: the Study."""
        return Study.from_json(self._json("cancelStudy", path_params={"id": study_id}))

    def delete_study(self, study_id):
        """Deletes the study with all its jobs (none may be running)."""
        self._send("deleteStudy", path_params={"id": study_id})


def _query_value(value):
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def _pair(compare):
    if compare is None or isinstance(compare, str):
        return compare
    return ",".join(compare)


def _event(event_id, kind, data):
    value = json.loads(data)
    if kind == "generation":
        value = Generation.from_json(value)
    return Event(int(event_id) if event_id is not None else None, kind, value)

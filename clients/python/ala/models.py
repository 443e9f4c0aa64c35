"""The API's objects as dataclasses, one per schema of docs/openapi.yaml.

Each class names its schema in SCHEMA; its fields are that schema's properties, the required
ones first and without a default, the optional ones defaulting to None. tests/spec_test.py holds
them against the spec, so a property added to or taken from the spec fails there until the class
follows. What the daemon sends beyond the fields (a newer daemon) is kept in `raw`, the whole
object as received, so nothing is lost.

Configurations, genome files, life records and a study's definition, plan and result stay plain
dicts: they are documents to save, send back or hand to json.dump as they are.
"""

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Optional


def _build(cls, data, **converted):
    """An instance of `cls` from a JSON object: its known members, converted where asked."""
    names = {f.name for f in dataclasses.fields(cls) if f.name != "raw"}
    values = {k: v for k, v in data.items() if k in names}
    values.update({k: v for k, v in converted.items() if k in values})
    return cls(**values, raw=data)


@dataclass
class Run:
    """One run of a job (schema Run)."""

    SCHEMA = "Run"
    run: int
    seed: int
    status: str
    generation: int
    best: Optional[float]
    mean: Optional[float]
    solved: bool
    started_at: Optional[str]
    finished_at: Optional[str]
    wall_ms: Optional[float]
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, data):
        return _build(cls, data)


@dataclass
class Job:
    """A job with its runs (schema Job). `config` is the configuration, every default filled in."""

    SCHEMA = "Job"
    id: int
    name: str
    status: str
    config: dict
    created_at: str
    started_at: Optional[str]
    finished_at: Optional[str]
    queue_position: Optional[int]
    runs: list
    best: Optional[float]
    best_run: Optional[int]
    error: Optional[str] = None
    study: Optional[dict] = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    TERMINAL = ("completed", "cancelled", "failed")

    @classmethod
    def from_json(cls, data):
        return _build(cls, data, runs=[Run.from_json(r) for r in data.get("runs", [])])

    @property
    def done(self):
        """Whether the job has ended (completed, cancelled or failed)."""
        return self.status in self.TERMINAL


@dataclass
class JobBrief:
    """A job at a glance, as lists show it with view=summary (schema JobBrief)."""

    SCHEMA = "JobBrief"
    id: int
    name: str
    status: str
    tags: list
    created_at: str
    started_at: Optional[str]
    finished_at: Optional[str]
    runs: int
    solved: int
    generation: int
    max_generations: int
    best: Optional[float]
    study: Optional[dict] = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, data):
        return _build(cls, data)


@dataclass
class JobList:
    """A page of jobs, newest first (schema JobList)."""

    SCHEMA = "JobList"
    jobs: list
    next_before: Optional[int]
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, data):
        # A full job has its configuration; a brief one (view=summary) does not.
        return _build(cls, data, jobs=[Job.from_json(j) if "config" in j else JobBrief.from_json(j)
                                       for j in data.get("jobs", [])])


@dataclass
class Generation:
    """One generation of one run (schema GenerationStats, SPEC.md section 7)."""

    SCHEMA = "GenerationStats"
    run: int
    generation: int
    best: float
    mean: float
    min: float
    median: float
    std: float
    solved: int
    agent_steps: int
    elapsed_ms: float
    test_mean: Optional[float] = None
    test_survived: Optional[float] = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, data):
        return _build(cls, data)

    def record(self):
        """The generation as a plain dict (the record as the daemon sent it)."""
        return dict(self.raw)


@dataclass
class StudyJob:
    """One job of a study, as its summary lists it (schema StudySummary's jobs)."""

    SCHEMA = "StudySummary/properties/jobs/items"
    id: int
    job: int
    arm: str
    variant: str
    status: str
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, data):
        return _build(cls, data)


@dataclass
class StudySummary:
    """A study as listed (schema StudySummary). `tags` and `metadata` are the study's own: an
    empty list and None when it has none (the daemon leaves them out then)."""

    SCHEMA = "StudySummary"
    id: int
    name: str
    status: str
    cancelled: bool
    created_at: str
    runs_planned: int
    jobs: list
    tags: list = field(default_factory=list)
    metadata: Optional[dict] = None
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    TERMINAL = Job.TERMINAL

    @classmethod
    def from_json(cls, data):
        return _build(cls, data, jobs=[StudyJob.from_json(j) for j in data.get("jobs", [])])

    @property
    def done(self):
        return self.status in self.TERMINAL


@dataclass
class Study(StudySummary):
    """A study with its definition, plan and result so far (schema Study)."""

    SCHEMA = "Study"
    definition: Any = None
    plan: Any = None
    result: Any = None

    # definition, plan and result are required by the spec; they follow the summary's fields,
    # so they take a default here only because a dataclass field without one cannot follow raw.
    REQUIRED_WITH_DEFAULT = ("definition", "plan", "result")


@dataclass
class Event:
    """One Server-Sent Event of a job's stream: its id, kind and data.

    `data` is a Generation for a `generation` event, the decoded JSON object otherwise
    (`status`: schema StatusEvent, `end`: schema EndEvent).
    """

    id: int
    kind: str
    data: Any


MODELS = (Run, Job, JobBrief, JobList, Generation, StudyJob, StudySummary, Study)

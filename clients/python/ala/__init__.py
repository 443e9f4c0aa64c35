"""ala: a Python client of the ALA daemon (`alad serve`), standard library only.

    import ala
    c = ala.Client("http://127.0.0.1:8080")              # token="..." when the daemon has one
    job = c.wait(c.submit({"runs": 2, "ga": {"max_generations": 100}}).id, timeout=60)
    frame = c.stats_frame(job.id)                        # pandas; c.stats() without it
    life = c.best_life(job.id)                           # the best agent's life, step by step

Errors are ApiError, carrying the daemon's problem details (status, code, title, detail, field).
The API: docs/api.md and docs/openapi.yaml in the ALA repository.
"""

from .client import Client
from .errors import ApiError
from .models import Event, Generation, Job, JobBrief, JobList, Run, Study, StudyJob, StudySummary

__version__ = "0.1.0"

__all__ = ["Client", "ApiError", "Event", "Generation", "Job", "JobBrief", "JobList", "Run", "Study",
           "StudyJob", "StudySummary", "__version__"]

"""The routes of docs/openapi.yaml that the client calls, by operationId.

Each entry is (method, path, parameters): the query and header parameters the client may send.
tests/spec_test.py holds this table against the spec, both ways: an operation, path, method or
parameter here that the spec lacks fails, and so does one the spec has that is neither here nor
in NOT_WRAPPED (or a parameter in NOT_SENT).
"""

ROUTES = {
    # service
    "getDefaults": ("GET", "/api/v1/defaults", ()),
    "getOpenApi": ("GET", "/api/v1/openapi.json", ()),
    "getVersion": ("GET", "/api/v1/version", ()),
    "getLiveness": ("GET", "/livez", ()),
    "getReadiness": ("GET", "/readyz", ()),
    "getMetrics": ("GET", "/metrics", ()),
    # jobs
    "listJobs": ("GET", "/api/v1/jobs", ("status", "limit", "before", "tag", "name", "study",
                                         "view")),
    "submitJob": ("POST", "/api/v1/jobs", ("Idempotency-Key",)),
    "getJob": ("GET", "/api/v1/jobs/{id}", ()),
    "deleteJob": ("DELETE", "/api/v1/jobs/{id}", ()),
    "cancelJob": ("POST", "/api/v1/jobs/{id}/cancel", ()),
    "extendJob": ("POST", "/api/v1/jobs/{id}/extend", ()),
    "getStats": ("GET", "/api/v1/jobs/{id}/stats",
                 ("run", "after", "limit", "cursor", "format")),
    "streamEvents": ("GET", "/api/v1/jobs/{id}/events", ("Last-Event-ID", "last_event_id")),
    # genomes
    "getBestGenome": ("GET", "/api/v1/jobs/{id}/best", ()),
    "getBestLife": ("GET", "/api/v1/jobs/{id}/best/life", ("world", "test")),
    "getRunBestGenome": ("GET", "/api/v1/jobs/{id}/runs/{run}/best", ()),
    "getCeiling": ("GET", "/api/v1/jobs/{id}/ceiling", ("worlds",)),
    "evaluateGenome": ("POST", "/api/v1/evaluate", ()),
    # studies
    "listStudies": ("GET", "/api/v1/studies", ("limit", "before", "tag", "name")),
    "submitStudy": ("POST", "/api/v1/studies", ("Idempotency-Key",)),
    "getStudy": ("GET", "/api/v1/studies/{id}", ("compare", "format")),
    "deleteStudy": ("DELETE", "/api/v1/studies/{id}", ()),
    "cancelStudy": ("POST", "/api/v1/studies/{id}/cancel", ()),
    "getStudyResultCsv": ("GET", "/api/v1/studies/{id}/result.csv", ("compare",)),
    "getStudyComparisonsCsv": ("GET", "/api/v1/studies/{id}/comparisons.csv", ("compare",)),
    "getStudyRunsCsv": ("GET", "/api/v1/studies/{id}/runs.csv", ("compare",)),
}

# Operations of the spec the client leaves alone, and why.
NOT_WRAPPED = {
    "getStaticFile": "the dashboard's files, for browsers",
}

# Parameters of the spec the client never sends, and why.
NOT_SENT = {
    "If-None-Match": "conditional GETs: the client keeps no answers to ask about again",
}

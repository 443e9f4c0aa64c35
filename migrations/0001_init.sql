-- Schema version 1: jobs and their runs, per-generation statistics, the latest checkpoint of
-- every run, the event log behind the SSE stream, and idempotency keys.
-- Timestamps are UTC ISO-8601 text written by SQLite itself.

CREATE TABLE jobs (
  id               INTEGER PRIMARY KEY AUTOINCREMENT,
  name             TEXT    NOT NULL,
  status           TEXT    NOT NULL
                   CHECK (status IN ('queued', 'running', 'completed', 'cancelled', 'failed')),
  config           TEXT    NOT NULL,  -- canonical JSON, every default filled in
  stop_when_solved TEXT    NOT NULL CHECK (stop_when_solved IN ('run', 'job')),
  created_at       TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at       TEXT,
  finished_at      TEXT,
  error            TEXT
);
CREATE INDEX jobs_by_status ON jobs (status, id);

CREATE TABLE runs (
  job_id          INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  run             INTEGER NOT NULL,
  seed            INTEGER NOT NULL,
  status          TEXT    NOT NULL
                  CHECK (status IN ('queued', 'running', 'completed', 'cancelled', 'failed')),
  generation      INTEGER NOT NULL DEFAULT 0,  -- generations stored
  last_mean       REAL,
  solved          INTEGER NOT NULL DEFAULT 0,
  best_fitness    INTEGER,
  best_generation INTEGER,
  best_genes      BLOB,                        -- little-endian binary64, SPEC section 4 order
  started_at      TEXT,
  finished_at     TEXT,
  PRIMARY KEY (job_id, run)
) WITHOUT ROWID;
CREATE INDEX runs_by_status ON runs (status, job_id, run);

CREATE TABLE stats (
  job_id      INTEGER NOT NULL,
  run         INTEGER NOT NULL,
  generation  INTEGER NOT NULL,
  best        INTEGER NOT NULL,
  mean        REAL    NOT NULL,
  min         INTEGER NOT NULL,
  median      REAL    NOT NULL,
  std         REAL    NOT NULL,
  solved      INTEGER NOT NULL,
  agent_steps INTEGER NOT NULL,
  elapsed_ms  REAL    NOT NULL,
  PRIMARY KEY (job_id, run, generation),
  FOREIGN KEY (job_id, run) REFERENCES runs (job_id, run) ON DELETE CASCADE
) WITHOUT ROWID;

-- Only the latest checkpoint of a run is kept.
CREATE TABLE checkpoints (
  job_id     INTEGER NOT NULL,
  run        INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  data       BLOB    NOT NULL,
  PRIMARY KEY (job_id, run),
  FOREIGN KEY (job_id, run) REFERENCES runs (job_id, run) ON DELETE CASCADE
) WITHOUT ROWID;

-- The event log: its id is the SSE event id.
CREATE TABLE events (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  job_id     INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  kind       TEXT    NOT NULL CHECK (kind IN ('generation', 'status', 'end')),
  run        INTEGER,
  generation INTEGER,
  data       TEXT    NOT NULL
);
CREATE INDEX events_by_job ON events (job_id, id);
CREATE INDEX events_by_run ON events (job_id, run, generation);

CREATE TABLE idempotency_keys (
  key    TEXT    PRIMARY KEY,
  config TEXT    NOT NULL,  -- the canonical configuration the key was first used with
  job_id INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE
);

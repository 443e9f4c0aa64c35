-- Schema version 3: studies (docs/studies.md). A study row holds the definition (canonical JSON,
-- every default filled in: study_to_json) and whether it was cancelled; its jobs are ordinary
-- jobs that name it, with their index in the study's plan. Deleting a study deletes its jobs
-- (and so their runs, statistics, checkpoints and events). A study's status is derived from its
-- jobs' when read; `status` records only what was asked of the study itself.

CREATE TABLE studies (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  name            TEXT    NOT NULL,
  definition      TEXT    NOT NULL,
  status          TEXT    NOT NULL DEFAULT 'active' CHECK (status IN ('active', 'cancelled')),
  created_at      TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  idempotency_key TEXT    UNIQUE
);

ALTER TABLE jobs ADD COLUMN study_id INTEGER REFERENCES studies (id) ON DELETE CASCADE;
ALTER TABLE jobs ADD COLUMN study_job INTEGER;  -- index in the study's plan; NULL without a study
CREATE INDEX jobs_by_study ON jobs (study_id, study_job);

-- Schema version 2: a generation is stored once. Its event in the log keeps its id (the SSE id),
-- kind, run and generation; the payload is the stats row of that run and generation, rebuilt when
-- the event is read. Other events keep their payload text. SQLite cannot drop a NOT NULL
-- constraint in place, so the table is rebuilt; ids and the id sequence are kept.

CREATE TABLE events_v2 (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  job_id     INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  kind       TEXT    NOT NULL CHECK (kind IN ('generation', 'status', 'end')),
  run        INTEGER,
  generation INTEGER,
  data       TEXT,  -- NULL exactly for generation events
  CHECK ((kind = 'generation') = (data IS NULL))
);
INSERT INTO events_v2 (id, job_id, kind, run, generation, data)
  SELECT id, job_id, kind, run, generation, CASE WHEN kind = 'generation' THEN NULL ELSE data END
  FROM events;
-- The next id continues after the highest ever given, even if its job was deleted since.
-- (sqlite_sequence has no key on name: update the row the copy made, or add one if it made none.)
UPDATE sqlite_sequence
  SET seq = max(seq, coalesce((SELECT seq FROM sqlite_sequence WHERE name = 'events'), 0))
  WHERE name = 'events_v2';
INSERT INTO sqlite_sequence (name, seq)
  SELECT 'events_v2', seq FROM sqlite_sequence
  WHERE name = 'events' AND NOT EXISTS (SELECT 1 FROM sqlite_sequence WHERE name = 'events_v2');
DROP TABLE events;
ALTER TABLE events_v2 RENAME TO events;
CREATE INDEX events_by_job ON events (job_id, id);
CREATE INDEX events_by_run ON events (job_id, run, generation);

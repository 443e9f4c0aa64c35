-- Idempotency keys keep the response they were first answered with (replayed as it was) and
-- when they were made (keys expire after JobStore's kIdempotencyKeyTtlSeconds), as the SQLite
-- store's 0005. Keys made before this migration count as made now.
ALTER TABLE idempotency_keys ADD COLUMN response text;
ALTER TABLE idempotency_keys ADD COLUMN created_at timestamptz NOT NULL DEFAULT now();

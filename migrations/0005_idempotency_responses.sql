-- Idempotency keys keep the response they were first answered with (replayed as it was) and
-- when they were made (keys expire: see JobStore::kIdempotencyKeyTtl). Keys made before this
-- migration count as made now.
ALTER TABLE idempotency_keys ADD COLUMN response TEXT;
ALTER TABLE idempotency_keys ADD COLUMN created_at TEXT;
UPDATE idempotency_keys SET created_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now');

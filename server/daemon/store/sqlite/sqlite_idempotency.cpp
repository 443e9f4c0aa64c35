// Idempotency keys: the job a key was first used for, and the response kept for it.
#include "daemon/store/sqlite/sqlite_session.hpp"

namespace ala::daemon {

std::optional<SqliteStore::Session::KeyedJob> SqliteStore::Session::job_for_key(
    const std::string& key, const std::string& canonical) {
  // Expired keys go first: ISO-8601 UTC strings of one format compare as times.
  const std::string ttl = std::to_string(-kIdempotencyKeyTtlSeconds) + " seconds";  // "-86400 ..."
  db_.prepare(
         "DELETE FROM idempotency_keys WHERE created_at < strftime('%Y-%m-%dT%H:%M:%fZ', "
         "'now', ?)")
      .bind(1, ttl)
      .run();
  Statement seen =
      db_.prepare("SELECT config, job_id, response FROM idempotency_keys WHERE key = ?");
  seen.bind(1, key);
  if (!seen.step()) return std::nullopt;
  if (seen.text(0) != canonical)
    throw IdempotencyConflict("Idempotency-Key was already used for a different job configuration");
  return KeyedJob{seen.int64(1), seen.opt_text(2)};
}

void SqliteStore::Session::insert_key(const std::string& key, const std::string& canonical,
                                      std::int64_t job) {
  db_.prepare(
         "INSERT INTO idempotency_keys (key, config, job_id, created_at) "
         "VALUES (?, ?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))")
      .bind(1, key)
      .bind(2, canonical)
      .bind(3, job)
      .run();
}

void SqliteStore::Session::keep_response(const std::string& idempotency_key,
                                         const std::string& body) {
  db_.prepare("UPDATE idempotency_keys SET response = ? WHERE key = ?")
      .bind(1, body)
      .bind(2, idempotency_key)
      .run();
}

}  // namespace ala::daemon

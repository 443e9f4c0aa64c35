// Idempotency keys of job submissions: expiry, the job a key was first used for, and the response
// replayed for it. (A study's key is a column of its row: postgres_study_store.cpp.)
#include "daemon/store/postgres/postgres_session.hpp"

namespace ala::daemon {

std::optional<PostgresStore::Session::KeyedJob> PostgresStore::Session::job_for_key(
    pqxx::transaction_base& tx, const std::string& key, const std::string& canonical) {
  // Expired keys go first, as in the SQLite store.
  tx.exec_params(
      "DELETE FROM idempotency_keys WHERE created_at < now() - $1 * interval "
      "'1 second'",
      kIdempotencyKeyTtlSeconds);
  const pqxx::result seen =
      tx.exec_params("SELECT config, job_id, response FROM idempotency_keys WHERE key = $1", key);
  if (seen.empty()) return std::nullopt;
  if (seen[0][0].as<std::string>() != canonical)
    throw IdempotencyConflict(
        "Idempotency-Key was already used for a different job "
        "configuration");
  KeyedJob job;
  job.id = seen[0][1].as<std::int64_t>();
  if (!seen[0][2].is_null()) job.response = seen[0][2].as<std::string>();
  return job;
}

void PostgresStore::Session::insert_key(pqxx::transaction_base& tx, const std::string& key,
                                        const std::string& canonical, std::int64_t job) {
  tx.exec_params("INSERT INTO idempotency_keys (key, config, job_id) VALUES ($1, $2, $3)", key,
                 canonical, job);
}

void PostgresStore::Session::keep_response(const std::string& idempotency_key,
                                           const std::string& body) {
  pqxx::work tx(conn_);
  tx.exec_params("UPDATE idempotency_keys SET response = $1 WHERE key = $2", body, idempotency_key);
  tx.commit();
}

}  // namespace ala::daemon

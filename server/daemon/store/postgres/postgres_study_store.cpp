// Studies in PostgreSQL (migrations/postgres/0003_studies.sql), the concepts and answers of the
// SQLite store's (store/sqlite/study_store.cpp): the study row and all its jobs written in one
// transaction, in the plan's order (so every node works on them in that order); the tag on each
// job; outcomes from the runs' stored figures, whichever node computed them; cancel and delete
// of the whole study in one transaction. A study's cancel goes through each job's cancel, whose
// trigger tells every node to stop the job's runs.
#include <nlohmann/json.hpp>

#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

namespace {

#define ALA_PG_STUDY_COLUMNS "id, name, definition, status, " ALA_PG_TIME("created_at")

// Row locks on the study's row: the first lock of its cancel and delete, which serialises them.
bool lock_study(pqxx::transaction_base& tx, std::int64_t id) {
  return !tx.exec_params("SELECT 1 FROM studies WHERE id = $1 FOR UPDATE", id).empty();
}

}  // namespace

JobStudyRef PostgresStore::Session::job_study_ref(pqxx::transaction_base& tx, std::int64_t study_id,
                                                  int index) {
  StudyPtr study = studies_.find(study_id);
  if (!study) {
    const pqxx::result s = tx.exec_params("SELECT definition FROM studies WHERE id = $1", study_id);
    if (s.empty())
      throw std::runtime_error("a job names study " + std::to_string(study_id) +
                               ", which does not exist");
    study = studies_.get(study_id, s[0][0].as<std::string>());
  }
  return {study_id, index, study};
}

StudySummary PostgresStore::Session::load_study_row(pqxx::transaction_base& tx,
                                                    const pqxx::row& row) {
  StudySummary s;
  s.id = row[0].as<std::int64_t>();
  s.name = row[1].as<std::string>();
  s.study = studies_.get(s.id, row[2].as<std::string>());
  s.cancelled = row[3].as<std::string>() == "cancelled";
  s.created_at = row[4].as<std::string>();
  const pqxx::result jobs = tx.exec_params(
      "SELECT id, study_job, status FROM jobs WHERE study_id = $1 ORDER BY study_job", s.id);
  for (const pqxx::row& j : jobs)
    s.jobs.push_back({j[0].as<std::int64_t>(), j[1].as<int>(), status_field(j[2])});
  return s;
}

StudySubmitResult PostgresStore::Session::submit_study(
    const StudyPtr& s, const std::optional<std::string>& idempotency_key) {
  const std::string definition = study::study_to_json(*s).dump();
  // Two nodes may take the same new key at once: the loser's insert violates the key's
  // uniqueness (nothing of its study is written), and its second round finds the winner's.
  for (int round = 0;; ++round) {
    try {
      std::int64_t id = 0;
      bool created = false;
      std::vector<std::pair<std::int64_t, JobConfigPtr>> made;
      {
        pqxx::work tx(conn_);
        if (idempotency_key) {
          const pqxx::result seen = tx.exec_params(
              "SELECT id, definition FROM studies WHERE idempotency_key = $1", *idempotency_key);
          if (!seen.empty()) {
            if (seen[0][1].as<std::string>() != definition)
              throw IdempotencyConflict("Idempotency-Key was already used for a different study");
            id = seen[0][0].as<std::int64_t>();
          }
        }
        if (id == 0) {
          id = tx.exec_params1(
                     "INSERT INTO studies (name, definition, idempotency_key) "
                     "VALUES ($1, $2, $3) RETURNING id",
                     s->name, definition, Nullable(idempotency_key).get())[0]
                   .as<std::int64_t>();
          for (std::size_t j = 0; j < s->jobs.size(); ++j) {
            auto config = std::make_shared<const JobConfig>(s->jobs[j].config);
            const std::int64_t job_id =
                insert_job(tx, *config, job_config_to_json(*config).dump(), id, int(j));
            made.emplace_back(job_id, std::move(config));
          }
          created = true;
        }
        tx.commit();
      }
      if (created) {
        studies_.put(id, s);
        for (auto& [job_id, config] : made) configs_.put(job_id, std::move(config));
      }
      return {*study(id), created};
    } catch (const pqxx::unique_violation&) {
      if (round > 0 || !idempotency_key) throw;
    }
  }
}

std::optional<StudySummary> PostgresStore::Session::study(std::int64_t id) {
  ReadTx tx(conn_);
  const pqxx::result r =
      tx.exec_params("SELECT " ALA_PG_STUDY_COLUMNS " FROM studies WHERE id = $1", id);
  if (r.empty()) return std::nullopt;
  return load_study_row(tx, r[0]);
}

std::vector<StudySummary> PostgresStore::Session::studies(const StudyFilter& filter, int limit,
                                                          std::optional<std::int64_t> before) {
  ReadTx tx(conn_);
  // A tag is a member of the definition's "tags" list (absent when it has none).
  const pqxx::result r = tx.exec_params(
      "SELECT " ALA_PG_STUDY_COLUMNS
      " FROM studies WHERE ($1::bigint IS NULL OR id < $1) "
      "AND ($3::text IS NULL OR name = $3) "
      "AND ($4::text IS NULL OR (definition::jsonb -> 'tags') ? $4) "
      "ORDER BY id DESC LIMIT $2",
      Nullable(before).get(), limit, Nullable(filter.name).get(), Nullable(filter.tag).get());
  std::vector<StudySummary> result;
  for (const pqxx::row& row : r) result.push_back(load_study_row(tx, row));
  return result;
}

std::optional<std::vector<study::RunOutcome>> PostgresStore::Session::study_outcomes(
    std::int64_t id) {
  ReadTx tx(conn_);  // one moment of the runs and their statistics
  if (tx.exec_params("SELECT 1 FROM studies WHERE id = $1", id).empty()) return std::nullopt;
  // A run's agent-steps and wall time are the sums over its stored generations (elapsed_ms is
  // each generation's evaluation and breeding), so time a node was down does not count, and
  // generations redone after a take-over are counted once (a rewind forgot the first ones).
  // Its test figures are those of its last generation (NULL for a job without test worlds).
  const pqxx::result r = tx.exec_params(
      "SELECT j.study_job, r.run, r.seed, r.solved, r.generation, coalesce(r.best_fitness, 0), "
      "coalesce(r.last_mean, 0), coalesce(t.steps, 0), coalesce(t.wall, 0), "
      "last.test_mean, last.test_survived "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "LEFT JOIN LATERAL (SELECT sum(agent_steps)::bigint AS steps, sum(elapsed_ms) AS wall "
      "FROM stats s WHERE s.job_id = r.job_id AND s.run = r.run) t ON true "
      "LEFT JOIN stats last ON last.job_id = r.job_id AND last.run = r.run AND "
      "last.generation = r.generation "
      "WHERE j.study_id = $1 AND r.status = 'completed' ORDER BY j.study_job, r.run",
      id);
  std::vector<study::RunOutcome> result;
  result.reserve(r.size());
  for (const pqxx::row& row : r) {
    study::RunOutcome o;
    o.job = row[0].as<int>();
    o.run = row[1].as<int>();
    o.seed = std::uint64_t(row[2].as<std::int64_t>());
    o.solved = row[3].as<bool>();
    o.generations = row[4].as<int>();
    o.best_score = row[5].as<int>();
    o.mean = real(row[6]);
    o.agent_steps = std::uint64_t(row[7].as<std::int64_t>());
    o.wall_ms = real(row[8]);
    o.test_mean = opt_real(row[9]);
    o.test_survived = opt_real(row[10]);
    result.push_back(o);
  }
  return result;
}

CancelResult PostgresStore::Session::cancel_study(std::int64_t id) {
  pqxx::work tx(conn_);
  if (!lock_study(tx, id)) return CancelResult::not_found;
  const pqxx::result row =
      tx.exec_params("SELECT " ALA_PG_STUDY_COLUMNS " FROM studies WHERE id = $1", id);
  const StudySummary s = load_study_row(tx, row.at(0));
  const Status before = study_status(s);
  if (s.cancelled && is_terminal(before)) return CancelResult::already_cancelled;
  if (is_terminal(before)) return CancelResult::finished;
  tx.exec_params("UPDATE studies SET status = 'cancelled' WHERE id = $1", id);
  // In job order (the study's jobs were made in id order): each job's locks in the jobs' order.
  for (const StudyJobState& j : s.jobs)
    if (!is_terminal(j.status)) cancel_in_transaction(tx, j.job_id);
  tx.commit();
  return CancelResult::cancelled;
}

DeleteResult PostgresStore::Session::delete_study(std::int64_t id) {
  pqxx::work tx(conn_);
  if (!lock_study(tx, id)) return DeleteResult::not_found;
  // Every run of the study's jobs locked first, in (job, run) order: a node's claim that comes
  // later passes them by (SKIP LOCKED), and one that came first has committed when the lock is
  // granted, so a run it took is seen running below and nothing is deleted.
  const pqxx::result jobs =
      tx.exec_params("SELECT id FROM jobs WHERE study_id = $1 ORDER BY id", id);
  tx.exec_params(
      "SELECT r.job_id, r.run FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE j.study_id = $1 ORDER BY r.job_id, r.run FOR UPDATE OF r",
      id);
  const bool running = tx.exec_params1(
                             "SELECT count(*) FROM jobs j WHERE j.study_id = $1 AND "
                             "(j.status = 'running' OR EXISTS (SELECT 1 FROM runs r WHERE "
                             "r.job_id = j.id AND r.status = 'running'))",
                             id)[0]
                           .as<std::int64_t>() > 0;
  if (running) return DeleteResult::running;
  tx.exec_params("DELETE FROM studies WHERE id = $1", id);  // its jobs go with it (cascade)
  tx.commit();
  for (const pqxx::row& j : jobs) configs_.forget(j[0].as<std::int64_t>());
  studies_.forget(id);
  return DeleteResult::deleted;
}

}  // namespace ala::daemon

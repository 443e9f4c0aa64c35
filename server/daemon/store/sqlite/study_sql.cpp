#include <stdexcept>

#include <nlohmann/json.hpp>

#include "daemon/store/job_store.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"
#include "daemon/store/sqlite/study_sql.hpp"

namespace ala::daemon::sqlite_studies {
namespace {

using sqlite_values::status_column;

#define ALA_STUDY_COLUMNS "id, name, definition, status, created_at"

StudySummary load_row(Database& db, StudyCache& cache, Statement& row) {
  StudySummary s;
  s.id = row.int64(0);
  s.name = row.text(1);
  s.study = cache.get(s.id, row.text(2));
  s.cancelled = row.text(3) == "cancelled";
  s.created_at = row.text(4);
  Statement jobs =
      db.prepare("SELECT id, study_job, status FROM jobs WHERE study_id = ? ORDER BY study_job");
  jobs.bind(1, s.id);
  while (jobs.step()) s.jobs.push_back({jobs.int64(0), int(jobs.int64(1)), status_column(jobs, 2)});
  return s;
}

}  // namespace

std::optional<std::int64_t> study_for_key(Database& db, const std::string& key,
                                          const std::string& definition) {
  Statement seen = db.prepare("SELECT id, definition FROM studies WHERE idempotency_key = ?");
  seen.bind(1, key);
  if (!seen.step()) return std::nullopt;
  if (seen.text(1) != definition)
    throw IdempotencyConflict("Idempotency-Key was already used for a different study");
  return seen.int64(0);
}

std::int64_t insert_study(Database& db, const study::Study& s, const std::string& definition,
                          const std::optional<std::string>& key) {
  db.prepare("INSERT INTO studies (name, definition, idempotency_key) VALUES (?, ?, ?)")
      .bind(1, s.name)
      .bind(2, definition)
      .bind(3, key)
      .run();
  return db.last_insert_rowid();
}

void tag_job(Database& db, std::int64_t job_id, std::int64_t study_id, int index) {
  db.prepare("UPDATE jobs SET study_id = ?, study_job = ? WHERE id = ?")
      .bind(1, study_id)
      .bind(2, index)
      .bind(3, job_id)
      .run();
}

JobStudyRef job_ref(Database& db, StudyCache& cache, std::int64_t study_id, int index) {
  StudyPtr study = cache.find(study_id);
  if (!study) {
    Statement s = db.prepare("SELECT definition FROM studies WHERE id = ?");
    s.bind(1, study_id);
    if (!s.step())
      throw DatabaseError(
          0, "a job names study " + std::to_string(study_id) + ", which does not exist");
    study = cache.get(study_id, s.text(0));
  }
  return {study_id, index, study};
}

std::optional<StudySummary> load_study(Database& db, StudyCache& cache, std::int64_t id) {
  Statement s = db.prepare("SELECT " ALA_STUDY_COLUMNS " FROM studies WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return load_row(db, cache, s);
}

std::vector<StudySummary> load_studies(Database& db, StudyCache& cache, const StudyFilter& filter,
                                       int limit, std::optional<std::int64_t> before) {
  // A tag is a member of the definition's "tags" list (absent when it has none).
  Statement s =
      db.prepare("SELECT " ALA_STUDY_COLUMNS
                 " FROM studies "
                 "WHERE (?1 IS NULL OR id < ?1) AND (?3 IS NULL OR name = ?3) "
                 "AND (?4 IS NULL OR EXISTS (SELECT 1 FROM json_each(studies.definition, '$.tags') "
                 "WHERE value = ?4)) ORDER BY id DESC LIMIT ?2");
  s.bind(1, before).bind(2, limit);
  if (filter.name) s.bind(3, *filter.name);
  if (filter.tag) s.bind(4, *filter.tag);
  std::vector<StudySummary> result;
  while (s.step()) result.push_back(load_row(db, cache, s));
  return result;
}

std::vector<study::RunOutcome> load_outcomes(Database& db, std::int64_t id) {
  // A run's agent-steps and wall time are the sums over its stored generations (elapsed_ms is
  // each generation's evaluation and breeding), so time the daemon was down does not count. Its
  // test figures are those of its last generation (NULL for a job without test worlds).
  Statement s = db.prepare(
      "SELECT j.study_job, r.run, r.seed, r.solved, r.generation, coalesce(r.best_fitness, 0), "
      "coalesce(r.last_mean, 0), "
      "(SELECT coalesce(sum(agent_steps), 0) FROM stats t WHERE t.job_id = r.job_id AND "
      "t.run = r.run), "
      "(SELECT coalesce(sum(elapsed_ms), 0) FROM stats t WHERE t.job_id = r.job_id AND "
      "t.run = r.run), "
      "last.test_mean, last.test_survived "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "LEFT JOIN stats last ON last.job_id = r.job_id AND last.run = r.run AND "
      "last.generation = r.generation "
      "WHERE j.study_id = ? AND r.status = 'completed' ORDER BY j.study_job, r.run");
  s.bind(1, id);
  std::vector<study::RunOutcome> result;
  while (s.step()) {
    study::RunOutcome o;
    o.job = int(s.int64(0));
    o.run = int(s.int64(1));
    o.seed = std::uint64_t(s.int64(2));
    o.solved = s.int64(3) != 0;
    o.generations = int(s.int64(4));
    o.best_score = int(s.int64(5));
    o.mean = s.real(6);
    o.agent_steps = std::uint64_t(s.int64(7));
    o.wall_ms = s.real(8);
    o.test_mean = s.opt_real(9);
    o.test_survived = s.opt_real(10);
    result.push_back(o);
  }
  return result;
}

bool mark_cancelled(Database& db, std::int64_t id) {
  db.prepare("UPDATE studies SET status = 'cancelled' WHERE id = ?").bind(1, id).run();
  return db.changes() > 0;
}

bool any_running(Database& db, std::int64_t id) {
  Statement s = db.prepare(
      "SELECT count(*) FROM jobs j WHERE j.study_id = ?1 AND (j.status = 'running' OR EXISTS "
      "(SELECT 1 FROM runs r WHERE r.job_id = j.id AND r.status = 'running'))");
  s.bind(1, id).step();
  return s.int64(0) > 0;
}

void delete_study_row(Database& db, std::int64_t id) {
  db.prepare("DELETE FROM studies WHERE id = ?").bind(1, id).run();
}

}  // namespace ala::daemon::sqlite_studies

// Jobs: submitting (with an idempotency key), reading, listing, cancelling, deleting, counting.
#include <nlohmann/json.hpp>

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"
#include "daemon/store/sqlite/study_sql.hpp"

namespace ala::daemon {

using sqlite_values::status_column;

#define ALA_JOB_COLUMNS \
  "id, name, status, config, created_at, started_at, finished_at, error, study_id, study_job"

SubmitResult SqliteStore::Session::submit(const JobConfigPtr& config,
                                          const std::optional<std::string>& idempotency_key) {
  const std::string canonical = job_config_to_json(*config).dump();
  Transaction tx(db_);
  if (idempotency_key) {
    if (auto seen = job_for_key(*idempotency_key, canonical)) {
      tx.commit();
      return {*job(seen->id), false, std::move(seen->response)};
    }
  }
  const std::int64_t id = insert_job(*config, canonical);
  if (idempotency_key) insert_key(*idempotency_key, canonical, id);
  tx.commit();
  configs_.put(id, config);
  return {*job(id), true, std::nullopt};
}

std::int64_t SqliteStore::Session::insert_job(const JobConfig& config,
                                              const std::string& canonical) {
  db_.prepare(
         "INSERT INTO jobs (name, status, config, stop_when_solved) VALUES (?, 'queued', ?, ?)")
      .bind(1, config.name)
      .bind(2, canonical)
      .bind(3, scheduling_unit(config.stop_when_solved))
      .run();
  const std::int64_t id = db_.last_insert_rowid();
  Statement insert_run =
      db_.prepare("INSERT INTO runs (job_id, run, seed, status) VALUES (?, ?, ?, 'queued')");
  for (int r = 0; r < config.runs; ++r)
    insert_run.bind(1, id).bind(2, r).bind(3, std::int64_t(run_seed(config, r))).run();
  add_events(id, lifecycle::submitted(id));
  return id;
}

JobSummary SqliteStore::Session::load_job(Statement& row) {
  JobSummary j;
  j.id = row.int64(0);
  j.name = row.text(1);
  j.status = status_column(row, 2);
  j.config = configs_.get(j.id, row.text(3));
  j.created_at = row.text(4);
  j.started_at = row.opt_text(5);
  j.finished_at = row.opt_text(6);
  j.error = row.opt_text(7);
  if (auto study = row.opt_int64(8))
    j.study = sqlite_studies::job_ref(db_, studies_, *study, int(row.int64(9)));
  j.runs = load_runs(j.id);
  if (j.status == Status::queued) {
    Statement ahead = db_.prepare(
        "SELECT count(DISTINCT job_id) FROM runs WHERE status = 'queued' AND job_id < ?");
    ahead.bind(1, j.id).step();
    j.queue_position = ahead.int64(0) + 1;
  }
  lifecycle::summarise_best(j);
  return j;
}

std::vector<RunSummary> SqliteStore::Session::load_runs(std::int64_t job) {
  Statement s = db_.prepare(
      "SELECT run, seed, status, generation, best_fitness, last_mean, solved, started_at, "
      "finished_at, (julianday(coalesce(finished_at, 'now')) - julianday(started_at)) * 86400000 "
      "FROM runs WHERE job_id = ? ORDER BY run");
  s.bind(1, job);
  std::vector<RunSummary> runs;
  while (s.step()) {
    RunSummary r;
    r.run = int(s.int64(0));
    r.seed = std::uint64_t(s.int64(1));
    r.status = status_column(s, 2);
    r.generation = int(s.int64(3));
    if (auto b = s.opt_int64(4)) r.best = int(*b);
    r.mean = s.opt_real(5);
    r.solved = s.int64(6) != 0;
    r.started_at = s.opt_text(7);
    r.finished_at = s.opt_text(8);
    r.wall_ms = s.opt_real(9);
    runs.push_back(r);
  }
  return runs;
}

std::optional<JobSummary> SqliteStore::Session::job(std::int64_t id) {
  Statement s = db_.prepare("SELECT " ALA_JOB_COLUMNS " FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return load_job(s);
}

bool SqliteStore::Session::job_exists(std::int64_t id) { return job_status(id).has_value(); }

std::optional<Status> SqliteStore::Session::job_status(std::int64_t id) {
  Statement s = db_.prepare("SELECT status FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return status_column(s, 0);
}

std::vector<JobSummary> SqliteStore::Session::jobs(const JobFilter& filter, int limit,
                                                   std::optional<std::int64_t> before) {
  // A tag is a member of the configuration's "tags" list (absent when it has none).
  Statement s = db_.prepare("SELECT " ALA_JOB_COLUMNS
                            " FROM jobs "
                            "WHERE (?1 IS NULL OR status = ?1) AND (?2 IS NULL OR id < ?2) "
                            "AND (?4 IS NULL OR name = ?4) AND (?5 IS NULL OR study_id = ?5) "
                            "AND (?6 IS NULL OR EXISTS (SELECT 1 FROM json_each(jobs.config, "
                            "'$.tags') WHERE value = ?6)) "
                            "ORDER BY id DESC LIMIT ?3");
  if (filter.status) s.bind(1, std::string_view(to_string(*filter.status)));
  s.bind(2, before).bind(3, limit);
  if (filter.name) s.bind(4, *filter.name);
  s.bind(5, filter.study);
  if (filter.tag) s.bind(6, *filter.tag);
  std::vector<JobSummary> result;
  while (s.step()) result.push_back(load_job(s));
  return result;
}

CancelResult SqliteStore::Session::cancel(std::int64_t job) {
  Transaction tx(db_);
  const CancelResult result = cancel_in_transaction(job);
  if (result == CancelResult::cancelled) tx.commit();
  return result;
}

CancelResult SqliteStore::Session::cancel_in_transaction(std::int64_t job) {
  if (auto refused = lifecycle::cancel_refused(job_status(job))) return *refused;
  db_.prepare("UPDATE jobs SET status = 'cancelled' WHERE id = ?").bind(1, job).run();
  Statement queued = db_.prepare(
      "SELECT run, generation FROM runs WHERE job_id = ? AND status = 'queued' ORDER BY run");
  queued.bind(1, job);
  std::vector<lifecycle::RunAt> runs;
  while (queued.step()) runs.push_back({int(queued.int64(0)), int(queued.int64(1))});
  for (const lifecycle::RunAt& r : runs) set_run_status(job, r.run, Status::cancelled);
  add_events(job, lifecycle::cancelled(job, runs));
  if (!finish_job_if_done(job)) add_event(job, lifecycle::cancel_without_end(job));
  return CancelResult::cancelled;
}

DeleteResult SqliteStore::Session::remove(std::int64_t job) {
  Transaction tx(db_);
  Statement s = db_.prepare(
      "SELECT j.status, (SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = "
      "'running') FROM jobs j WHERE j.id = ?");
  s.bind(1, job);
  const bool found = s.step();
  if (auto refused = lifecycle::delete_refused(
          found ? std::optional(status_column(s, 0)) : std::nullopt, found ? s.int64(1) : 0))
    return *refused;
  db_.prepare("DELETE FROM jobs WHERE id = ?").bind(1, job).run();
  tx.commit();
  configs_.forget(job);
  return DeleteResult::deleted;
}

ExtendResult SqliteStore::Session::extend(std::int64_t job, const JobConfigPtr& config) {
  Transaction tx(db_);
  Statement row = db_.prepare("SELECT status, config FROM jobs WHERE id = ?");
  row.bind(1, job);
  if (!row.step()) return *lifecycle::extend_refused(std::nullopt, 0);
  const Status status = status_column(row, 0);
  const JobConfigPtr before = configs_.get(job, row.text(1));
  Statement runs =
      db_.prepare("SELECT run, status, generation, solved FROM runs WHERE job_id = ? ORDER BY run");
  runs.bind(1, job);
  std::vector<lifecycle::RunAt> going_on;
  std::size_t all = 0;
  std::int64_t open = 0;
  while (runs.step()) {
    ++all;
    open += !is_terminal(status_column(runs, 1));
    if (lifecycle::extends_run(status_column(runs, 1), int(runs.int64(2)), runs.int64(3) != 0,
                               *before))
      going_on.push_back({int(runs.int64(0)), int(runs.int64(2))});
  }
  if (auto refused = lifecycle::extend_refused(status, open)) return *refused;
  if (!lifecycle::extends_job(*before, going_on.size(), all)) return ExtendResult::solved;
  const std::string canonical = job_config_to_json(*config).dump();
  db_.prepare("UPDATE jobs SET status = 'queued', config = ?, finished_at = NULL WHERE id = ?")
      .bind(1, canonical)
      .bind(2, job)
      .run();
  for (const lifecycle::RunAt& r : going_on) set_run_status(job, r.run, Status::queued);
  add_events(job, lifecycle::extended(job, going_on));
  tx.commit();
  configs_.put(job, config);
  return ExtendResult::extended;
}

StoreCounts SqliteStore::Session::counts() {
  StoreCounts c;
  for (int i = 0; i < 5; ++i) c.jobs_by_status.emplace_back(Status(i), 0);
  Statement jobs = db_.prepare("SELECT status, count(*) FROM jobs GROUP BY status");
  while (jobs.step()) c.jobs_by_status[std::size_t(status_column(jobs, 0))].second = jobs.int64(1);
  Statement runs = db_.prepare(
      "SELECT status, count(*) FROM runs WHERE status IN ('queued', 'running') GROUP BY status");
  while (runs.step())
    (status_column(runs, 0) == Status::queued ? c.runs_queued : c.runs_running) = runs.int64(1);
  return c;
}

}  // namespace ala::daemon

#include "daemon/store/sqlite/sqlite_store.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/run/generation_stats.hpp"
#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/study_sql.hpp"

namespace ala::daemon {
namespace {

// Timestamps are written by SQLite: UTC, ISO-8601, milliseconds.
#define ALA_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"
// The columns of a stats row, in stats_columns() order; _S with the table alias "s." (the first
// column's alias comes from the query).
#define ALA_STATS_COLUMNS \
  "run, generation, best, mean, min, median, std, solved, agent_steps, elapsed_ms, test_mean, " \
  "test_survived"
#define ALA_STATS_COLUMNS_S                                                                     \
  "run, s.generation, s.best, s.mean, s.min, s.median, s.std, s.solved, s.agent_steps, "     \
  "s.elapsed_ms, s.test_mean, s.test_survived"

std::vector<std::uint8_t> genes_to_blob(const std::vector<double>& genes) {
  std::vector<std::uint8_t> bytes(genes.size() * sizeof(double));
  if (!genes.empty()) std::memcpy(bytes.data(), genes.data(), bytes.size());
  return bytes;
}

std::vector<double> genes_from_blob(const std::vector<std::uint8_t>& bytes) {
  std::vector<double> genes(bytes.size() / sizeof(double));
  if (!genes.empty()) std::memcpy(genes.data(), bytes.data(), genes.size() * sizeof(double));
  return genes;
}

Status status_column(const Statement& s, int col) {
  auto status = status_from_string(s.text(col));
  if (!status) throw DatabaseError(0, "unknown status in the database: " + s.text(col));
  return *status;
}

// A stats row, its twelve columns from `first` on.
GenerationStats stats_columns(const Statement& s, int first) {
  GenerationStats g;
  g.run = int(s.int64(first));
  g.generation = int(s.int64(first + 1));
  g.best = s.real(first + 2);
  g.mean = s.real(first + 3);
  g.min = s.real(first + 4);
  g.median = s.real(first + 5);
  g.std = s.real(first + 6);
  g.solved = int(s.int64(first + 7));
  g.agent_steps = std::uint64_t(s.int64(first + 8));
  g.elapsed_ms = s.real(first + 9);
  g.test_mean = s.opt_real(first + 10);
  g.test_survived = s.opt_real(first + 11);
  return g;
}

}  // namespace

// One connection and the store's SQL. Not thread-safe: SqliteStore lends it to one call at a
// time. Configurations come from (and go to) the store's shared cache.
class SqliteStore::Connection {
 public:
  Connection(const std::string& path, ConfigCache& configs, StudyCache& studies)
      : db_(path, Database::Mode::read_write), configs_(configs), studies_(studies) {
    db_.configure_for_use();
  }

  SubmitResult submit(const JobConfigPtr& config,
                      const std::optional<std::string>& idempotency_key);
  void keep_response(const std::string& idempotency_key, const std::string& body) {
    db_.prepare("UPDATE idempotency_keys SET response = ? WHERE key = ?")
        .bind(1, body)
        .bind(2, idempotency_key)
        .run();
  }
  std::optional<JobSummary> job(std::int64_t id);
  std::vector<JobSummary> jobs(std::optional<Status> status, int limit,
                               std::optional<std::int64_t> before);
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  bool job_exists(std::int64_t job);
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit);
  StoreCounts counts();
  std::int64_t max_value_bytes() { return db_.max_value_bytes(); }
  StudySubmitResult submit_study(const StudyPtr& study,
                                 const std::optional<std::string>& idempotency_key);
  std::optional<StudySummary> study(std::int64_t id);
  std::vector<StudySummary> studies(int limit, std::optional<std::int64_t> before);
  std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id);
  CancelResult cancel_study(std::int64_t id);
  DeleteResult delete_study(std::int64_t id);
  int requeue_interrupted();
  std::optional<WorkUnit> claim();
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  void rewind(std::int64_t job, int run, int generation, const BestGenome& best);
  bool record(std::int64_t job, std::span<const RunProgress> progress);
  void fail(std::int64_t job, std::span<const int> runs, const std::string& message);

 private:
  JobSummary load_job(Statement& row);
  std::int64_t insert_job(const JobConfig& config, const std::string& canonical);
  CancelResult cancel_in_transaction(std::int64_t job);
  std::vector<RunSummary> load_runs(std::int64_t job);
  void add_event(std::int64_t job, const JobEvent& e);
  void set_run_status(std::int64_t job, int run, Status s);
  bool finish_job_if_done(std::int64_t job);

  Database db_;
  ConfigCache& configs_;
  StudyCache& studies_;
};

// ---------------------------------------------------------------------------------------------
// The API's side

SubmitResult SqliteStore::Connection::submit(const JobConfigPtr& config,
                                const std::optional<std::string>& idempotency_key) {
  const std::string canonical = job_config_to_json(*config).dump();
  Transaction tx(db_);
  if (idempotency_key) {
    // Expired keys go first: ISO-8601 UTC strings of one format compare as times.
    std::string ttl = std::to_string(-kIdempotencyKeyTtlSeconds);  // "-86400"
    ttl += " seconds";
    db_.prepare("DELETE FROM idempotency_keys WHERE created_at < strftime('%Y-%m-%dT%H:%M:%fZ', "
                "'now', ?)")
        .bind(1, ttl)
        .run();
    Statement seen =
        db_.prepare("SELECT config, job_id, response FROM idempotency_keys WHERE key = ?");
    seen.bind(1, *idempotency_key);
    if (seen.step()) {
      if (seen.text(0) != canonical)
        throw IdempotencyConflict("Idempotency-Key was already used for a different job "
                                  "configuration");
      const std::int64_t id = seen.int64(1);
      std::optional<std::string> response = seen.opt_text(2);
      tx.commit();
      return {*job(id), false, std::move(response)};
    }
  }
  const std::int64_t id = insert_job(*config, canonical);
  if (idempotency_key)
    db_.prepare("INSERT INTO idempotency_keys (key, config, job_id, created_at) "
                "VALUES (?, ?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))")
        .bind(1, *idempotency_key)
        .bind(2, canonical)
        .bind(3, id)
        .run();
  tx.commit();
  configs_.put(id, config);
  return {*job(id), true, std::nullopt};
}

// The job, its seeded runs and its `queued` event, inside the caller's transaction.
std::int64_t SqliteStore::Connection::insert_job(const JobConfig& config,
                                                 const std::string& canonical) {
  db_.prepare("INSERT INTO jobs (name, status, config, stop_when_solved) VALUES (?, 'queued', ?, ?)")
      .bind(1, config.name)
      .bind(2, canonical)
      .bind(3, scheduling_unit(config.stop_when_solved))
      .run();
  const std::int64_t id = db_.last_insert_rowid();
  Statement insert_run =
      db_.prepare("INSERT INTO runs (job_id, run, seed, status) VALUES (?, ?, ?, 'queued')");
  for (int r = 0; r < config.runs; ++r) {
    insert_run.bind(1, id).bind(2, r).bind(3, std::int64_t(run_seed(config, r))).run();
  }
  add_event(id, job_status_event(id, Status::queued));
  return id;
}

JobSummary SqliteStore::Connection::load_job(Statement& row) {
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
  for (const RunSummary& r : j.runs) {
    if (r.best && (!j.best || *r.best > *j.best)) {
      j.best = r.best;
      j.best_run = r.run;
    }
  }
  return j;
}

std::vector<RunSummary> SqliteStore::Connection::load_runs(std::int64_t job) {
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

#define ALA_JOB_COLUMNS \
  "id, name, status, config, created_at, started_at, finished_at, error, study_id, study_job"

std::optional<JobSummary> SqliteStore::Connection::job(std::int64_t id) {
  Statement s = db_.prepare("SELECT " ALA_JOB_COLUMNS " FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return load_job(s);
}

bool SqliteStore::Connection::job_exists(std::int64_t id) {
  Statement s = db_.prepare("SELECT 1 FROM jobs WHERE id = ?");
  s.bind(1, id);
  return s.step();
}

std::vector<JobSummary> SqliteStore::Connection::jobs(std::optional<Status> status, int limit,
                                    std::optional<std::int64_t> before) {
  Statement s = db_.prepare("SELECT " ALA_JOB_COLUMNS " FROM jobs "
                            "WHERE (?1 IS NULL OR status = ?1) AND (?2 IS NULL OR id < ?2) "
                            "ORDER BY id DESC LIMIT ?3");
  if (status) s.bind(1, std::string_view(to_string(*status)));
  s.bind(2, before).bind(3, limit);
  std::vector<JobSummary> result;
  while (s.step()) result.push_back(load_job(s));
  return result;
}

std::optional<std::vector<GenerationStats>> SqliteStore::Connection::stats(
    std::int64_t job, std::optional<int> run,
                                                         std::optional<int> after, int limit) {
  if (!job_exists(job)) return std::nullopt;
  Statement s = db_.prepare(
      "SELECT " ALA_STATS_COLUMNS " "
      "FROM stats WHERE job_id = ?1 AND (?2 IS NULL OR run = ?2) AND (?3 IS NULL OR generation > ?3) "
      "ORDER BY run, generation LIMIT ?4");
  s.bind(1, job).bind(2, run).bind(3, after).bind(4, limit);
  std::vector<GenerationStats> result;
  while (s.step()) result.push_back(stats_columns(s, 0));
  return result;
}

std::optional<StoredGenome> SqliteStore::Connection::best(std::int64_t job,
                                                          std::optional<int> run) {
  Statement s = db_.prepare(
      "SELECT r.run, r.best_fitness, r.best_generation, r.best_genes, j.config "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.job_id = ?1 AND r.best_genes IS NOT NULL AND (?2 IS NULL OR r.run = ?2) "
      "ORDER BY r.best_fitness DESC, r.run ASC LIMIT 1");
  s.bind(1, job).bind(2, run);
  if (!s.step()) return std::nullopt;
  StoredGenome g;
  g.run = int(s.int64(0));
  g.fitness = int(s.int64(1));
  g.generation = int(s.int64(2));
  g.genes = genes_from_blob(s.blob(3));
  g.config = configs_.get(job, s.text(4));
  return g;
}

CancelResult SqliteStore::Connection::cancel(std::int64_t job) {
  Transaction tx(db_);
  const CancelResult result = cancel_in_transaction(job);
  if (result == CancelResult::cancelled) tx.commit();
  return result;
}

CancelResult SqliteStore::Connection::cancel_in_transaction(std::int64_t job) {
  Statement s = db_.prepare("SELECT status FROM jobs WHERE id = ?");
  s.bind(1, job);
  if (!s.step()) return CancelResult::not_found;
  const Status status = status_column(s, 0);
  if (status == Status::cancelled) return CancelResult::already_cancelled;
  if (is_terminal(status)) return CancelResult::finished;
  db_.prepare("UPDATE jobs SET status = 'cancelled' WHERE id = ?").bind(1, job).run();
  Statement queued = db_.prepare(
      "SELECT run, generation FROM runs WHERE job_id = ? AND status = 'queued' ORDER BY run");
  queued.bind(1, job);
  std::vector<std::pair<int, int>> runs;
  while (queued.step()) runs.emplace_back(int(queued.int64(0)), int(queued.int64(1)));
  for (auto [run, generation] : runs) {
    set_run_status(job, run, Status::cancelled);
    add_event(job, run_status_event(job, run, Status::cancelled, generation));
  }
  if (!finish_job_if_done(job)) add_event(job, job_status_event(job, Status::cancelled));
  return CancelResult::cancelled;
}

DeleteResult SqliteStore::Connection::remove(std::int64_t job) {
  Transaction tx(db_);
  Statement s = db_.prepare(
      "SELECT j.status, (SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = "
      "'running') FROM jobs j WHERE j.id = ?");
  s.bind(1, job);
  if (!s.step()) return DeleteResult::not_found;
  if (status_column(s, 0) == Status::running || s.int64(1) > 0) return DeleteResult::running;
  db_.prepare("DELETE FROM jobs WHERE id = ?").bind(1, job).run();
  tx.commit();
  configs_.forget(job);
  return DeleteResult::deleted;
}

std::vector<JobEvent> SqliteStore::Connection::events(std::int64_t job, std::int64_t after_id,
                                                      int limit) {
  // A generation event's payload is its stats row (stored once); other events keep theirs.
  Statement s = db_.prepare(
      "SELECT e.id, e.kind, e.run, e.generation, e.data, s." ALA_STATS_COLUMNS_S " "
      "FROM events e LEFT JOIN stats s ON e.data IS NULL AND s.job_id = e.job_id "
      "AND s.run = e.run AND s.generation = e.generation "
      "WHERE e.job_id = ? AND e.id > ? ORDER BY e.id LIMIT ?");
  s.bind(1, job).bind(2, after_id).bind(3, limit);
  std::vector<JobEvent> result;
  while (s.step()) {
    const auto kind = event_kind_from_string(s.text(1));
    if (!kind) throw DatabaseError(0, "unknown event kind in the database: " + s.text(1));
    JobEvent e;
    if (const auto data = s.opt_text(4)) {
      e.kind = *kind;
      e.data = *data;
    } else {
      if (s.is_null(5)) throw DatabaseError(0, "event " + std::to_string(s.int64(0)) +
                                                   " has neither a payload nor statistics");
      e = generation_event(stats_columns(s, 5));
    }
    e.id = s.int64(0);
    if (auto run = s.opt_int64(2)) e.run = int(*run);
    if (auto generation = s.opt_int64(3)) e.generation = int(*generation);
    result.push_back(std::move(e));
  }
  return result;
}

StoreCounts SqliteStore::Connection::counts() {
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

// ---------------------------------------------------------------------------------------------
// Studies (their SQL in study_store.cpp)

StudySubmitResult SqliteStore::Connection::submit_study(
    const StudyPtr& s, const std::optional<std::string>& idempotency_key) {
  const std::string definition = study::study_to_json(*s).dump();
  Transaction tx(db_);
  if (idempotency_key) {
    if (auto id = sqlite_studies::study_for_key(db_, *idempotency_key, definition)) {
      tx.commit();
      return {*study(*id), false};
    }
  }
  const std::int64_t id = sqlite_studies::insert_study(db_, *s, definition, idempotency_key);
  std::vector<std::pair<std::int64_t, JobConfigPtr>> made;
  for (std::size_t j = 0; j < s->jobs.size(); ++j) {
    auto config = std::make_shared<const JobConfig>(s->jobs[j].config);
    const std::int64_t job_id = insert_job(*config, job_config_to_json(*config).dump());
    sqlite_studies::tag_job(db_, job_id, id, int(j));
    made.emplace_back(job_id, std::move(config));
  }
  tx.commit();
  studies_.put(id, s);
  for (auto& [job_id, config] : made) configs_.put(job_id, std::move(config));
  return {*study(id), true};
}

std::optional<StudySummary> SqliteStore::Connection::study(std::int64_t id) {
  return sqlite_studies::load_study(db_, studies_, id);
}

std::vector<StudySummary> SqliteStore::Connection::studies(int limit,
                                                           std::optional<std::int64_t> before) {
  return sqlite_studies::load_studies(db_, studies_, limit, before);
}

std::optional<std::vector<study::RunOutcome>> SqliteStore::Connection::study_outcomes(
    std::int64_t id) {
  Statement s = db_.prepare("SELECT 1 FROM studies WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return sqlite_studies::load_outcomes(db_, id);  // one statement: one moment
}

CancelResult SqliteStore::Connection::cancel_study(std::int64_t id) {
  Transaction tx(db_);
  auto s = sqlite_studies::load_study(db_, studies_, id);
  if (!s) return CancelResult::not_found;
  const Status before = study_status(*s);
  if (s->cancelled && is_terminal(before)) return CancelResult::already_cancelled;
  if (is_terminal(before)) return CancelResult::finished;
  sqlite_studies::mark_cancelled(db_, id);
  for (const StudyJobState& j : s->jobs)
    if (!is_terminal(j.status)) cancel_in_transaction(j.job_id);
  tx.commit();
  return CancelResult::cancelled;
}

DeleteResult SqliteStore::Connection::delete_study(std::int64_t id) {
  Transaction tx(db_);
  auto s = sqlite_studies::load_study(db_, studies_, id);
  if (!s) return DeleteResult::not_found;
  if (sqlite_studies::any_running(db_, id)) return DeleteResult::running;
  sqlite_studies::delete_study_row(db_, id);
  tx.commit();
  for (const StudyJobState& j : s->jobs) configs_.forget(j.job_id);
  studies_.forget(id);
  return DeleteResult::deleted;
}

// ---------------------------------------------------------------------------------------------
// The scheduler's side

int SqliteStore::Connection::requeue_interrupted() {
  Transaction tx(db_);
  db_.prepare("UPDATE runs SET status = 'queued' WHERE status = 'running'").run();
  const int n = db_.changes();
  tx.commit();
  return n;
}

std::optional<WorkUnit> SqliteStore::Connection::claim() {
  Transaction tx(db_);
  Statement next = db_.prepare(
      "SELECT r.job_id, r.run, j.config, j.status "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.status = 'queued' AND j.status IN ('queued', 'running') "
      "ORDER BY r.job_id, r.run LIMIT 1");
  if (!next.step()) return std::nullopt;
  WorkUnit unit;
  unit.job_id = next.int64(0);
  unit.config = configs_.get(unit.job_id, next.text(2));
  // The one place that decides how a job's runs are worked on.
  const bool lockstep = unit.config->stop_when_solved == StopWhenSolved::job;
  const Status job_status = status_column(next, 3);
  if (lockstep) {
    Statement all =
        db_.prepare("SELECT run FROM runs WHERE job_id = ? AND status = 'queued' ORDER BY run");
    all.bind(1, unit.job_id);
    while (all.step()) unit.runs.push_back(int(all.int64(0)));
  } else {
    unit.runs.push_back(int(next.int64(1)));
  }
  for (int run : unit.runs) {
    db_.prepare("UPDATE runs SET status = 'running', started_at = coalesce(started_at, " ALA_NOW
                ") WHERE job_id = ? AND run = ?")
        .bind(1, unit.job_id)
        .bind(2, run)
        .run();
    Statement g = db_.prepare("SELECT generation FROM runs WHERE job_id = ? AND run = ?");
    g.bind(1, unit.job_id).bind(2, run).step();
    add_event(unit.job_id, run_status_event(unit.job_id, run, Status::running, int(g.int64(0))));
  }
  if (job_status == Status::queued) {
    db_.prepare("UPDATE jobs SET status = 'running', started_at = " ALA_NOW " WHERE id = ?")
        .bind(1, unit.job_id)
        .run();
    add_event(unit.job_id, job_status_event(unit.job_id, Status::running));
  }
  tx.commit();
  return unit;
}

std::optional<Checkpoint> SqliteStore::Connection::checkpoint(std::int64_t job, int run) {
  Statement s =
      db_.prepare("SELECT generation, data FROM checkpoints WHERE job_id = ? AND run = ?");
  s.bind(1, job).bind(2, run);
  if (!s.step()) return std::nullopt;
  return Checkpoint{int(s.int64(0)), s.blob(1)};
}

void SqliteStore::Connection::rewind(std::int64_t job, int run, int generation,
                                     const BestGenome& best) {
  Transaction tx(db_);
  db_.prepare("DELETE FROM stats WHERE job_id = ? AND run = ? AND generation > ?")
      .bind(1, job)
      .bind(2, run)
      .bind(3, generation)
      .run();
  db_.prepare("DELETE FROM events WHERE job_id = ? AND run = ? AND generation > ? "
              "AND kind = 'generation'")
      .bind(1, job)
      .bind(2, run)
      .bind(3, generation)
      .run();
  Statement update = db_.prepare(
      "UPDATE runs SET generation = ?1, solved = 0, best_fitness = ?2, best_generation = ?3, "
      "best_genes = ?4, last_mean = (SELECT mean FROM stats WHERE job_id = ?5 AND run = ?6 AND "
      "generation = ?1) WHERE job_id = ?5 AND run = ?6");
  update.bind(1, generation);
  if (best.fitness != kUnknownFitness && !best.genes.empty()) {
    update.bind(2, best.fitness).bind(3, best.generation).bind_blob(4, genes_to_blob(best.genes));
  } else {
    update.bind_null(2).bind_null(3).bind_null(4);
  }
  update.bind(5, job).bind(6, run).run();
  tx.commit();
}

bool SqliteStore::Connection::record(std::int64_t job, std::span<const RunProgress> progress) {
  Transaction tx(db_);
  Statement insert = db_.prepare(
      "INSERT INTO stats (job_id, run, generation, best, mean, min, median, std, solved, "
      "agent_steps, elapsed_ms, test_mean, test_survived) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  bool released_terminal = false;
  for (const RunProgress& p : progress) {
    for (const GenerationStats& g : p.stats) {
      insert.bind(1, job).bind(2, p.run).bind(3, g.generation).bind(4, g.best).bind(5, g.mean);
      insert.bind(6, g.min).bind(7, g.median).bind(8, g.std).bind(9, g.solved);
      insert.bind(10, std::int64_t(g.agent_steps)).bind(11, g.elapsed_ms);
      if (g.test_mean) insert.bind(12, *g.test_mean).bind(13, *g.test_survived);
      else insert.bind_null(12).bind_null(13);
      insert.run();
      add_event(job, generation_event(g));
    }
    if (!p.stats.empty())
      db_.prepare("UPDATE runs SET generation = ?, last_mean = ? WHERE job_id = ? AND run = ?")
          .bind(1, p.stats.back().generation)
          .bind(2, p.stats.back().mean)
          .bind(3, job)
          .bind(4, p.run)
          .run();
    if (p.best)
      db_.prepare("UPDATE runs SET best_fitness = ?, best_generation = ?, best_genes = ? "
                  "WHERE job_id = ? AND run = ?")
          .bind(1, p.best->fitness)
          .bind(2, p.best->generation)
          .bind_blob(3, genes_to_blob(p.best->genes))
          .bind(4, job)
          .bind(5, p.run)
          .run();
    db_.prepare("UPDATE runs SET solved = ? WHERE job_id = ? AND run = ?")
        .bind(1, int(p.solved))
        .bind(2, job)
        .bind(3, p.run)
        .run();
    if (p.checkpoint)
      db_.prepare("INSERT OR REPLACE INTO checkpoints (job_id, run, generation, data) "
                  "SELECT job_id, run, generation, ? FROM runs WHERE job_id = ? AND run = ?")
          .bind_blob(1, *p.checkpoint)
          .bind(2, job)
          .bind(3, p.run)
          .run();
    if (p.release_as) {
      Status release = *p.release_as;
      if (release == Status::queued) {
        // A job cancelled while its run was being let go keeps no queued runs.
        Statement js = db_.prepare("SELECT status FROM jobs WHERE id = ?");
        js.bind(1, job).step();
        if (status_column(js, 0) == Status::cancelled) release = Status::cancelled;
      }
      set_run_status(job, p.run, release);
      Statement g = db_.prepare("SELECT generation FROM runs WHERE job_id = ? AND run = ?");
      g.bind(1, job).bind(2, p.run).step();
      add_event(job, run_status_event(job, p.run, release, int(g.int64(0))));
      released_terminal = released_terminal || is_terminal(release);
    }
  }
  const bool finished = released_terminal && finish_job_if_done(job);
  tx.commit();
  return finished;
}

void SqliteStore::Connection::fail(std::int64_t job, std::span<const int> runs,
                                   const std::string& message) {
  Transaction tx(db_);
  for (int run : runs) {
    set_run_status(job, run, Status::failed);
    add_event(job, run_failed_event(job, run, message));
  }
  db_.prepare("UPDATE jobs SET error = coalesce(error, ?) WHERE id = ?")
      .bind(1, message)
      .bind(2, job)
      .run();
  finish_job_if_done(job);
  tx.commit();
}

// ---------------------------------------------------------------------------------------------
// Helpers; each runs inside the caller's transaction.

void SqliteStore::Connection::add_event(std::int64_t job, const JobEvent& e) {
  // A generation event's payload is the stats row written beside it: not stored twice.
  Statement s = db_.prepare(
      "INSERT INTO events (job_id, kind, run, generation, data) VALUES (?, ?, ?, ?, ?)");
  s.bind(1, job)
      .bind(2, std::string_view(to_string(e.kind)))
      .bind(3, e.run)
      .bind(4, e.generation);
  if (e.kind == EventKind::generation)
    s.bind_null(5);
  else
    s.bind(5, std::string_view(e.data));
  s.run();
}

void SqliteStore::Connection::set_run_status(std::int64_t job, int run, Status s) {
  db_.prepare("UPDATE runs SET status = ?1, finished_at = CASE WHEN ?2 THEN " ALA_NOW
              " ELSE NULL END WHERE job_id = ?3 AND run = ?4")
      .bind(1, std::string_view(to_string(s)))
      .bind(2, int(is_terminal(s)))
      .bind(3, job)
      .bind(4, run)
      .run();
  // A finished run is never resumed: its checkpoint is dead weight.
  if (is_terminal(s))
    db_.prepare("DELETE FROM checkpoints WHERE job_id = ? AND run = ?").bind(1, job).bind(2, run).run();
}

bool SqliteStore::Connection::finish_job_if_done(std::int64_t job) {
  Statement s = db_.prepare(
      "SELECT j.status, j.finished_at IS NOT NULL, "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status IN ('queued', 'running')), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'cancelled'), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'failed'), "
      "(SELECT max(best_fitness) FROM runs r WHERE r.job_id = j.id), j.config "
      "FROM jobs j WHERE j.id = ?");
  s.bind(1, job);
  if (!s.step() || s.int64(1) != 0 || s.int64(2) != 0) return false;
  Status final = Status::completed;
  if (status_column(s, 0) == Status::cancelled || s.int64(3) > 0)
    final = Status::cancelled;
  else if (s.int64(4) > 0)
    final = Status::failed;
  const std::optional<std::int64_t> best = s.opt_int64(5);
  const std::string config_text = s.text(6);
  db_.prepare("UPDATE jobs SET status = ?, finished_at = " ALA_NOW " WHERE id = ?")
      .bind(1, std::string_view(to_string(final)))
      .bind(2, job)
      .run();
  add_event(job, job_status_event(job, final));
  // The stored best is a score (a sum of ages over a genome's lives): shown as a mean age.
  std::optional<double> best_age;
  if (best) best_age = double(*best) / fitness_scale(*configs_.get(job, config_text));
  add_event(job, end_event(job, final, best_age));
  return true;
}

// ---------------------------------------------------------------------------------------------

class SqliteStore::Lease {
 public:
  Lease(SqliteStore& store, std::unique_ptr<Connection> c, std::uint64_t generation)
      : store_(store), c_(std::move(c)), generation_(generation) {}
  ~Lease() { store_.put_back(std::move(c_), generation_); }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Connection* operator->() { return c_.get(); }

 private:
  SqliteStore& store_;
  std::unique_ptr<Connection> c_;
  std::uint64_t generation_;
};

SqliteStore::SqliteStore(std::string path, StorageHealth* health)
    : path_(std::move(path)), health_(health) {
  put_back(std::make_unique<Connection>(path_, configs_, studies_), 0);  // opens the file once
}

SqliteStore::~SqliteStore() = default;

SqliteStore::Lease SqliteStore::lease() {
  std::uint64_t generation;
  {
    std::lock_guard lock(mutex_);
    generation = generation_;
    if (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      return Lease(*this, std::move(c), generation);
    }
  }
  return Lease(*this, std::make_unique<Connection>(path_, configs_, studies_), generation);
}

void SqliteStore::put_back(std::unique_ptr<Connection> c, std::uint64_t generation) {
  if (!c) return;
  std::lock_guard lock(mutex_);
  if (generation == generation_) idle_.push_back(std::move(c));
}

void SqliteStore::renew() {
  std::vector<std::unique_ptr<Connection>> old;
  {
    std::lock_guard lock(mutex_);
    ++generation_;
    old.swap(idle_);
  }
  old.clear();
  // After a full disk: the write-ahead log grew until it filled the disk (it is checkpointed
  // only at 1000 pages); copy it into the database and truncate it now, or the next writes fill
  // the space just freed again.
  try {
    Database db(path_, Database::Mode::read_write);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (const std::exception& e) {
    spdlog::warn("cannot checkpoint the write-ahead log: {}", e.what());
  }
}

template <class F>
auto SqliteStore::guarded(F&& call) {
  try {
    return call(lease());
  } catch (const DatabaseError& e) {
    if (!is_storage_failure(e.code())) throw;
    if (health_) {
      health_->note_failure(e.code(), e.what());
      throw StorageUnavailable(health_->problem().value_or(e.what()));
    }
    throw StorageUnavailable(e.what());
  }
}

SubmitResult SqliteStore::submit(JobConfigPtr config,
                                 const std::optional<std::string>& idempotency_key) {
  return guarded([&](Lease c) { return c->submit(config, idempotency_key); });
}
std::optional<JobSummary> SqliteStore::job(std::int64_t id) {
  return guarded([&](Lease c) { return c->job(id); });
}
std::vector<JobSummary> SqliteStore::jobs(std::optional<Status> status, int limit,
                                          std::optional<std::int64_t> before) {
  return guarded([&](Lease c) { return c->jobs(status, limit, before); });
}
std::optional<std::vector<GenerationStats>> SqliteStore::stats(std::int64_t job,
                                                               std::optional<int> run,
                                                               std::optional<int> after,
                                                               int limit) {
  return guarded([&](Lease c) { return c->stats(job, run, after, limit); });
}
std::optional<StoredGenome> SqliteStore::best(std::int64_t job, std::optional<int> run) {
  return guarded([&](Lease c) { return c->best(job, run); });
}
CancelResult SqliteStore::cancel(std::int64_t job) {
  return guarded([&](Lease c) { return c->cancel(job); });
}
DeleteResult SqliteStore::remove(std::int64_t job) {
  return guarded([&](Lease c) { return c->remove(job); });
}
bool SqliteStore::job_exists(std::int64_t job) {
  return guarded([&](Lease c) { return c->job_exists(job); });
}
void SqliteStore::keep_response(const std::string& idempotency_key, const std::string& body) {
  guarded([&](Lease c) { c->keep_response(idempotency_key, body); });
}
std::vector<JobEvent> SqliteStore::events(std::int64_t job, std::int64_t after_id, int limit) {
  return guarded([&](Lease c) { return c->events(job, after_id, limit); });
}
StoreCounts SqliteStore::counts() {
  return guarded([&](Lease c) { return c->counts(); });
}
std::int64_t SqliteStore::max_value_bytes() {
  return guarded([&](Lease c) { return c->max_value_bytes(); });
}
int SqliteStore::requeue_interrupted() {
  return guarded([&](Lease c) { return c->requeue_interrupted(); });
}
std::optional<WorkUnit> SqliteStore::claim() {
  return guarded([&](Lease c) { return c->claim(); });
}
StudySubmitResult SqliteStore::submit_study(StudyPtr study,
                                            const std::optional<std::string>& idempotency_key) {
  return guarded([&](Lease c) { return c->submit_study(study, idempotency_key); });
}
std::optional<StudySummary> SqliteStore::study(std::int64_t id) {
  return guarded([&](Lease c) { return c->study(id); });
}
std::vector<StudySummary> SqliteStore::studies(int limit, std::optional<std::int64_t> before) {
  return guarded([&](Lease c) { return c->studies(limit, before); });
}
std::optional<std::vector<study::RunOutcome>> SqliteStore::study_outcomes(std::int64_t id) {
  return guarded([&](Lease c) { return c->study_outcomes(id); });
}
CancelResult SqliteStore::cancel_study(std::int64_t id) {
  return guarded([&](Lease c) { return c->cancel_study(id); });
}
DeleteResult SqliteStore::delete_study(std::int64_t id) {
  return guarded([&](Lease c) { return c->delete_study(id); });
}
std::optional<Checkpoint> SqliteStore::checkpoint(const WorkUnit& unit, int run) {
  return guarded([&](Lease c) { return c->checkpoint(unit.job_id, run); });
}
void SqliteStore::rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) {
  guarded([&](Lease c) { c->rewind(unit.job_id, run, generation, best); });
}
bool SqliteStore::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  return guarded([&](Lease c) { return c->record(unit.job_id, progress); });
}
void SqliteStore::fail(const WorkUnit& unit, const std::string& message) {
  guarded([&](Lease c) { c->fail(unit.job_id, unit.runs, message); });
}

}  // namespace ala::daemon

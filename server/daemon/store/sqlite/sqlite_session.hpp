// SqliteStore::Session (store/sqlite/ only): one SQLite connection and the store's SQL, in files
// named after what they hold, as the PostgreSQL store's are:
//   sqlite_session.cpp      the connection, and the steps every write shares (events, a run's
//                           status, a job's end);
//   sqlite_jobs.cpp         submitting, reading, listing, cancelling and deleting jobs;
//   sqlite_idempotency.cpp  idempotency keys and the responses they replay;
//   sqlite_queue.cpp        claims, and the requeueing of runs a dead process left running;
//   sqlite_progress.cpp     a unit's writes: record, rewind, fail;
//   sqlite_stats_events.cpp statistics and the event log, written and read;
//   sqlite_genomes.cpp      best genomes and checkpoints, written and read;
//   sqlite_studies.cpp      studies (their SQL steps in study_store.cpp).
// What follows from what (statuses, events, how a score is shown) is job_lifecycle's.
// Every write is one transaction. Not thread-safe: SqliteStore lends a session to one call at a
// time. Configurations come from (and go to) the store's shared caches.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"

namespace ala::daemon {

class SqliteStore::Session {
 public:
  Session(const std::string& path, ConfigCache& configs, StudyCache& studies);

  // Jobs (sqlite_jobs.cpp)
  SubmitResult submit(const JobConfigPtr& config, const std::optional<std::string>& key);
  std::optional<JobSummary> job(std::int64_t id);
  std::vector<JobSummary> jobs(const JobFilter& filter, int limit,
                               std::optional<std::int64_t> before);
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  ExtendResult extend(std::int64_t job, const JobConfigPtr& config);
  bool job_exists(std::int64_t job);
  StoreCounts counts();
  std::int64_t max_value_bytes() { return db_.max_value_bytes(); }
  // Idempotency (sqlite_idempotency.cpp)
  void keep_response(const std::string& idempotency_key, const std::string& body);
  // Statistics and events (sqlite_stats_events.cpp)
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit);
  // Genomes and checkpoints (sqlite_genomes.cpp)
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  // Studies (sqlite_studies.cpp)
  StudySubmitResult submit_study(const StudyPtr& study, const std::optional<std::string>& key);
  std::optional<StudySummary> study(std::int64_t id);
  std::vector<StudySummary> studies(const StudyFilter& filter, int limit,
                                    std::optional<std::int64_t> before);
  std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id);
  CancelResult cancel_study(std::int64_t id);
  DeleteResult delete_study(std::int64_t id);
  // The queue (sqlite_queue.cpp)
  int requeue_interrupted();
  std::optional<WorkUnit> claim();
  // A unit's writes (sqlite_progress.cpp)
  void rewind(std::int64_t job, int run, int generation, const BestGenome& best);
  bool record(std::int64_t job, std::span<const RunProgress> progress);
  void fail(std::int64_t job, std::span<const int> runs, const std::string& message);

 private:
  // --- Steps inside the caller's transaction ---
  // sqlite_jobs.cpp
  // Inserts the job, its seeded runs and its `queued` event; returns its id.
  std::int64_t insert_job(const JobConfig& config, const std::string& canonical);
  JobSummary load_job(Statement& row);
  std::vector<RunSummary> load_runs(std::int64_t job);
  CancelResult cancel_in_transaction(std::int64_t job);
  std::optional<Status> job_status(std::int64_t job);
  // sqlite_idempotency.cpp
  // Forgets expired keys; then the job `key` was first used for (and the response kept for it),
  // or nothing. Throws IdempotencyConflict if it was used with another configuration.
  struct KeyedJob {
    std::int64_t id = 0;
    std::optional<std::string> response;
  };
  std::optional<KeyedJob> job_for_key(const std::string& key, const std::string& canonical);
  void insert_key(const std::string& key, const std::string& canonical, std::int64_t job);
  // sqlite_stats_events.cpp
  void insert_stats(std::int64_t job, int run, std::span<const GenerationStats> stats);
  void delete_stats_after(std::int64_t job, int run, int generation);
  // sqlite_genomes.cpp
  void write_best(std::int64_t job, int run, const BestGenome& best);
  void write_checkpoint(std::int64_t job, int run, std::span<const std::uint8_t> data);
  // sqlite_session.cpp
  void add_event(std::int64_t job, const JobEvent& e);
  void add_events(std::int64_t job, std::span<const JobEvent> events);
  void set_run_status(std::int64_t job, int run, Status s);
  int run_generation(std::int64_t job, int run);
  bool finish_job_if_done(std::int64_t job);

  Database db_;
  ConfigCache& configs_;
  StudyCache& studies_;
};

}  // namespace ala::daemon

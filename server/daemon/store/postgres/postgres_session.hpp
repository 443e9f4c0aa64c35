// PostgresStore::Session (store/postgres/ only): one connection to the server and the store's
// SQL, in files named after what they hold:
//   postgres_session.cpp      the connection's settings, and the steps every write shares
//                             (events, run status, a job's end, the locks, in their order);
//   postgres_jobs.cpp         submitting, reading, listing, cancelling and deleting jobs;
//   postgres_idempotency.cpp  idempotency keys and the responses they replay;
//   postgres_queue.cpp        claims, leases and the fencing of a unit's writes;
//   postgres_progress.cpp     a unit's writes: record, rewind, fail;
//   postgres_stats_events.cpp statistics and the event log, written and read;
//   postgres_genomes.cpp      best genomes and checkpoints, written and read;
//   postgres_study_store.cpp  studies.
// Lock order, the same in every transaction so that none waits for another in a cycle: a
// study's row (studies only), then per job in id order the job's run rows (in run order), the
// job's advisory lock, the job's row.
// Not thread-safe: a session is used by one call at a time (PostgresStore lends them out).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pqxx/pqxx>

#include "daemon/store/postgres/postgres_store.hpp"

namespace ala::daemon {

class PostgresStore::Session {
 public:
  Session(const PostgresNode& node, ConfigCache& configs, StudyCache& studies);

  // Jobs (postgres_jobs.cpp)
  SubmitResult submit(const JobConfigPtr& config, const std::optional<std::string>& key);
  std::optional<JobSummary> job(std::int64_t id);
  std::vector<JobSummary> jobs(const JobFilter& filter, int limit,
                               std::optional<std::int64_t> before);
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  ExtendResult extend(std::int64_t job, const JobConfigPtr& config);
  bool job_exists(std::int64_t job);
  StoreCounts counts();
  // Idempotency (postgres_idempotency.cpp)
  void keep_response(const std::string& idempotency_key, const std::string& body);
  // Statistics and events (postgres_stats_events.cpp)
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit);
  // Genomes and checkpoints (postgres_genomes.cpp)
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  // Studies (postgres_study_store.cpp)
  StudySubmitResult submit_study(const StudyPtr& study, const std::optional<std::string>& key);
  std::optional<StudySummary> study(std::int64_t id);
  std::vector<StudySummary> studies(const StudyFilter& filter, int limit,
                                    std::optional<std::int64_t> before);
  std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id);
  CancelResult cancel_study(std::int64_t id);
  DeleteResult delete_study(std::int64_t id);
  // The queue (postgres_queue.cpp)
  int requeue_interrupted();
  std::optional<WorkUnit> claim();
  int renew_leases(std::span<const HeldRun> held);
  // A unit's writes (postgres_progress.cpp)
  void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best);
  bool record(const WorkUnit& unit, std::span<const RunProgress> progress);
  void fail(const WorkUnit& unit, const std::string& message);

  bool usable() { return conn_.is_open(); }

 private:
  // --- Steps inside the caller's transaction ---
  // postgres_jobs.cpp
  // Inserts the job (job `study_job` of study `study_id`, when set), its runs and its `queued`
  // event; returns its id.
  std::int64_t insert_job(pqxx::transaction_base& tx, const JobConfig& config,
                          const std::string& canonical, std::optional<std::int64_t> study_id,
                          std::optional<int> study_job);
  JobSummary load_job(pqxx::transaction_base& tx, std::int64_t id);
  std::vector<RunSummary> load_runs(pqxx::transaction_base& tx, std::int64_t job);
  // cancel()'s work, taking the job's locks in order; the caller commits.
  CancelResult cancel_in_transaction(pqxx::transaction_base& tx, std::int64_t job);
  // postgres_idempotency.cpp
  // Forgets expired keys; then the job `key` was first used for (and the response kept for it),
  // or nothing. Throws IdempotencyConflict if it was used with another configuration.
  struct KeyedJob {
    std::int64_t id = 0;
    std::optional<std::string> response;
  };
  std::optional<KeyedJob> job_for_key(pqxx::transaction_base& tx, const std::string& key,
                                      const std::string& canonical);
  void insert_key(pqxx::transaction_base& tx, const std::string& key, const std::string& canonical,
                  std::int64_t job);
  // postgres_study_store.cpp
  JobStudyRef job_study_ref(pqxx::transaction_base& tx, std::int64_t study_id, int index);
  StudySummary load_study_row(pqxx::transaction_base& tx, const pqxx::row& row);
  // postgres_queue.cpp
  // Takes the unit's run rows' locks (in run order) and extends their lease; throws LeaseLost
  // if the unit's attempt no longer holds one of them.
  void fence(pqxx::transaction_base& tx, const WorkUnit& unit, const std::vector<int>& runs);
  // postgres_stats_events.cpp
  // Stores consecutive generations of one run and their events, in generation order.
  void insert_stats(pqxx::transaction_base& tx, std::int64_t job, int run,
                    std::span<const GenerationStats> stats);
  // Forgets the run's statistics and generation events after `generation`.
  void delete_stats_after(pqxx::transaction_base& tx, std::int64_t job, int run, int generation);
  // postgres_genomes.cpp
  void write_checkpoint(pqxx::transaction_base& tx, std::int64_t job, int run,
                        std::span<const std::uint8_t> data);
  // postgres_session.cpp
  void add_event(pqxx::transaction_base& tx, std::int64_t job, const JobEvent& e);
  void set_run_status(pqxx::transaction_base& tx, std::int64_t job, int run, Status s);
  bool finish_job_if_done(pqxx::transaction_base& tx, std::int64_t job);

  const PostgresNode& node_;
  ConfigCache& configs_;
  StudyCache& studies_;
  pqxx::connection conn_;
};

namespace pg {
// The job's advisory lock: held by every transaction that adds events to the job.
void lock_job_events(pqxx::transaction_base& tx, std::int64_t job);
// Row locks on all of a job's runs, in run order: the first lock of cancel and delete.
void lock_all_runs(pqxx::transaction_base& tx, std::int64_t job);
}  // namespace pg

}  // namespace ala::daemon

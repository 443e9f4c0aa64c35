// SqliteStore is the JobStore on one SQLite file: the embedded default. Every write is one
// BEGIN IMMEDIATE transaction. One process owns the file (serve_command's lock file), so a claim
// stays its worker's until released and needs no lease. A generation's statistics are stored
// once, as a stats row; its event in the log is a row pointing at them, its payload rebuilt on
// reading (model/job_event.hpp).
// store/sqlite/ is the only place that includes SQLite or holds SQL.
// Thread-safe: each call borrows one of the store's connections (SQLite's WAL lets them read
// while one writes; writers queue on a process-wide mutex, see database.hpp).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "daemon/store/config_cache.hpp"
#include "daemon/store/job_store.hpp"
#include "daemon/store/sqlite/storage_health.hpp"
#include "daemon/store/study_cache.hpp"

namespace ala::daemon {

class SqliteStore final : public JobStore {
 public:
  // REQUIRES: prepare_database(path) succeeded. A failure of the storage itself (read-only,
  // gone, full: is_storage_failure()) is thrown as StorageUnavailable, and told to `health`
  // when given.
  explicit SqliteStore(std::string path, StorageHealth* health = nullptr);
  ~SqliteStore() override;
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  SubmitResult submit(JobConfigPtr config,
                      const std::optional<std::string>& idempotency_key) override;
  void keep_response(const std::string& idempotency_key, const std::string& body) override;
  std::optional<JobSummary> job(std::int64_t id) override;
  std::vector<JobSummary> jobs(const JobFilter& filter, int limit,
                               std::optional<std::int64_t> before) override;
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit) override;
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run) override;
  CancelResult cancel(std::int64_t job) override;
  DeleteResult remove(std::int64_t job) override;
  ExtendResult extend(std::int64_t job, JobConfigPtr config) override;
  bool job_exists(std::int64_t job) override;
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit) override;
  StoreCounts counts() override;
  std::int64_t max_value_bytes() override;

  StudySubmitResult submit_study(StudyPtr study,
                                 const std::optional<std::string>& idempotency_key) override;
  std::optional<StudySummary> study(std::int64_t id) override;
  std::vector<StudySummary> studies(const StudyFilter& filter, int limit,
                                    std::optional<std::int64_t> before) override;
  std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id) override;
  CancelResult cancel_study(std::int64_t id) override;
  DeleteResult delete_study(std::int64_t id) override;

  int requeue_interrupted() override;
  std::optional<WorkUnit> claim() override;
  std::optional<Checkpoint> checkpoint(const WorkUnit& unit, int run) override;
  void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) override;
  bool record(const WorkUnit& unit, std::span<const RunProgress> progress) override;
  void fail(const WorkUnit& unit, const std::string& message) override;

  // Sessions opened so far are closed rather than lent again: after the file was read-only
  // SQLite had opened them read-only, and they would stay so.
  void renew();

 private:
  class Session;  // one SQLite connection and the store's SQL (sqlite_session.hpp)
  class Lease;    // a session borrowed for one call

  Lease lease();
  void put_back(std::unique_ptr<Session> c, std::uint64_t generation);
  template <class F>
  auto guarded(F&& call);

  const std::string path_;
  StorageHealth* const health_;
  ConfigCache configs_;
  StudyCache studies_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Session>> idle_;  // guarded by mutex_
  std::uint64_t generation_ = 0;                // guarded by mutex_: of renew()
};

}  // namespace ala::daemon

// PostgresStore is the JobStore in PostgreSQL (schema: migrations/postgres/), for any number of
// alad nodes sharing one database (docs/scaling.md). It keeps the SQLite store's concepts and
// answers (the API cannot tell them apart) and adds what sharing needs:
//  - claim() takes the oldest job's next run with FOR UPDATE SKIP LOCKED, so nodes never wait
//    for each other's claims, and puts it under this node's lease (runs.lease_owner,
//    lease_expires_at), which LeaseKeeper renews while the node lives. A run whose lease
//    expired (its node died, stalled or lost the database) is claimable again.
//  - Every claim increments the run's attempt: the fencing token. The unit carries it, and every
//    write of the unit (statistics, best genome, checkpoint, status) first checks, under the
//    run's row lock, that the run is still `running` under that attempt; otherwise it throws
//    LeaseLost and writes nothing, so a node that lost its lease never overwrites the work of
//    the node that took over.
//  - Every transaction that adds events to a job holds the job's advisory lock until it commits,
//    so a job's event ids are committed in order (a stream never misses one), and the schema's
//    triggers NOTIFY the other nodes (PostgresNotifications).
//  - Studies (their jobs ordinary jobs, tagged) are stored as in the SQLite store; a study's jobs
//    are worked on by every node, and its cancel reaches every node through its jobs' cancels.
// Lock order, the same everywhere so that transactions never deadlock: a study's row (its
// cancel and delete only), then per job the job's run rows (in run order), the job's advisory
// lock, the job's row. The SQL is in files named after what they hold (postgres_session.hpp).
//  - While the server cannot be reached, outage() says why (readiness), claim() finds no work
//    rather than failing, and the outage and its end are logged once each.
// Thread-safe: each call borrows one of the store's connections.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "daemon/store/config_cache.hpp"
#include "daemon/store/job_store.hpp"
#include "daemon/store/study_cache.hpp"

namespace ala::daemon {

// What every connection of one node shares.
struct PostgresNode {
  std::string url;
  std::string id;  // the lease owner's name: host, process and a random part
  std::chrono::milliseconds lease{30000};
  // Wait for the server's disk flush on every commit (synchronous_commit on).
  bool durable_commits = false;
};

// A run a worker of this node holds, under the attempt it claimed it with.
struct HeldRun {
  std::int64_t job_id = 0;
  int run = 0;
  int attempt = 0;
};

// A fresh node id, unique across hosts and restarts.
std::string make_node_id();

class PostgresStore final : public JobStore {
 public:
  // REQUIRES: prepare_postgres(node.url) succeeded. Connects once, so that a wrong URL fails
  // here.
  explicit PostgresStore(PostgresNode node);
  ~PostgresStore() override;
  PostgresStore(const PostgresStore&) = delete;
  PostgresStore& operator=(const PostgresStore&) = delete;

  SubmitResult submit(JobConfigPtr config,
                      const std::optional<std::string>& idempotency_key) override;
  std::optional<JobSummary> job(std::int64_t id) override;
  std::vector<JobSummary> jobs(const JobFilter& filter, int limit,
                               std::optional<std::int64_t> before) override;
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit) override;
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run) override;
  CancelResult cancel(std::int64_t job) override;
  DeleteResult remove(std::int64_t job) override;
  ExtendResult extend(std::int64_t job, JobConfigPtr config) override;
  void keep_response(const std::string& idempotency_key, const std::string& body) override;
  bool job_exists(std::int64_t job) override;
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit) override;
  StoreCounts counts() override;
  // PostgreSQL's bytea holds at most 1 GiB.
  std::int64_t max_value_bytes() override { return std::int64_t{1} << 30; }

  StudySubmitResult submit_study(StudyPtr study,
                                 const std::optional<std::string>& idempotency_key) override;
  std::optional<StudySummary> study(std::int64_t id) override;
  std::vector<StudySummary> studies(const StudyFilter& filter, int limit,
                                    std::optional<std::int64_t> before) override;
  std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id) override;
  CancelResult cancel_study(std::int64_t id) override;
  DeleteResult delete_study(std::int64_t id) override;

  // Runs whose lease expired go back to the queue (never a live node's). Returns how many.
  int requeue_interrupted() override;
  // The oldest job's next queued run, or a run whose lease expired; the unit carries its
  // attempt.
  std::optional<WorkUnit> claim() override;
  std::optional<Checkpoint> checkpoint(const WorkUnit& unit, int run) override;
  // The writes of a unit throw LeaseLost, writing nothing, once its attempt is no longer current.
  void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) override;
  bool record(const WorkUnit& unit, std::span<const RunProgress> progress) override;
  void fail(const WorkUnit& unit, const std::string& message) override;

  // Extends the lease of every run a worker of this node holds now: a unit from its claim until
  // its runs are released or one of its calls fails (the worker then drops the unit, and its
  // runs must pass to whichever node claims them once the lease expires). Returns how many.
  int renew_leases();
  const PostgresNode& node() const { return node_; }

  std::optional<std::string> outage() const override;

 private:
  class Session;   // one connection and the store's SQL (postgres_session.hpp)
  class Borrowed;  // a session borrowed for one call

  Borrowed borrow();
  void put_back(std::unique_ptr<Session> s);
  // Runs `call` on a borrowed session; a lost connection becomes StoreUnavailable, and the
  // session is dropped.
  template <class Call>
  auto with_session(Call call);

  // A unit's runs are held from claim() until released (record, fail) or until a call of the
  // unit throws: the scheduler drops a unit on any error of its store.
  void hold(const WorkUnit& unit);
  void let_go(const WorkUnit& unit, std::span<const int> runs);
  template <class Call>
  auto unit_call(const WorkUnit& unit, Call call);
  // The server's availability, logged once a change: down at a StoreUnavailable, up again at
  // the next call that succeeds.
  void note_down(const std::string& reason);
  void note_up();

  const PostgresNode node_;
  ConfigCache configs_;
  StudyCache studies_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Session>> idle_;  // guarded by mutex_
  // (job, run) -> the attempt this node's worker holds it under.
  std::map<std::pair<std::int64_t, int>, int> held_;  // guarded by mutex_
  std::optional<std::string> outage_;                 // guarded by mutex_
  std::atomic<bool> down_{false};                     // outage_ is set
};

}  // namespace ala::daemon

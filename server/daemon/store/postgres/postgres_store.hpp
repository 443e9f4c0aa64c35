// PostgresStore is the daemon's state in PostgreSQL (schema: migrations/postgres/), for any
// number of alad nodes sharing one database. It keeps the SQLite store's concepts and answers
// (the API cannot tell them apart) and adds what sharing needs:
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
// Lock order, the same everywhere so that transactions never deadlock: the job's run rows (in
// run order), then the job's advisory lock, then the job's row.
// Not thread-safe: one PostgresStore (one connection) per thread; PostgresStorePool lends them.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/store.hpp"

namespace pqxx {
class transaction_base;
}  // namespace pqxx

namespace ala::daemon {

// The unit's runs were claimed again by another node (its lease had expired): the unit must
// stop without writing anything more.
class LeaseLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What every connection of one node shares.
struct PostgresNode {
  std::string url;
  std::string id;  // the lease owner's name: host, process and a random part
  std::chrono::milliseconds lease{30000};
  // Wait for the server's disk flush on every commit (synchronous_commit on).
  bool durable_commits = false;
};

// A fresh node id, unique across hosts and restarts.
std::string make_node_id();

class PostgresStore {
 public:
  // REQUIRES: prepare_postgres(node.url) succeeded.
  explicit PostgresStore(const PostgresNode& node);
  ~PostgresStore();
  PostgresStore(const PostgresStore&) = delete;
  PostgresStore& operator=(const PostgresStore&) = delete;

  // --- The API's side (as Store) ---
  SubmitResult submit(const JobConfig& config, const std::optional<std::string>& idempotency_key);
  std::optional<JobSummary> job(std::int64_t id);
  std::vector<JobSummary> jobs(std::optional<Status> status, int limit,
                               std::optional<std::int64_t> before);
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  bool job_exists(std::int64_t job);
  std::vector<Event> events(std::int64_t job, std::int64_t after_id, int limit);
  StoreCounts counts();

  // --- The scheduler's side ---
  // Runs whose lease expired go back to the queue (never a live node's). Returns how many.
  int requeue_interrupted();
  // As Store::claim, plus the runs whose lease expired; the unit carries its attempt.
  std::optional<WorkUnit> claim();
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  // As Store's, fenced by the unit's attempt: throw LeaseLost if it is no longer current.
  void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best);
  bool record(const WorkUnit& unit, std::span<const RunProgress> progress);
  void fail(const WorkUnit& unit, std::span<const int> runs, const std::string& message);

  // Extends the lease of every run this node holds. Returns how many.
  int renew_leases();

 private:
  JobSummary load_job(pqxx::transaction_base& tx, std::int64_t id);
  std::vector<RunSummary> load_runs(pqxx::transaction_base& tx, std::int64_t job);
  void fence(pqxx::transaction_base& tx, const WorkUnit& unit, const std::vector<int>& runs);
  void add_event(pqxx::transaction_base& tx, std::int64_t job, const char* kind,
                 std::optional<int> run, std::optional<int> generation,
                 const std::optional<std::string>& data);  // nullopt: a generation's
  void set_run_status(pqxx::transaction_base& tx, std::int64_t job, int run, Status s);
  bool finish_job_if_done(pqxx::transaction_base& tx, std::int64_t job);

  struct Connection;  // pqxx::connection, kept out of this header

  const PostgresNode node_;
  std::unique_ptr<Connection> conn_;
};

// Lends PostgresStores to threads, as StorePool does. Thread-safe.
class PostgresStorePool {
 public:
  explicit PostgresStorePool(PostgresNode node) : node_(std::move(node)) {}

  class Lease {
   public:
    Lease(PostgresStorePool& pool, std::unique_ptr<PostgresStore> s)
        : pool_(pool), store_(std::move(s)) {}
    ~Lease() { pool_.put_back(std::move(store_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    PostgresStore* operator->() { return store_.get(); }
    PostgresStore& operator*() { return *store_; }

   private:
    PostgresStorePool& pool_;
    std::unique_ptr<PostgresStore> store_;
  };

  Lease lease();
  const PostgresNode& node() const { return node_; }

 private:
  void put_back(std::unique_ptr<PostgresStore> s);

  const PostgresNode node_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<PostgresStore>> idle_;  // guarded by mutex_
};

}  // namespace ala::daemon

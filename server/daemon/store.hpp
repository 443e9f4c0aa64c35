// Store is the daemon's persistent state in SQLite: jobs and their runs, every generation's
// statistics, each run's best genome and latest checkpoint, the event log the SSE stream
// replays, and idempotency keys. Every write is one BEGIN IMMEDIATE transaction, so the database
// is always at a consistent point, whenever the process dies.
// The store knows the core's types and JSON, not HTTP. It is the only place with SQL.
// Not thread-safe: one Store (one connection) per thread; StorePool lends them out.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/config.hpp"
#include "ala/generation_stats.hpp"
#include "ala/run.hpp"
#include "daemon/database.hpp"

namespace ala::daemon {

// The life cycle of jobs and of runs alike.
enum class Status { queued, running, completed, cancelled, failed };
const char* to_string(Status s);
std::optional<Status> status_from_string(std::string_view s);
inline bool is_terminal(Status s) {
  return s == Status::completed || s == Status::cancelled || s == Status::failed;
}

struct RunSummary {
  int run = 0;
  std::uint64_t seed = 0;
  Status status = Status::queued;
  int generation = 0;  // generations stored
  std::optional<int> best;
  std::optional<double> mean;  // of the last stored generation
  bool solved = false;
  std::optional<std::string> started_at;   // first claimed
  std::optional<std::string> finished_at;  // completed, cancelled or failed
  // Wall time from started_at to finished_at (or to now, while it runs), in milliseconds. It
  // includes any time the daemon was down.
  std::optional<double> wall_ms;
};

struct JobSummary {
  std::int64_t id = 0;
  std::string name;
  Status status = Status::queued;
  std::string config_json;  // canonical, every default filled in
  std::string created_at;
  std::optional<std::string> started_at;
  std::optional<std::string> finished_at;
  std::optional<std::string> error;
  std::optional<std::int64_t> queue_position;  // 1 = next to be worked on; only while queued
  std::vector<RunSummary> runs;
  std::optional<int> best;      // the job's best fitness so far
  std::optional<int> best_run;  // the run that holds it (ties to the lower run)
};

struct StoredGenome {
  std::string config_json;  // the job's configuration (for the network and the world)
  std::vector<double> genes;
  int fitness = 0;
  int run = 0;
  int generation = 0;
};

struct Event {
  std::int64_t id = 0;
  std::string kind;  // generation, status, end
  std::string data;  // JSON
};

struct SubmitResult {
  JobSummary job;
  bool created = false;  // false: an earlier request with the same idempotency key
};

// An idempotency key reused with a different configuration.
class IdempotencyConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CancelResult { not_found, cancelled, already_cancelled, finished };
enum class DeleteResult { not_found, running, deleted };

struct StoreCounts {
  std::vector<std::pair<Status, std::int64_t>> jobs_by_status;
  std::int64_t runs_running = 0;
  std::int64_t runs_queued = 0;
};

// What a worker claimed: one run, or every run of a lockstep ("job") job.
struct WorkUnit {
  std::int64_t job_id = 0;
  std::string config_json;
  std::vector<int> runs;
  // The fencing token of a shared store (PostgreSQL): which claim of the runs this unit is.
  int attempt = 0;
};

struct Checkpoint {
  int generation = 0;
  std::vector<std::uint8_t> data;
};

// What one flush writes for one run. The statistics are consecutive generations following the
// ones stored; `checkpoint`, when set, is the run's state after the last of them.
struct RunProgress {
  int run = 0;
  std::vector<GenerationStats> stats;
  std::optional<BestGenome> best;  // when it improved
  std::optional<std::vector<std::uint8_t>> checkpoint;
  bool solved = false;
  // Set when the worker lets go of the run: completed, cancelled, failed, or queued again
  // (shutdown; a restart resumes it from the checkpoint).
  std::optional<Status> release_as;
};

class Store {
 public:
  // REQUIRES: prepare_database(path) succeeded.
  explicit Store(const std::string& path);

  // --- The API's side ---
  // Throws IdempotencyConflict.
  SubmitResult submit(const JobConfig& config, const std::optional<std::string>& idempotency_key);
  std::optional<JobSummary> job(std::int64_t id);
  // Newest first; ids below `before` when given.
  std::vector<JobSummary> jobs(std::optional<Status> status, int limit,
                               std::optional<std::int64_t> before);
  // std::nullopt when the job does not exist. (run, generation) order.
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  // The job's best genome (ties to the lower run), or run `run`'s.
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  // Queued runs are cancelled at once; running ones are the scheduler's to stop.
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  bool job_exists(std::int64_t job);
  std::vector<Event> events(std::int64_t job, std::int64_t after_id, int limit);
  StoreCounts counts();

  // --- The scheduler's side ---
  // Runs left `running` by a process that died go back to the queue. Returns how many.
  int requeue_interrupted();
  // Claims the oldest job's next queued run (or all its runs for a lockstep job).
  std::optional<WorkUnit> claim();
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  // Forgets everything stored after generation `generation` of the run (statistics, their
  // events) and sets its best genome to `best`: the run resumes from that point.
  void rewind(std::int64_t job, int run, int generation, const BestGenome& best);
  // Writes the progress of the runs of one job in one transaction; finishes the job when its last
  // run is released as terminal. Returns true if the job finished.
  bool record(std::int64_t job, std::span<const RunProgress> progress);
  // Releases runs as failed and records why.
  void fail(std::int64_t job, std::span<const int> runs, const std::string& message);

 private:
  JobSummary load_job(Statement& row);
  std::vector<RunSummary> load_runs(std::int64_t job);
  void add_event(std::int64_t job, std::string_view kind, std::optional<int> run,
                 std::optional<int> generation, const std::string& data);
  void set_run_status(std::int64_t job, int run, Status s);
  bool finish_job_if_done(std::int64_t job);

  Database db_;
};

// Lends Stores to threads: a store is taken for the length of a request and put back after.
// Thread-safe.
class StorePool {
 public:
  explicit StorePool(std::string path) : path_(std::move(path)) {}

  class Lease {
   public:
    Lease(StorePool& pool, std::unique_ptr<Store> s) : pool_(pool), store_(std::move(s)) {}
    ~Lease() { pool_.put_back(std::move(store_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Store* operator->() { return store_.get(); }
    Store& operator*() { return *store_; }

   private:
    StorePool& pool_;
    std::unique_ptr<Store> store_;
  };

  Lease lease();
  const std::string& path() const { return path_; }

 private:
  void put_back(std::unique_ptr<Store> s);

  std::string path_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Store>> idle_;  // guarded by mutex_
};

}  // namespace ala::daemon

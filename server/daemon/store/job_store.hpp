// JobStore is the daemon's persistent state behind one interface: jobs and their runs, every
// generation's statistics, each run's best genome and latest checkpoint, the event log the SSE
// stream replays, and idempotency keys. It speaks typed values: a job's configuration is parsed
// and validated once, when the job is submitted, and handed out as a shared immutable JobConfig
// (a configuration never changes). JSON lives only in an implementation's own columns.
//
// The store layer (store/) may use the core and model/; it knows nothing of HTTP or of the
// scheduler. Implementations sit beside this header: sqlite/ (the embedded default); a
// PostgreSQL one (several nodes on one database) plugs in behind the same calls.
//
// Work is handed out as claims: claim() gives a WorkUnit, and every write of its progress
// (checkpoint(), rewind(), record(), fail()) names that unit, so a store that shares its queue
// between processes can check that the claim is still the caller's before writing.
// Every write is atomic: the store is always at a consistent point, whenever the process dies.
// Implementations are thread-safe: the API and every worker call one JobStore at once.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ala/config.hpp"
#include "ala/generation_stats.hpp"
#include "ala/run.hpp"
#include "daemon/model/job_event.hpp"
#include "daemon/model/status.hpp"

namespace ala::daemon {

using JobConfigPtr = std::shared_ptr<const JobConfig>;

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
  JobConfigPtr config;  // every default filled in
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
  JobConfigPtr config;  // the job's configuration (for the network and the world)
  std::vector<double> genes;
  int fitness = 0;
  int run = 0;
  int generation = 0;
};

struct SubmitResult {
  JobSummary job;
  bool created = false;  // false: an earlier request with the same idempotency key
  // When not created: the body the first request was answered with (keep_response), if kept.
  std::optional<std::string> original_response;
};

// How long an idempotency key is remembered; an expired key is free to make a new job.
inline constexpr int kIdempotencyKeyTtlSeconds = 24 * 60 * 60;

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

// What a worker claimed: one run of a stop_when_solved "run" job, or every run of a "job" job
// (whose runs advance in lockstep). The store decides which, from the configuration.
struct WorkUnit {
  std::int64_t job_id = 0;
  JobConfigPtr config;
  std::vector<int> runs;  // ascending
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

class JobStore {
 public:
  virtual ~JobStore() = default;

  // --- The API's side ---
  // `config` came from parse_job_config. Throws IdempotencyConflict.
  virtual SubmitResult submit(JobConfigPtr config,
                              const std::optional<std::string>& idempotency_key) = 0;
  // The body a new job's creation was answered with, replayed for its idempotency key.
  virtual void keep_response(const std::string& idempotency_key, const std::string& body) = 0;
  virtual std::optional<JobSummary> job(std::int64_t id) = 0;
  // Newest first; ids below `before` when given.
  virtual std::vector<JobSummary> jobs(std::optional<Status> status, int limit,
                                       std::optional<std::int64_t> before) = 0;
  // std::nullopt when the job does not exist. (run, generation) order.
  virtual std::optional<std::vector<GenerationStats>> stats(std::int64_t job,
                                                            std::optional<int> run,
                                                            std::optional<int> after,
                                                            int limit) = 0;
  // The job's best genome (ties to the lower run), or run `run`'s.
  virtual std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run) = 0;
  // Queued runs are cancelled at once; running ones are the scheduler's to stop.
  virtual CancelResult cancel(std::int64_t job) = 0;
  virtual DeleteResult remove(std::int64_t job) = 0;
  virtual bool job_exists(std::int64_t job) = 0;
  // The job's events with ids above `after_id`, in id order.
  virtual std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit) = 0;
  virtual StoreCounts counts() = 0;

  // --- The scheduler's side ---
  // Runs left `running` by a process that died go back to the queue. Returns how many.
  virtual int requeue_interrupted() = 0;
  // Claims the oldest job's next queued run (or all its runs for a lockstep job).
  virtual std::optional<WorkUnit> claim() = 0;
  virtual std::optional<Checkpoint> checkpoint(const WorkUnit& unit, int run) = 0;
  // Forgets everything stored after generation `generation` of the run (statistics, their
  // events) and sets its best genome to `best`: the run resumes from that point.
  virtual void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) = 0;
  // Writes the progress of the unit's runs atomically; finishes the job when its last run is
  // released as terminal. Returns true if the job finished.
  virtual bool record(const WorkUnit& unit, std::span<const RunProgress> progress) = 0;
  // Releases the unit's runs as failed and records why.
  virtual void fail(const WorkUnit& unit, const std::string& message) = 0;
};

}  // namespace ala::daemon

// JobStore is the daemon's persistent state behind one interface: jobs and their runs, every
// generation's statistics, each run's best genome and latest checkpoint, the event log the SSE
// stream replays, and idempotency keys. It speaks typed values: a job's configuration is parsed
// and validated once, when the job is submitted, and handed out as a shared immutable JobConfig
// (a configuration never changes). JSON lives only in an implementation's own columns.
//
// The store layer (store/) may use the core and model/; it knows nothing of HTTP or of the
// scheduler. Implementations sit beside this header: sqlite/ (the embedded default) and
// postgres/ (several nodes on one database), behind the same calls.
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

#include "ala/config/config.hpp"
#include "ala/run/generation_stats.hpp"
#include "ala/run/run.hpp"
#include "daemon/model/job_event.hpp"
#include "daemon/model/status.hpp"
#include "daemon/store/study_records.hpp"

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
  std::optional<int> best;           // the job's best fitness so far
  std::optional<int> best_run;       // the run that holds it (ties to the lower run)
  std::optional<JobStudyRef> study;  // set for a job a study made (study_records.hpp)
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

// The storage itself failed (its file read-only or gone, the disk full), not the request:
// nothing was written, and the same call may succeed later.
class StorageUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which jobs a list holds: every condition given must hold.
struct JobFilter {
  std::optional<Status> status;
  std::optional<std::string> tag;   // among the configuration's tags
  std::optional<std::string> name;  // the whole name
  std::optional<std::int64_t> study;
  JobFilter() = default;
  JobFilter(std::nullopt_t) {}
  JobFilter(Status s) : status(s) {}
  JobFilter(std::optional<Status> s) : status(s) {}
};

enum class CancelResult { not_found, cancelled, already_cancelled, finished };
enum class DeleteResult { not_found, running, deleted };
// not_finished: queued or running; failed: a failed job is not extended; solved: no run stopped
// at its limit (each was solved, or its job stopped when one was).
enum class ExtendResult { not_found, not_finished, failed, solved, extended };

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
  // Which claim of these runs this is: the fencing token of a store shared between processes
  // (PostgreSQL), checked by every write of the unit. Always 0 in the SQLite store.
  int attempt = 0;
};

// A store shared between processes refused a write of the unit: its runs were claimed again by
// another process (the unit's lease had expired). Nothing was written; the unit must stop.
class LeaseLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A store on a server (PostgreSQL) lost its connection, or the server went away, during a call:
// nothing of it was written. A unit that meets it stops; its runs come back to the queue once
// their lease expires.
class StoreUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
  // Newest first, those `filter` admits; ids below `before` when given.
  virtual std::vector<JobSummary> jobs(const JobFilter& filter, int limit,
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
  // A finished job (completed or cancelled) goes on under `config`, which differs from the one it
  // has only in a higher ga.max_generations (the caller made it so): the stored configuration
  // becomes `config`, the runs that stopped at their limit or were cancelled are queued again
  // (to resume from their checkpoints), and so is the job. job_lifecycle decides which.
  virtual ExtendResult extend(std::int64_t job, JobConfigPtr config) = 0;
  virtual bool job_exists(std::int64_t job) = 0;
  // The job's events with ids above `after_id`, in id order.
  virtual std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit) = 0;
  virtual StoreCounts counts() = 0;
  // The largest value one row can hold (a run's checkpoint among them), for admission.
  virtual std::int64_t max_value_bytes() = 0;

  // --- Studies (study_records.hpp) ---
  // The study row, then its jobs (with their runs and events) in the study's job order, all in
  // one transaction. `study` came from study::parse_study. Throws IdempotencyConflict.
  virtual StudySubmitResult submit_study(StudyPtr study,
                                         const std::optional<std::string>& idempotency_key) = 0;
  virtual std::optional<StudySummary> study(std::int64_t id) = 0;
  // Newest first; ids below `before` when given.
  virtual std::vector<StudySummary> studies(const StudyFilter& filter, int limit,
                                            std::optional<std::int64_t> before) = 0;
  // One outcome per completed run of the study's jobs (job and run order), from the runs' stored
  // figures; std::nullopt when the study does not exist.
  virtual std::optional<std::vector<study::RunOutcome>> study_outcomes(std::int64_t id) = 0;
  // Marks the study cancelled and cancels its unfinished jobs (as cancel() does), atomically.
  virtual CancelResult cancel_study(std::int64_t id) = 0;
  // Deletes the study and its jobs; `running` (nothing deleted) while one of its runs runs.
  virtual DeleteResult delete_study(std::int64_t id) = 0;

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

  // A store on a server: why it cannot be reached now (the last call failed with
  // StoreUnavailable and none has succeeded since), or nothing. /readyz answers 503 with it.
  virtual std::optional<std::string> outage() const { return std::nullopt; }
};

}  // namespace ala::daemon

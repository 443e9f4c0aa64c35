// Scheduler is the daemon's worker pool. Each worker claims work from the store (oldest job
// first), drives it as the core's Job on a one-thread pool and writes what it computes back:
//  - stop_when_solved "run": the unit is one run, a job of that one run;
//  - stop_when_solved "job": the unit is the whole job, whose runs advance in lockstep (the only
//    way its result is deterministic), also on one worker.
// Both go through one work loop; its JobObserver collects the statistics and answers
// stop_requested() when the job is cancelled or the daemon stops.
// Statistics are written in batches (one transaction at most every flush interval); every few
// generations (see SchedulerOptions) the batch also carries the run's checkpoint. On resume a run
// restarts from its checkpoint and the store forgets whatever was written after it, so the
// regenerated generations are stored exactly once.
// The jobs/ layer (this folder: the scheduler, the event hub and stream, metrics) does the work
// and tells the world about it. It may use store/ (through the JobStore interface only), model/
// and the core; it knows nothing of HTTP.
// Thread-safe: the API calls wake() and cancel() from its own threads.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "daemon/jobs/event_hub.hpp"
#include "daemon/jobs/metrics.hpp"
#include "daemon/store/job_store.hpp"
#include "daemon/store/sqlite/storage_health.hpp"

namespace ala::daemon {

struct SchedulerOptions {
  int workers = 1;
  // A run checkpoints when both hold: `checkpoint_every` generations and `checkpoint_interval`
  // of time have passed since its last checkpoint. (A checkpoint of a 500-genome population is
  // about 2 MB; written every few milliseconds it would cost more than the evolution.)
  int checkpoint_every = 5;  // generations
  std::chrono::milliseconds checkpoint_interval{2000};
  std::chrono::milliseconds flush_interval{250};
  std::chrono::milliseconds idle_poll{2000};  // how often an idle worker looks at the queue
  // When set, workers claim nothing while it reports a problem, and a unit holds its results
  // (computing no further) until the database can be written again; stopped meanwhile, its
  // runs stay `running` and the next start resumes them from their last checkpoint.
  StorageHealth* health = nullptr;
};

class Scheduler {
 public:
  // REQUIRES: options.workers >= 0 (0: nothing runs, for tests of the API alone),
  // options.checkpoint_every >= 1.
  Scheduler(JobStore& store, EventHub& hub, Metrics& metrics, SchedulerOptions options);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  void start();
  // There may be new work.
  void wake();
  // Asks the units of `job` to stop after their current generation and waits until they have
  // let go of their runs, or `timeout` passed. Returns true if none is left. The request is
  // forgotten once none is left (here, or when the last unit ends after a timeout), so that runs
  // an extension of the job queues again later (POST .../extend) are not stopped by it.
  bool cancel(std::int64_t job, std::chrono::milliseconds timeout);
  // Stops claiming; running units checkpoint and give their runs back to the queue. Joins the
  // workers. Idempotent.
  void stop();

  int runs_active() const { return runs_active_.load(); }

 private:
  enum class Interruption { cancelled, stopping };
  class UnitObserver;

  void worker_loop(int worker);
  // Works on the unit until its runs finish or it is interrupted; records a failure. Returns
  // true if the unit's last write finished the job.
  bool execute(const WorkUnit& unit);
  bool drive(const WorkUnit& unit);
  // Why the unit must stop now, if it must.
  std::optional<Interruption> interrupted(std::int64_t job);
  // Returns true if the write finished the job.
  bool flush(const WorkUnit& unit, std::vector<RunProgress>& progress);

  JobStore& store_;
  EventHub& hub_;
  Metrics& metrics_;
  const SchedulerOptions options_;

  std::vector<std::thread> workers_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> runs_active_{0};

  std::mutex mutex_;
  std::condition_variable work_available_;   // wake() and stop()
  std::condition_variable unit_done_;        // a unit let go of its runs
  std::uint64_t wakes_ = 0;                  // guarded by mutex_
  std::multiset<std::int64_t> active_jobs_;  // guarded by mutex_: one entry per running unit
  // Guarded by mutex_: workers inside store_.claim(). A run claimed there is `running` in the
  // store before its unit is in active_jobs_, so cancel() waits for claims in flight too.
  int claims_in_flight_ = 0;
  // Guarded by mutex_: jobs asked to stop, while a unit of theirs may still run.
  std::set<std::int64_t> cancelled_;
};

}  // namespace ala::daemon

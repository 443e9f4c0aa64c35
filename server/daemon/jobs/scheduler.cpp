#include "daemon/jobs/scheduler.hpp"

#include <algorithm>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "ala/run/job.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala::daemon {
namespace {

double steady_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// A unit's results could not be written before the daemon stopped.
struct StorageLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Remembers the best genome last written for a run, to write it again only when it changes.
struct BestTracker {
  int fitness = kUnknownFitness;
  int generation = 0;
  explicit BestTracker(const Run& run)
      : fitness(run.best().fitness), generation(run.best().generation) {}
  void note(const Run& run, RunProgress& progress) {
    const BestGenome& b = run.best();
    if (b.fitness == fitness && b.generation == generation) return;
    fitness = b.fitness;
    generation = b.generation;
    if (b.fitness != kUnknownFitness) progress.best = b;
  }
};

// Decides when a unit writes its next checkpoint.
class CheckpointPolicy {
 public:
  CheckpointPolicy(const SchedulerOptions& o, int generation)
      : every_(o.checkpoint_every),
        interval_(o.checkpoint_interval),
        last_generation_(generation),
        last_time_(std::chrono::steady_clock::now()) {}
  bool due(int generation) {
    const auto now = std::chrono::steady_clock::now();
    if (generation - last_generation_ < every_ || now - last_time_ < interval_) return false;
    last_generation_ = generation;
    last_time_ = now;
    return true;
  }

 private:
  int every_;
  std::chrono::steady_clock::duration interval_;
  int last_generation_;
  std::chrono::steady_clock::time_point last_time_;
};

void clear(RunProgress& p) {
  p.stats.clear();
  p.best.reset();
  p.checkpoint.reset();
  p.release_as.reset();
}

// The unit's runs, resumed from their checkpoints if every run has one of the same generation
// (a lockstep job's runs are written together), otherwise fresh from the first generation.
std::vector<Run> start_or_resume(JobStore& store, const WorkUnit& unit) {
  std::vector<Checkpoint> saved;
  for (int r : unit.runs) {
    auto c = store.checkpoint(unit, r);
    if (!c || (!saved.empty() && c->generation != saved.front().generation)) {
      saved.clear();
      break;
    }
    saved.push_back(std::move(*c));
  }
  std::vector<Run> runs;
  runs.reserve(unit.runs.size());
  for (std::size_t k = 0; k < unit.runs.size(); ++k) {
    if (saved.empty())
      runs.emplace_back(unit.config, unit.runs[k]);
    else
      runs.push_back(Run::restore(unit.config, unit.runs[k], saved[k].data));
  }
  if (!saved.empty()) {
    if (runs.size() == 1)
      spdlog::info("job {}: run {} resumes after generation {}", unit.job_id, unit.runs.front(),
                   saved.front().generation);
    else
      spdlog::info("job {}: resumes after generation {}", unit.job_id, saved.front().generation);
  }
  return runs;
}

}  // namespace

// Collects each generation's statistics into the run's pending progress and answers
// stop_requested() for the scheduler. When the daemon is stopping it checkpoints the runs before
// saying yes: a stopped run is finished, and a checkpoint taken after the stop would resume as one.
class Scheduler::UnitObserver : public JobObserver {
 public:
  UnitObserver(Scheduler& scheduler, const WorkUnit& unit, const Job& job,
               std::vector<RunProgress>& progress)
      : scheduler_(scheduler), unit_(unit), job_(job), progress_(progress) {}

  void on_generation(const GenerationStats& s) override {
    scheduler_.metrics_.count_generation(s.agent_steps);
    progress_for(s.run).stats.push_back(s);
  }

  bool stop_requested() override {
    why_ = scheduler_.interrupted(unit_.job_id);
    if (!why_) return false;
    for (const Run& run : job_.runs()) {
      RunProgress& p = progress_for(run.index());
      p.solved = run.solved();
      if (*why_ == Interruption::stopping) {
        p.checkpoint = run.checkpoint();
        p.release_as = Status::queued;
      } else {
        p.release_as = Status::cancelled;
      }
    }
    return true;
  }

  // Set once stop_requested() said yes.
  const std::optional<Interruption>& interruption() const { return why_; }

  RunProgress& progress_for(int run) {
    const auto at = std::find(unit_.runs.begin(), unit_.runs.end(), run);
    return progress_[std::size_t(at - unit_.runs.begin())];
  }

 private:
  Scheduler& scheduler_;
  const WorkUnit& unit_;
  const Job& job_;
  std::vector<RunProgress>& progress_;
  std::optional<Interruption> why_;
};

Scheduler::Scheduler(JobStore& store, EventHub& hub, Metrics& metrics, SchedulerOptions options)
    : store_(store), hub_(hub), metrics_(metrics), options_(options) {}

Scheduler::~Scheduler() { stop(); }

void Scheduler::start() {
  for (int w = 0; w < options_.workers; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

void Scheduler::wake() {
  {
    std::lock_guard lock(mutex_);
    ++wakes_;
  }
  work_available_.notify_all();
}

bool Scheduler::cancel(std::int64_t job, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  cancelled_.insert(job);
  const bool stopped = unit_done_.wait_for(
      lock, timeout, [&] { return claims_in_flight_ == 0 && active_jobs_.count(job) == 0; });
  // Nothing of the job runs here and the store has cancelled the rest: the request has done its
  // work. Kept, it would stop the runs of a later extension as soon as they were claimed.
  if (stopped) cancelled_.erase(job);
  return stopped;
}

void Scheduler::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_available_.notify_all();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
  workers_.clear();
}

std::optional<Scheduler::Interruption> Scheduler::interrupted(std::int64_t job) {
  if (stopping_.load()) return Interruption::stopping;
  std::lock_guard lock(mutex_);
  if (cancelled_.count(job)) return Interruption::cancelled;
  return std::nullopt;
}

void Scheduler::worker_loop(int worker) {
  while (!stopping_.load()) {
    std::optional<WorkUnit> unit;
    std::uint64_t wakes_seen;
    {
      std::lock_guard lock(mutex_);
      wakes_seen = wakes_;
      ++claims_in_flight_;
    }
    try {
      if (!options_.health || !options_.health->problem()) unit = store_.claim();
    } catch (const StorageUnavailable&) {
      // Logged once by StorageHealth; claimed again once the database can be written.
    } catch (const std::exception& e) {
      spdlog::error("worker {}: cannot claim work: {}", worker, e.what());
    }
    {
      // The claimed unit counts as active before the claim stops counting: a cancel waiting
      // meanwhile always sees one of the two.
      std::lock_guard lock(mutex_);
      if (unit) active_jobs_.insert(unit->job_id);
      --claims_in_flight_;
    }
    unit_done_.notify_all();
    if (!unit) {
      std::unique_lock lock(mutex_);
      work_available_.wait_for(lock, options_.idle_poll,
                               [&] { return stopping_.load() || wakes_ != wakes_seen; });
      continue;
    }
    hub_.publish();
    runs_active_ += int(unit->runs.size());
    if (unit->runs.size() == 1)
      spdlog::info("job {}: worker {} took run {}", unit->job_id, worker, unit->runs.front());
    else
      spdlog::info("job {}: worker {} took runs {} to {} (lockstep)", unit->job_id, worker,
                   unit->runs.front(), unit->runs.back());
    const bool finished = execute(*unit);
    runs_active_ -= int(unit->runs.size());
    {
      std::lock_guard lock(mutex_);
      active_jobs_.erase(active_jobs_.find(unit->job_id));
      // The last unit of a job asked to stop has stopped (its cancel may have stopped waiting).
      // Not while a claim is in flight: it may have taken a run of this job before the store
      // cancelled it, and that unit must still see the request.
      if (active_jobs_.count(unit->job_id) == 0 && claims_in_flight_ == 0)
        cancelled_.erase(unit->job_id);
    }
    unit_done_.notify_all();
    // Logged once the runs are no longer counted as active (a client that sees the job finished
    // sees this worker idle too).
    if (finished) {
      try {
        auto summary = store_.job(unit->job_id);
        spdlog::info("job {}: {}", unit->job_id, summary ? to_string(summary->status) : "gone");
      } catch (const std::exception& e) {
        spdlog::info("job {}: finished ({})", unit->job_id, e.what());
      }
    }
  }
}

bool Scheduler::execute(const WorkUnit& unit) {
  for (;;) {
    try {
      return drive(unit);
    } catch (const LeaseLost& e) {
      // A shared store: this node's lease ran out (it stalled, or lost the database) and another
      // node took the runs over. Nothing of this unit was written; the runs are theirs now.
      spdlog::warn("job {}: {}; another node took the runs over", unit.job_id, e.what());
      return false;
    } catch (const StoreUnavailable& e) {
      // A shared store went away mid-unit: not the job's fault. Its runs go back to the queue
      // when their lease expires, and resume from their last checkpoint.
      spdlog::warn("job {}: the store is unavailable ({}); the runs resume after their lease",
                   unit.job_id, e.what());
      return false;
    } catch (const StorageLost& e) {
      // The storage failed, not the job: nothing is recorded, and its runs, still `running` in
      // the database, resume from their last checkpoint at the next start.
      spdlog::warn("job {}: {}; its runs resume from their last checkpoint at the next start",
                   unit.job_id, e.what());
      return false;
    } catch (const StorageUnavailable& e) {
      // Reading the checkpoint or rewinding failed: once the database is back, the unit starts
      // again from its last checkpoint, as after a crash (which is how it was made safe to).
      if (options_.health && options_.health->wait_writable([this] { return stopping_.load(); }))
        continue;
      spdlog::warn(
          "job {}: stopped: {}; its runs resume from their last checkpoint at the "
          "next start",
          unit.job_id, e.what());
      return false;
    } catch (const std::exception& e) {
      spdlog::error("job {}: failed: {}", unit.job_id, e.what());
      try {
        store_.fail(unit, e.what());
        hub_.publish();
      } catch (const std::exception& e2) {
        // The runs stay `running` in the database; the next start puts them back in the queue.
        spdlog::error("job {}: cannot record the failure: {}", unit.job_id, e2.what());
      }
      return false;
    }
  }
}

bool Scheduler::flush(const WorkUnit& unit, std::vector<RunProgress>& progress) {
  bool finished = false;
  for (;;) {
    // record() is atomic: after a failure nothing of it is stored, and the same progress can
    // be written again once the database is back. The unit computes nothing meanwhile.
    if (options_.health && !options_.health->wait_writable([this] { return stopping_.load(); }))
      throw StorageLost("the database could not be written before the daemon stopped");
    try {
      finished = store_.record(unit, progress);
      break;
    } catch (const StorageUnavailable&) {
      if (!options_.health) throw;
    }
  }
  for (RunProgress& p : progress) clear(p);
  hub_.publish();
  return finished;
}

// The one work loop, for a single run and a lockstep job alike: one generation of every run per
// step, a flush of what was computed at most every flush interval (and after the first
// generation, so that a new job shows progress at once), a checkpoint when the policy says so.
bool Scheduler::drive(const WorkUnit& unit) {
  if (unit.config->stop_when_solved == StopWhenSolved::job &&
      int(unit.runs.size()) != unit.config->runs)
    throw std::runtime_error("a lockstep job must be claimed whole");
  Job job(unit.config, start_or_resume(store_, unit));

  std::vector<RunProgress> progress(unit.runs.size());
  std::vector<BestTracker> best;
  for (std::size_t k = 0; k < unit.runs.size(); ++k) {
    const Run& run = job.runs()[k];
    store_.rewind(unit, run.index(), run.generation(), run.best());
    progress[k].run = run.index();
    best.emplace_back(run);
  }

  ThreadPool pool(1);
  UnitObserver observer(*this, unit, job, progress);
  CheckpointPolicy checkpoints(options_, job.runs().front().generation());
  const Clock clock = steady_ms;
  auto last_flush = std::chrono::steady_clock::now();
  bool first = true;
  for (;;) {
    const auto step_start = std::chrono::steady_clock::now();
    const bool more = job.step(pool, observer, clock);
    if (observer.interruption())  // nothing was stepped; the observer set the releases
      return flush(unit, progress);
    metrics_.observe_generation_seconds(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
    int generation = 0;
    for (std::size_t k = 0; k < unit.runs.size(); ++k) {
      const Run& run = job.runs()[k];
      best[k].note(run, progress[k]);
      progress[k].solved = run.solved();
      generation = std::max(generation, run.generation());
    }
    if (!more) {
      // A run that stopped at its limit leaves the checkpoint a job extension resumes from.
      for (std::size_t k = 0; k < unit.runs.size(); ++k) {
        progress[k].release_as = Status::completed;
        if (job.runs()[k].at_limit()) progress[k].checkpoint = job.runs()[k].continuation();
      }
      return flush(unit, progress);
    }
    const bool checkpoint_due = checkpoints.due(generation);
    if (checkpoint_due)
      for (std::size_t k = 0; k < unit.runs.size(); ++k)
        progress[k].checkpoint = job.runs()[k].checkpoint();
    const auto now = std::chrono::steady_clock::now();
    if (checkpoint_due || first || now - last_flush >= options_.flush_interval) {
      flush(unit, progress);
      last_flush = now;
      first = false;
    }
  }
}

}  // namespace ala::daemon

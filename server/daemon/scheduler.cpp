#include "daemon/scheduler.hpp"

#include <optional>

#include <spdlog/spdlog.h>

#include "ala/input_error.hpp"
#include "ala/job.hpp"
#include "ala/run.hpp"
#include "ala/thread_pool.hpp"

namespace ala::daemon {
namespace {

double steady_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

std::shared_ptr<const JobConfig> load_config(const WorkUnit& unit) {
  return std::make_shared<const JobConfig>(
      parse_job_config(nlohmann::json::parse(unit.config_json)));
}

// Remembers the best genome last written for a run, to write it again only when it changes.
struct BestTracker {
  int fitness = kUnknownFitness;
  int generation = 0;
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
      : every_(o.checkpoint_every), interval_(o.checkpoint_interval), last_generation_(generation),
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

// A unit's results could not be written before the daemon stopped.
struct StorageLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void clear(RunProgress& p) {
  p.stats.clear();
  p.best.reset();
  p.checkpoint.reset();
  p.release_as.reset();
}

}  // namespace

Scheduler::Scheduler(std::string db_path, EventHub& hub, Metrics& metrics,
                     SchedulerOptions options)
    : db_path_(std::move(db_path)), hub_(hub), metrics_(metrics), options_(options) {}

Scheduler::~Scheduler() { stop(); }

void Scheduler::start() {
  for (int w = 0; w < options_.workers; ++w) workers_.emplace_back([this, w] { work_loop(w); });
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
  return unit_done_.wait_for(lock, timeout, [&] { return active_jobs_.count(job) == 0; });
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

std::optional<Scheduler::Outcome> Scheduler::interrupted(std::int64_t job) {
  if (stopping_.load()) return Outcome::stopping;
  std::lock_guard lock(mutex_);
  if (cancelled_.count(job)) return Outcome::cancelled;
  return std::nullopt;
}

void Scheduler::work_loop(int worker) {
  std::optional<Store> store;
  while (!stopping_.load()) {
    std::optional<WorkUnit> unit;
    std::uint64_t wakes_seen;
    {
      std::lock_guard lock(mutex_);
      wakes_seen = wakes_;
    }
    try {
      if (!options_.health || !options_.health->problem()) {
        if (!store) store.emplace(db_path_);
        unit = store->claim();
      }
    } catch (const DatabaseError& e) {
      if (!options_.health || !options_.health->note_failure(e.code(), e.what()))
        spdlog::error("worker {}: cannot claim work: {}", worker, e.what());
      store.reset();  // a connection opened while the file was read-only stays read-only
    } catch (const std::exception& e) {
      spdlog::error("worker {}: cannot claim work: {}", worker, e.what());
    }
    if (!unit) {
      std::unique_lock lock(mutex_);
      work_available_.wait_for(lock, options_.idle_poll,
                               [&] { return stopping_.load() || wakes_ != wakes_seen; });
      continue;
    }
    hub_.publish();
    {
      std::lock_guard lock(mutex_);
      active_jobs_.insert(unit->job_id);
    }
    runs_active_ += int(unit->runs.size());
    if (unit->runs.size() == 1)
      spdlog::info("job {}: worker {} took run {}", unit->job_id, worker, unit->runs.front());
    else
      spdlog::info("job {}: worker {} took runs {} to {} (lockstep)", unit->job_id, worker,
                   unit->runs.front(), unit->runs.back());
    execute(*store, *unit);
    runs_active_ -= int(unit->runs.size());
    {
      std::lock_guard lock(mutex_);
      active_jobs_.erase(active_jobs_.find(unit->job_id));
    }
    unit_done_.notify_all();
  }
}

void Scheduler::execute(Store& store, const WorkUnit& unit) {
  try {
    if (unit.runs.size() == 1 && load_config(unit)->stop_when_solved == StopWhenSolved::run)
      execute_run(store, unit);
    else
      execute_lockstep(store, unit);
  } catch (const StorageLost& e) {
    // Not the job's fault: nothing is recorded, and the runs resume at the next start.
    spdlog::warn("job {}: {}; its runs resume from their last checkpoint at the next start",
                 unit.job_id, e.what());
  } catch (const DatabaseError& e) {
    if (options_.health && options_.health->note_failure(e.code(), e.what())) {
      // The storage failed, not the job: leave its runs to resume at the next start.
      spdlog::warn("job {}: stopped: {}; its runs resume from their last checkpoint at the "
                   "next start", unit.job_id, e.what());
      return;
    }
    spdlog::error("job {}: failed: {}", unit.job_id, e.what());
    try {
      store.fail(unit.job_id, unit.runs, e.what());
      hub_.publish();
    } catch (const std::exception& e2) {
      spdlog::error("job {}: cannot record the failure: {}", unit.job_id, e2.what());
    }
  } catch (const std::exception& e) {
    spdlog::error("job {}: failed: {}", unit.job_id, e.what());
    try {
      store.fail(unit.job_id, unit.runs, e.what());
      hub_.publish();
    } catch (const std::exception& e2) {
      // The runs stay `running` in the database; the next start puts them back in the queue.
      spdlog::error("job {}: cannot record the failure: {}", unit.job_id, e2.what());
    }
  }
}

void Scheduler::flush(Store& store, std::int64_t job, std::vector<RunProgress>& progress) {
  bool finished = false;
  for (;;) {
    // record() is one transaction: after a failure nothing of it is stored, and the same
    // progress can be written again once the database is back.
    if (options_.health &&
        !options_.health->wait_writable([this] { return stopping_.load(); }))
      throw StorageLost("the database could not be written before the daemon stopped");
    try {
      finished = store.record(job, progress);
      break;
    } catch (const DatabaseError& e) {
      if (!options_.health || !options_.health->note_failure(e.code(), e.what())) throw;
    }
  }
  for (RunProgress& p : progress) clear(p);
  hub_.publish();
  if (finished) {
    auto summary = store.job(job);
    spdlog::info("job {}: {}", job, summary ? to_string(summary->status) : "gone");
  }
}

void Scheduler::execute_run(Store& store, const WorkUnit& unit) {
  const auto config = load_config(unit);
  const int index = unit.runs.front();
  const std::optional<Checkpoint> saved = store.checkpoint(unit.job_id, index);
  std::optional<Run> run;
  if (saved)
    run.emplace(Run::restore(config, index, saved->data));
  else
    run.emplace(config, index);
  store.rewind(unit.job_id, index, run->generation(), run->best());
  if (saved)
    spdlog::info("job {}: run {} resumes after generation {}", unit.job_id, index,
                 run->generation());

  ThreadPool pool(1);
  std::vector<RunProgress> progress(1);
  progress[0].run = index;
  BestTracker best;
  best.fitness = run->best().fitness;
  best.generation = run->best().generation;
  const Clock clock = steady_ms;
  CheckpointPolicy checkpoints(options_, run->generation());
  auto last_flush = std::chrono::steady_clock::now();
  bool first = true;
  for (;;) {
    RunProgress& p = progress[0];
    if (run->finished()) {
      p.solved = run->solved();
      p.release_as = Status::completed;
      flush(store, unit.job_id, progress);
      return;
    }
    if (auto why = interrupted(unit.job_id)) {
      p.solved = run->solved();
      if (*why == Outcome::stopping) {
        p.checkpoint = run->checkpoint();
        p.release_as = Status::queued;
      } else {
        p.release_as = Status::cancelled;
      }
      flush(store, unit.job_id, progress);
      return;
    }
    const GenerationStats s = run->step(pool, clock);
    metrics_.count_generation(s.agent_steps);
    p.stats.push_back(s);
    best.note(*run, p);
    p.solved = run->solved();
    if (run->finished()) continue;  // the final flush above
    const bool checkpoint_due = checkpoints.due(run->generation());
    if (checkpoint_due) p.checkpoint = run->checkpoint();
    const auto now = std::chrono::steady_clock::now();
    if (checkpoint_due || first || now - last_flush >= options_.flush_interval) {
      flush(store, unit.job_id, progress);
      last_flush = now;
      first = false;
    }
  }
}

namespace {

class CollectingObserver : public JobObserver {
 public:
  explicit CollectingObserver(std::vector<RunProgress>& progress) : progress_(progress) {}
  void on_generation(const GenerationStats& s) override {
    progress_[std::size_t(s.run)].stats.push_back(s);
  }

 private:
  std::vector<RunProgress>& progress_;
};

}  // namespace

void Scheduler::execute_lockstep(Store& store, const WorkUnit& unit) {
  const auto config = load_config(unit);
  if (int(unit.runs.size()) != config->runs)
    throw std::runtime_error("a lockstep job must be claimed whole");

  // Resume only if every run has a checkpoint of the same generation (they are written
  // together); otherwise start again from the first generation.
  std::vector<Checkpoint> saved;
  for (int r = 0; r < config->runs; ++r) {
    auto c = store.checkpoint(unit.job_id, r);
    if (!c || (!saved.empty() && c->generation != saved.front().generation)) {
      saved.clear();
      break;
    }
    saved.push_back(std::move(*c));
  }
  std::optional<Job> job;
  if (!saved.empty()) {
    std::vector<Run> runs;
    for (int r = 0; r < config->runs; ++r)
      runs.push_back(Run::restore(config, r, saved[std::size_t(r)].data));
    job.emplace(config, std::move(runs));
    spdlog::info("job {}: resumes after generation {}", unit.job_id, saved.front().generation);
  } else {
    job.emplace(config);
  }
  std::vector<RunProgress> progress(std::size_t(config->runs));
  std::vector<BestTracker> best(progress.size());
  for (const Run& run : job->runs()) {
    store.rewind(unit.job_id, run.index(), run.generation(), run.best());
    progress[std::size_t(run.index())].run = run.index();
    best[std::size_t(run.index())].fitness = run.best().fitness;
    best[std::size_t(run.index())].generation = run.best().generation;
  }

  ThreadPool pool(1);
  CollectingObserver observer(progress);
  CheckpointPolicy checkpoints(options_, job->runs().front().generation());
  const Clock clock = steady_ms;
  auto last_flush = std::chrono::steady_clock::now();
  bool first = true;
  for (;;) {
    if (job->finished()) {
      for (const Run& run : job->runs()) {
        RunProgress& p = progress[std::size_t(run.index())];
        p.solved = run.solved();
        p.release_as = Status::completed;
      }
      flush(store, unit.job_id, progress);
      return;
    }
    if (auto why = interrupted(unit.job_id)) {
      for (const Run& run : job->runs()) {
        RunProgress& p = progress[std::size_t(run.index())];
        p.solved = run.solved();
        if (*why == Outcome::stopping) {
          p.checkpoint = run.checkpoint();
          p.release_as = Status::queued;
        } else {
          p.release_as = Status::cancelled;
        }
      }
      flush(store, unit.job_id, progress);
      return;
    }
    job->step(pool, observer, clock);
    int generation = 0;
    for (const Run& run : job->runs()) {
      RunProgress& p = progress[std::size_t(run.index())];
      best[std::size_t(run.index())].note(run, p);
      p.solved = run.solved();
      generation = std::max(generation, run.generation());
    }
    for (const RunProgress& p : progress)
      for (const GenerationStats& s : p.stats)
        if (s.generation == generation) metrics_.count_generation(s.agent_steps);
    if (job->finished()) continue;
    const bool checkpoint_due = checkpoints.due(generation);
    if (checkpoint_due)
      for (const Run& run : job->runs()) progress[std::size_t(run.index())].checkpoint = run.checkpoint();
    const auto now = std::chrono::steady_clock::now();
    if (checkpoint_due || first || now - last_flush >= options_.flush_interval) {
      flush(store, unit.job_id, progress);
      last_flush = now;
      first = false;
    }
  }
}

}  // namespace ala::daemon

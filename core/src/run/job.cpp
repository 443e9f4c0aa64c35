#include "ala/run/job.hpp"

#include <algorithm>

#include "ala/run/thread_pool.hpp"

namespace ala {

Job::Job(std::shared_ptr<const JobConfig> config) : config_(std::move(config)) {
  runs_.reserve(std::size_t(config_->runs));
  for (int i = 0; i < config_->runs; ++i) runs_.emplace_back(config_, i);
}

Job::Job(std::shared_ptr<const JobConfig> config, std::vector<Run> runs)
    : config_(std::move(config)), runs_(std::move(runs)) {}

bool Job::finished() const {
  return std::all_of(runs_.begin(), runs_.end(), [](const Run& r) { return r.finished(); });
}

bool Job::step(ThreadPool& pool, JobObserver& observer, const Clock& clock) {
  if (observer.stop_requested()) {
    for (Run& r : runs_) r.stop();
  }
  std::vector<Run*> active;
  for (Run& r : runs_)
    if (!r.finished()) active.push_back(&r);
  if (active.empty()) return false;

  // Phase 1: every genome of every active run, in chunks over the pool.
  const double start = clock ? clock() : 0.0;
  evaluate_generation(pool, active);

  // Phase 2: statistics and breeding, run by run (each run draws from its own generator).
  std::vector<GenerationStats> stats(active.size());
  pool.parallel_for(active.size(),
                    [&](std::size_t k) { stats[k] = active[k]->complete_generation(); });
  // The wall time of this lockstep generation, evaluation and breeding, shared by its runs.
  const double elapsed = clock ? clock() - start : 0.0;
  for (GenerationStats& s : stats) s.elapsed_ms = elapsed;

  bool any_solved = false;
  for (std::size_t k = 0; k < active.size(); ++k) {
    observer.on_generation(stats[k]);
    any_solved = any_solved || active[k]->solved();
  }
  if (any_solved && config_->stop_when_solved == StopWhenSolved::job) {
    for (Run* r : active) r->stop();
  }
  for (Run* r : active)
    if (r->finished()) observer.on_run_finished(*r);
  return !finished();
}

void Job::run_to_end(ThreadPool& pool, JobObserver& observer, const Clock& clock) {
  while (step(pool, observer, clock)) {
  }
}

int Job::best_run() const {
  const Run* best = nullptr;
  for (const Run& r : runs_) {
    if (r.best().fitness == kUnknownFitness) continue;
    if (!best || r.best().fitness > best->best().fitness) best = &r;
  }
  return best ? best->index() : -1;
}

}  // namespace ala

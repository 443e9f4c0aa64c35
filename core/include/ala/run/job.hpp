// A Job is several independent runs of one configuration (SPEC section 6), advanced in lockstep:
// every unfinished run completes generation g before any starts g + 1. Lockstep makes
// stop_when_solved = "job" deterministic: when any run solves at generation g, every run ends
// after generation g, whatever the number of threads. The job's best genome is the best over all
// runs (ties to the lower run). Observers hear of generations in (generation, run) order.
// A job may also hold only some of its configuration's runs (the daemon drives each run of a
// stop_when_solved = "run" job as a job of that one run; results are the same either way).
// Not thread-safe; one caller drives it.
#pragma once

#include <memory>
#include <vector>

#include "ala/run/run.hpp"

namespace ala {

class ThreadPool;

class JobObserver {
 public:
  virtual ~JobObserver() = default;
  virtual void on_generation(const GenerationStats&) {}
  virtual void on_run_finished(const Run&) {}
  // Asked before each generation; true ends every run where it is.
  virtual bool stop_requested() { return false; }
};

class Job {
 public:
  // Fresh runs. REQUIRES: `config` came from parse_job_config.
  explicit Job(std::shared_ptr<const JobConfig> config);
  // Given runs (fresh, or resumed from checkpoints) of this configuration, in index order: all
  // of them, or, when stop_when_solved is "run", any of them.
  Job(std::shared_ptr<const JobConfig> config, std::vector<Run> runs);

  // Advances every unfinished run by one generation. Returns false once every run is finished.
  bool step(ThreadPool& pool, JobObserver& observer, const Clock& clock = {});
  void run_to_end(ThreadPool& pool, JobObserver& observer, const Clock& clock = {});

  bool finished() const;
  const JobConfig& config() const { return *config_; }
  std::vector<Run>& runs() { return runs_; }
  const std::vector<Run>& runs() const { return runs_; }
  // The run holding the job's best genome so far, or -1 before the first generation.
  int best_run() const;

 private:
  std::shared_ptr<const JobConfig> config_;
  std::vector<Run> runs_;
};

}  // namespace ala

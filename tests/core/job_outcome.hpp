// JobOutcome collects everything a job reports (every generation's statistics, each run's best
// genome), so that two ways of running the same job can be compared exactly.
#pragma once

#include <gtest/gtest.h>

#include "ala/run/job.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala::testing {

struct JobOutcome : JobObserver {
  std::vector<GenerationStats> stats;
  std::vector<BestGenome> best;
  void on_generation(const GenerationStats& s) override { stats.push_back(s); }

  void take_best(const Job& job) {
    best.clear();
    for (const ala::Run& r : job.runs()) best.push_back(r.best());
  }
};

inline void expect_same(const JobOutcome& a, const JobOutcome& b) {
  ASSERT_EQ(a.stats.size(), b.stats.size());
  for (std::size_t i = 0; i < a.stats.size(); ++i)
    ASSERT_TRUE(a.stats[i].same_outcome(b.stats[i]))
        << "record " << i << ": run " << a.stats[i].run << " generation " << a.stats[i].generation;
  ASSERT_EQ(a.best.size(), b.best.size());
  for (std::size_t r = 0; r < a.best.size(); ++r) {
    EXPECT_EQ(a.best[r].fitness, b.best[r].fitness) << "run " << r;
    EXPECT_EQ(a.best[r].generation, b.best[r].generation) << "run " << r;
    EXPECT_EQ(a.best[r].genes, b.best[r].genes) << "run " << r;
  }
}

inline std::shared_ptr<const JobConfig> small_job(std::uint64_t seed, StopWhenSolved stop) {
  auto c = std::make_shared<JobConfig>();
  c->seed = seed;
  c->runs = 4;
  c->stop_when_solved = stop;
  c->ga.population = 120;
  c->ga.max_generations = 60;
  c->agent.max_age = 40;  // reachable within 60 generations by some runs (seeds 5 and 9)
  return c;
}

inline JobOutcome run_job(std::shared_ptr<const JobConfig> config, int threads) {
  ThreadPool pool(threads);
  Job job(config);
  JobOutcome out;
  job.run_to_end(pool, out);
  out.take_best(job);
  return out;
}

}  // namespace ala::testing

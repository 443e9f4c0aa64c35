// Same job, same outcome: at 1, 2 and 8 threads, for several seeds and both stop modes.
#include <gtest/gtest.h>

#include "job_outcome.hpp"

namespace ala {
namespace {

using testing::expect_same;
using testing::run_job;
using testing::small_job;

class job_determinism : public ::testing::TestWithParam<std::tuple<std::uint64_t, StopWhenSolved>> {
};

TEST_P(job_determinism, bit_identical_at_1_2_and_8_threads) {
  const auto [seed, stop] = GetParam();
  const auto config = small_job(seed, stop);
  const testing::JobOutcome one = run_job(config, 1);
  ASSERT_FALSE(one.stats.empty());
  expect_same(one, run_job(config, 2));
  expect_same(one, run_job(config, 8));
}

INSTANTIATE_TEST_SUITE_P(seeds_and_modes, job_determinism,
                         ::testing::Combine(::testing::Values(1u, 5u, 9u),
                                            ::testing::Values(StopWhenSolved::run,
                                                              StopWhenSolved::job)),
                         [](const auto& test) {
                           return "seed" + std::to_string(std::get<0>(test.param)) + "_" +
                                  to_string(std::get<1>(test.param));
                         });

// Runs the job to its end on two threads, returning what it reported.
testing::JobOutcome run_to_end(Job& job) {
  ThreadPool pool(2);
  testing::JobOutcome out;
  job.run_to_end(pool, out);
  return out;
}

TEST(job_stop_when_solved, job_mode_ends_every_run_at_the_first_solving_generation) {
  const auto config = small_job(5, StopWhenSolved::job);
  Job job(config);
  const testing::JobOutcome out = run_to_end(job);
  int first_solved = 0;
  for (const auto& s : out.stats)
    if (s.best == config->agent.max_age && (first_solved == 0 || s.generation < first_solved))
      first_solved = s.generation;
  ASSERT_GT(first_solved, 0) << "no run solved; make the test job easier";
  for (const ala::Run& r : job.runs())
    EXPECT_EQ(r.generation(), first_solved) << "run " << r.index();
}

TEST(job_stop_when_solved, run_mode_lets_each_run_go_on_alone) {
  const auto config = small_job(2, StopWhenSolved::run);
  Job job(config);
  run_to_end(job);
  for (const ala::Run& r : job.runs()) {
    EXPECT_TRUE(r.finished());
    EXPECT_TRUE(r.solved() || r.generation() == config->ga.max_generations);
    if (r.solved()) {
      EXPECT_EQ(r.best().fitness, config->agent.max_age);
    }
  }
}

TEST(job_stop_when_solved, a_stop_request_ends_every_run) {
  struct StopAfter : testing::JobOutcome {
    bool stop_requested() override { return stats.size() >= 8; }
  } observer;
  ThreadPool pool(1);
  Job job(small_job(5, StopWhenSolved::run));
  job.run_to_end(pool, observer);
  EXPECT_EQ(observer.stats.size(), 8u);  // two lockstep generations of four runs
  EXPECT_TRUE(job.finished());
}

TEST(job_best, is_the_best_over_runs) {
  Job job(small_job(3, StopWhenSolved::run));
  run_to_end(job);
  const int best = job.best_run();
  ASSERT_GE(best, 0);
  for (const ala::Run& r : job.runs()) EXPECT_LE(r.best().fitness, job.runs()[best].best().fitness);
}

}  // namespace
}  // namespace ala

// A run stopped after generation k and resumed from its checkpoint continues exactly as one
// never stopped: same later statistics, same best genome.
#include <gtest/gtest.h>

#include <algorithm>

#include "ala/input/input_error.hpp"
#include "job_outcome.hpp"

namespace ala {
namespace {

using testing::expect_same;
using testing::JobOutcome;
using testing::run_job;
using testing::small_job;

// Runs the job k lockstep generations, checkpoints every run to bytes, throws the job away,
// restores it from the bytes, and runs it to the end.
JobOutcome interrupted_job(std::shared_ptr<const JobConfig> config, int k, int threads) {
  ThreadPool pool(threads);
  JobOutcome out;
  std::vector<std::vector<std::uint8_t>> saved;
  {
    Job job(config);
    for (int g = 0; g < k && job.step(pool, out); ++g) {
    }
    for (const ala::Run& r : job.runs()) saved.push_back(r.checkpoint());
  }
  std::vector<ala::Run> runs;
  for (int i = 0; i < config->runs; ++i) runs.push_back(ala::Run::restore(config, i, saved[i]));
  Job resumed(config, std::move(runs));
  resumed.run_to_end(pool, out);
  out.take_best(resumed);
  return out;
}

class checkpoint_resume
    : public ::testing::TestWithParam<std::tuple<std::uint64_t, StopWhenSolved, int>> {};

TEST_P(checkpoint_resume, equals_the_uninterrupted_job) {
  const auto [seed, stop, k] = GetParam();
  const auto config = small_job(seed, stop);
  const JobOutcome whole = run_job(config, 2);
  expect_same(whole, interrupted_job(config, k, 2));
}

INSTANTIATE_TEST_SUITE_P(seeds_modes_and_stops, checkpoint_resume,
                         ::testing::Combine(::testing::Values(1u, 4u, 9u),
                                            ::testing::Values(StopWhenSolved::run,
                                                              StopWhenSolved::job),
                                            ::testing::Values(1, 7, 25)),
                         [](const auto& test) {
                           return "seed" + std::to_string(std::get<0>(test.param)) + "_" +
                                  to_string(std::get<1>(test.param)) + "_after" +
                                  std::to_string(std::get<2>(test.param));
                         });

TEST(checkpoint_resume_single_run, restored_run_has_the_same_state) {
  const auto config = small_job(6, StopWhenSolved::run);
  ThreadPool pool(1);
  ala::Run run(config, 2);
  for (int g = 0; g < 5; ++g) run.step(pool);
  const auto bytes = run.checkpoint();
  const ala::Run back = ala::Run::restore(config, 2, bytes);
  EXPECT_EQ(back.generation(), 5);
  EXPECT_EQ(back.population().genes, run.population().genes);
  EXPECT_EQ(back.population().fitness, run.population().fitness);
  EXPECT_EQ(back.best().genes, run.best().genes);
  EXPECT_EQ(back.checkpoint(), bytes);
}

TEST(checkpoint_size, is_known_before_the_run_exists) {
  // A fresh run (no best genome yet) and one with a best: the size is the same, and the one
  // checkpoint_size() gives for the configuration.
  for (int hidden : {3, 20}) {
    auto c = std::make_shared<ala::JobConfig>(*small_job(6, StopWhenSolved::run));
    c->network.hidden = hidden;
    // At most as many context nodes as hidden ones, as parse_job_config requires (found by
    // ASan: 3 hidden with the job's 10 context nodes read past the kernel's hidden buffer).
    c->network.context = std::min(c->network.context, hidden);
    ThreadPool pool(1);
    ala::Run run(c, 0);
    EXPECT_EQ(run.checkpoint().size(), ala::Run::checkpoint_size(*c));
    run.step(pool);
    EXPECT_EQ(run.checkpoint().size(), ala::Run::checkpoint_size(*c));
  }
}

TEST(checkpoint_refusal, corrupt_truncated_or_foreign_bytes) {
  const auto config = small_job(6, StopWhenSolved::run);
  ThreadPool pool(1);
  ala::Run run(config, 1);
  run.step(pool);
  const auto good = run.checkpoint();

  auto flipped = good;
  flipped[good.size() / 2] ^= 0x01;
  EXPECT_THROW(ala::Run::restore(config, 1, flipped), InputError);
  EXPECT_THROW(ala::Run::restore(config, 1, std::span(good).first(good.size() - 9)), InputError);
  EXPECT_THROW(ala::Run::restore(config, 1, std::vector<std::uint8_t>{1, 2, 3}), InputError);
  EXPECT_THROW(ala::Run::restore(config, 0, good), InputError);  // another run's checkpoint
  auto other = std::make_shared<JobConfig>(*config);
  other->ga.population = 60;
  EXPECT_THROW(ala::Run::restore(other, 1, good), InputError);
}

}  // namespace
}  // namespace ala

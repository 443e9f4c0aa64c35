// A job with several training worlds, test worlds, slips, random starts and episodes is exactly
// reproducible: the same outcome (every statistic, test results included, and every best genome)
// at 1, 2 and 8 threads, and after a checkpoint and resume at any generation.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

#include "ala/life/population_evaluator.hpp"
#include "job_outcome.hpp"

namespace ala {
namespace {

using testing::expect_same;
using testing::JobOutcome;
using testing::run_job;

std::shared_ptr<const JobConfig> stochastic_job(std::uint64_t seed, const char* stop) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "runs": 3, "agent": {"slip_probability": 0.05, "start": "random", "max_age": 60},
    "worlds": [{"generate": {"rows": 5, "cols": 5, "homes": 3, "energy": 5, "count": 3, "seed": 2}},
               {"layout": ["H000", "0000", "000E", "0E00"]}],
    "test_worlds": [{"generate": {"rows": 10, "cols": 10, "homes": 8, "energy": 16, "count": 5,
                                  "seed": 3}, "topology": "bounded"}],
    "episodes": 2, "ga": {"population": 60, "max_generations": 25, "elitism": 2}})");
  j["seed"] = seed;
  j["stop_when_solved"] = stop;
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

class worlds_determinism : public ::testing::TestWithParam<std::tuple<std::uint64_t, const char*>> {
};

TEST_P(worlds_determinism, bit_identical_at_1_2_and_8_threads) {
  const auto config = stochastic_job(std::get<0>(GetParam()), std::get<1>(GetParam()));
  const JobOutcome one = run_job(config, 1);
  ASSERT_FALSE(one.stats.empty());
  for (const GenerationStats& s : one.stats) {
    ASSERT_TRUE(s.test_mean && s.test_survived);
    EXPECT_GE(*s.test_mean, 1.0);
    EXPECT_LE(*s.test_survived, 1.0);
  }
  expect_same(one, run_job(config, 2));
  expect_same(one, run_job(config, 8));
}

JobOutcome interrupted_job(std::shared_ptr<const JobConfig> config, int k) {
  ThreadPool pool(2);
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

TEST_P(worlds_determinism, resuming_from_a_checkpoint_changes_nothing) {
  const auto config = stochastic_job(std::get<0>(GetParam()), std::get<1>(GetParam()));
  const JobOutcome whole = run_job(config, 2);
  for (int k : {1, 6, 13}) expect_same(whole, interrupted_job(config, k));
}

INSTANTIATE_TEST_SUITE_P(seeds_and_modes, worlds_determinism,
                         ::testing::Combine(::testing::Values(1u, 7u),
                                            ::testing::Values("run", "job")),
                         [](const auto& test) {
                           return "seed" + std::to_string(std::get<0>(test.param)) + "_" +
                                  std::get<1>(test.param);
                         });

// A restored run also has the test result of its best genome, as the original had.
TEST(worlds_checkpoint, restored_run_knows_its_best_test_result) {
  const auto config = stochastic_job(4, "run");
  ThreadPool pool(1);
  ala::Run run(config, 1);
  for (int g = 0; g < 5; ++g) run.step(pool);
  ASSERT_TRUE(run.best_test());
  const ala::Run back = ala::Run::restore(config, 1, run.checkpoint());
  ASSERT_TRUE(back.best_test());
  EXPECT_EQ(*back.best_test(), *run.best_test());
  EXPECT_EQ(back.trials(), run.trials());
}

// Stochastic lives: every generation draws new trials, so no genome keeps last generation's
// fitness, but copies of one genome within a generation live once: the agent-steps of a
// population of identical genomes are one genome's.
TEST(worlds_common_random_numbers, a_copy_within_a_generation_does_not_live_again) {
  nlohmann::json j = nlohmann::json::parse(R"({"runs": 1,
    "agent": {"slip_probability": 0.3}, "ga": {"population": 10, "max_generations": 3,
    "crossover_rate": 0, "mutation_rate": 0, "reproduction_rate": 1}})");
  const auto config = std::make_shared<const JobConfig>(parse_job_config(j));
  ThreadPool pool(1);
  ala::Run run(config, 0);
  std::vector<GenerationStats> stats;
  while (!run.finished()) stats.push_back(run.step(pool));
  // Reproduction only: the population soon holds copies. Every generation, the steps are those
  // of its distinct genomes' lives, and their fitness is what the reference gives them in this
  // generation's trials.
  ASSERT_EQ(stats.size(), 3u);
  const Population& last = run.population();
  std::set<std::vector<double>> distinct;
  std::uint64_t steps = 0;
  for (std::size_t i = 0; i < last.size(); ++i) {
    const auto g = last.genome(i);
    const std::vector<double> genes(g.begin(), g.end());
    const Life l = live(run.environment(), g,
                        draw_trials(run.environment(), run.seed(), 3, TrialStream::training)[0]);
    EXPECT_EQ(last.fitness[i], l.age) << i;
    if (distinct.insert(genes).second) steps += std::uint64_t(l.age);
  }
  EXPECT_LT(distinct.size(), last.size());
  EXPECT_EQ(stats.back().agent_steps, steps);
}

}  // namespace
}  // namespace ala

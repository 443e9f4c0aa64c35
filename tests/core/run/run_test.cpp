#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/life/life.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala {
namespace {

std::shared_ptr<const JobConfig> config_with(int population, int generations) {
  auto c = std::make_shared<JobConfig>();
  c->ga.population = population;
  c->ga.max_generations = generations;
  return c;
}

TEST(run_first_generation, random_genomes_mostly_live_ten_steps) {
  ThreadPool pool(1);
  ala::Run run(config_with(500, 10), 0);
  const GenerationStats s = run.step(pool);
  EXPECT_EQ(s.generation, 1);
  EXPECT_EQ(s.run, 0);
  EXPECT_EQ(s.median, 10);  // SPEC: a fresh random genome lives 10 steps
  EXPECT_GE(s.best, 10);
  EXPECT_EQ(s.agent_steps, std::uint64_t(s.mean * 500 + 0.5));
  for (double g : run.population().genes) {
    EXPECT_GE(g, -1.0);
    EXPECT_LT(g, 1.0);
  }
}

TEST(run_statistics, match_the_population_lived_by_the_reference) {
  auto c = config_with(30, 10);
  ThreadPool pool(1);
  ala::Run run(c, 0);
  const Environment env(*c);
  std::vector<int> ages;
  for (std::size_t i = 0; i < 30; ++i) ages.push_back(live(env, run.population().genome(i)).age);
  const GenerationStats s = run.step(pool);
  const GenerationStats expected = summarise(ages, c->agent.max_age);
  EXPECT_EQ(s.best, expected.best);
  EXPECT_EQ(s.min, expected.min);
  EXPECT_EQ(s.mean, expected.mean);
  EXPECT_EQ(s.median, expected.median);
  EXPECT_EQ(s.std, expected.std);
}

TEST(run_statistics, summarise_by_hand) {
  const std::vector<int> f = {10, 500, 20, 10};
  const GenerationStats s = summarise(f, 500);
  EXPECT_EQ(s.best, 500);
  EXPECT_EQ(s.min, 10);
  EXPECT_EQ(s.mean, 135.0);
  EXPECT_EQ(s.median, 15.0);
  EXPECT_EQ(s.solved, 1);
  EXPECT_NEAR(s.std, std::sqrt((125.0 * 125 * 2 + 365.0 * 365 + 115.0 * 115) / 4), 1e-9);
}

TEST(run_stopping, stops_at_max_generations) {
  ThreadPool pool(2);
  ala::Run run(config_with(40, 3), 0);
  int generations = 0;
  while (!run.finished()) {
    run.step(pool);
    ++generations;
  }
  EXPECT_EQ(generations, 3);
  EXPECT_EQ(run.generation(), 3);
}

TEST(run_stopping, stops_when_solved_and_keeps_the_first_best) {
  auto c = std::make_shared<JobConfig>();
  c->ga.population = 100;
  c->agent.max_age = 30;
  ThreadPool pool(2);
  ala::Run run(c, 0);
  int best_so_far = 0;
  while (!run.finished()) {
    const GenerationStats s = run.step(pool);
    EXPECT_GE(run.best().fitness, best_so_far);  // never worse
    best_so_far = run.best().fitness;
    EXPECT_EQ(run.best().fitness, std::max(best_so_far, int(s.best)));
  }
  ASSERT_TRUE(run.solved());
  EXPECT_EQ(run.best().fitness, 30);
  EXPECT_EQ(run.best().generation, run.generation());
  // The best genome really lives to max_age.
  EXPECT_EQ(live(run.environment(), run.best().genes).age, 30);
}

TEST(run_seeding, same_seed_same_log_other_seed_other_log) {
  auto c = config_with(60, 15);
  ThreadPool pool(1);
  ala::Run a(c, 0), b(c, 0), other(c, 1);
  for (int g = 0; g < 15; ++g) {
    const auto sa = a.step(pool), sb = b.step(pool);
    other.step(pool);
    EXPECT_TRUE(sa.same_outcome(sb));
  }
  EXPECT_EQ(a.best().genes, b.best().genes);
  EXPECT_NE(a.population().genes, other.population().genes);
}

// Whole ages are written as integers, as the docs promise: best, min and median alike.
TEST(generation_stats_json, whole_ages_are_integers) {
  GenerationStats s;
  s.best = 35;
  s.min = 10;
  s.median = 35;
  s.mean = 20.5;
  EXPECT_EQ(to_json(s).dump().find("35.0"), std::string::npos) << to_json(s).dump();
  EXPECT_TRUE(to_json(s)["median"].is_number_integer());
  s.median = 22.5;  // the mean of the two middle ages
  EXPECT_EQ(to_json(s)["median"].get<double>(), 22.5);
}

}  // namespace
}  // namespace ala

// The fast PopulationEvaluator against the plain reference: same age, same cause and the same
// actions, for 20,000 genomes (1,250 per case): random ones and ones from evolving populations
// (long lives, refills, timers, wraps), for all four activations and both topologies.
#include <algorithm>
#include <cstdio>
#include <numeric>

#include <gtest/gtest.h>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"
#include "evolved_population.hpp"

namespace ala {
namespace {

struct Sample {
  std::vector<std::vector<double>> genomes;
};

// 625 random genomes (some with huge weights), 250 of the stored evolved population, and 375 taken
// from a run of this configuration as it evolves (the fittest 25 of every fifth generation, topped
// up from its last population if it finishes early).
Sample sample(const std::shared_ptr<const JobConfig>& config) {
  Sample s;
  Random rng(config->seed * 7919);
  const std::size_t L = genome_length(config->network);
  for (int i = 0; i < 625; ++i) {
    std::vector<double> g(L);
    // Every tenth has huge weights, so that its network overflows within a few steps.
    const double scale = i % 10 == 0 ? 1e100 : 1.0;
    for (double& x : g) x = scale * rng.gene();
    s.genomes.push_back(std::move(g));
  }
  const Population stored = testing::evolved_population();
  for (std::size_t i = 0; i < 500; i += 2) {
    const auto g = stored.genome(i);
    s.genomes.emplace_back(g.begin(), g.end());
  }
  ala::Run run(config, 0);
  ThreadPool pool(2);
  const Environment env(*config);
  auto take_fittest = [&](const Population& p, std::size_t n) {
    std::vector<int> ages(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) ages[i] = live(env, p.genome(i)).age;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return ages[x] > ages[y]; });
    for (std::size_t k = 0; k < n && s.genomes.size() < 1250; ++k) {
      const auto g = p.genome(order[k % p.size()]);
      s.genomes.emplace_back(g.begin(), g.end());
    }
  };
  while (s.genomes.size() < 1250 && !run.finished()) {
    run.step(pool);
    if (run.generation() % 5 == 0) take_fittest(run.population(), 25);
  }
  take_fittest(run.population(), 1250 - s.genomes.size());
  return s;
}

// The paper's world, and a crowded one where most moves find food or home, so that even random
// genomes refill, wait on regrowing cells and live long.
const std::vector<std::string> kCrowdedWorld = {"HEE0E", "E0HE0", "0EEHE", "E0E0H"};

class evaluator_agreement
    : public ::testing::TestWithParam<std::tuple<Activation, Topology, bool>> {};

TEST_P(evaluator_agreement, fast_path_lives_every_life_as_the_reference) {
  auto config = std::make_shared<JobConfig>();
  config->network.activation = std::get<0>(GetParam());
  config->world.topology = std::get<1>(GetParam());
  const bool crowded = std::get<2>(GetParam());
  if (crowded) config->world.layout = kCrowdedWorld;
  config->ga.population = 200;
  config->ga.max_generations = 75;
  config->seed =
      11 + int(config->network.activation) * 4 + int(config->world.topology) * 2 + crowded;
  const Sample s = sample(config);
  ASSERT_EQ(s.genomes.size(), 1250u);

  const Environment env(*config);
  PopulationEvaluator fast(env);
  std::vector<const double*> pointers;
  for (const auto& g : s.genomes) pointers.push_back(g.data());
  std::vector<Life> lives(pointers.size());
  std::vector<std::vector<Action>> actions(pointers.size());
  fast.evaluate_traced(pointers, lives, actions);

  int refilled = 0, long_lives = 0, brain = 0;
  for (std::size_t i = 0; i < s.genomes.size(); ++i) {
    const LifeRecord ref = live_recorded(env, s.genomes[i]);
    ASSERT_EQ(lives[i], ref.life) << "genome " << i;
    ASSERT_EQ(actions[i].size(), ref.steps.size()) << "genome " << i;
    for (std::size_t k = 0; k < ref.steps.size(); ++k)
      ASSERT_EQ(actions[i][k], ref.steps[k].action) << "genome " << i << " step " << k + 1;
    refilled += ref.life.age > 10;  // ten steps is all the initial energy buys
    long_lives += ref.life.age > 100;
    brain += ref.life.cause == DeathCause::brain;
  }
  // The sample must reach beyond the ten-step lives of random genomes.
  const bool paper = config->network.activation == Activation::linear &&
                     config->world.topology == Topology::torus && !crowded;
  EXPECT_GT(refilled, 50);
  if (paper) {
    EXPECT_GT(long_lives, 100);  // the stored population
  }
  if (crowded) {
    EXPECT_GT(long_lives, 0);
  }
  if (config->network.activation == Activation::linear) {
    EXPECT_GT(brain, 30);
  }
  std::printf("%s %s %s: %d of 1250 lives refilled, %d lived over 100 steps, %d brain deaths\n",
              to_string(config->network.activation), to_string(config->world.topology),
              crowded ? "crowded" : "table-1", refilled, long_lives, brain);
  RecordProperty("long_lives", long_lives);
  RecordProperty("brain_deaths", brain);
}

INSTANTIATE_TEST_SUITE_P(
    all_activations_and_topologies, evaluator_agreement,
    ::testing::Combine(::testing::Values(Activation::linear, Activation::tanh, Activation::sigmoid,
                                         Activation::relu),
                       ::testing::Values(Topology::torus, Topology::bounded), ::testing::Bool()),
    [](const auto& test) {
      return std::string(to_string(std::get<0>(test.param))) + "_" +
             to_string(std::get<1>(test.param)) + (std::get<2>(test.param) ? "_crowded" : "");
    });

TEST(evaluator_agreement_sizes, non_default_network_sizes_agree_too) {
  JobConfig c;
  c.network.hidden = 7;
  c.network.context = 3;
  c.world.layout = {"H0E0", "0000", "E00H"};
  const Environment env(c);
  Random rng(5);
  std::vector<std::vector<double>> genomes(500, std::vector<double>(genome_length(c.network)));
  for (auto& g : genomes)
    for (double& x : g) x = rng.gene();
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  std::vector<Life> lives(genomes.size());
  PopulationEvaluator(env).evaluate(pointers, lives);
  for (std::size_t i = 0; i < genomes.size(); ++i) ASSERT_EQ(lives[i], live(env, genomes[i]));
}

TEST(evaluator_population, skips_genomes_whose_fitness_is_known_and_counts_steps) {
  const JobConfig c;
  const Environment env(c);
  Population p(10, genome_length(c.network));
  Random rng(3);
  for (double& g : p.genes) g = rng.gene();
  p.fitness[4] = 123;  // known: must stay as it is
  PopulationEvaluator fast(env);
  const std::uint64_t steps = fast.evaluate(p, 0, 10);
  std::uint64_t expected = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    if (i == 4) continue;
    const Life l = live(env, p.genome(i));
    EXPECT_EQ(p.fitness[i], l.age);
    expected += std::uint64_t(l.age);
  }
  EXPECT_EQ(p.fitness[4], 123);
  EXPECT_EQ(steps, expected);
}

}  // namespace
}  // namespace ala

namespace ala {
namespace {

TEST(evaluator_instruction_sets, every_width_lives_the_same_lives) {
  using Set = PopulationEvaluator::InstructionSet;
  const JobConfig c;
  const Environment env(c);
  const Population stored = testing::evolved_population();
  Random rng(77);
  std::vector<std::vector<double>> random(300, std::vector<double>(stored.length));
  for (auto& g : random)
    for (double& x : g) x = rng.gene();
  std::vector<const double*> pointers;
  for (std::size_t i = 0; i < stored.size(); ++i) pointers.push_back(stored.genome(i).data());
  for (const auto& g : random) pointers.push_back(g.data());

  std::vector<Life> expected(pointers.size());
  for (std::size_t i = 0; i < pointers.size(); ++i)
    expected[i] = live(env, {pointers[i], stored.length});
  for (Set set : {Set::baseline, Set::avx2, Set::avx512}) {
    if (set > PopulationEvaluator::best_instruction_set()) {
      std::printf("%s: not on this processor\n", to_string(set));
      continue;
    }
    std::vector<Life> lives(pointers.size());
    PopulationEvaluator(env, PopulationEvaluator::Path::fast, set).evaluate(pointers, lives);
    EXPECT_EQ(lives, expected) << to_string(set);
  }
}

}  // namespace
}  // namespace ala

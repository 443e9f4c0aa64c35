// The fast PopulationEvaluator against the reference in the settings of issue 13: several
// generated worlds up to 16x16, both topologies, slips, random starts and episodes. Same age,
// cause and actions for 10,240 lives (4 cases x 160 genomes x 16 trials): random genomes and the
// fittest of evolving runs, and the same scores through Population evaluation on both paths.
#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala {
namespace {

struct Case {
  const char* name;
  const char* config;
};

class worlds_agreement : public ::testing::TestWithParam<Case> {};

TEST_P(worlds_agreement, fast_path_lives_every_life_as_the_reference) {
  auto config =
      std::make_shared<const JobConfig>(parse_job_config(nlohmann::json::parse(GetParam().config)));
  const std::size_t L = genome_length(config->network);
  std::vector<std::vector<double>> genomes;
  Random rng(config->seed * 31);
  for (int i = 0; i < 80; ++i) {
    std::vector<double> g(L);
    const double scale = i % 10 == 0 ? 1e100 : 1.0;  // some overflow within a few steps
    for (double& x : g) x = scale * rng.gene();
    genomes.push_back(std::move(g));
  }
  // The fittest 8 of every second generation of an evolving run.
  ala::Run run(config, 0);
  ThreadPool pool(2);
  while (genomes.size() < 160 && !run.finished()) {
    run.step(pool);
    if (run.generation() % 2 != 0) continue;
    const Population& p = run.population();
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    // After breeding the fitness of this population is not known yet: live it to rank it.
    Population ranked = p;
    std::fill(ranked.fitness.begin(), ranked.fitness.end(), kUnknownFitness);
    PopulationEvaluator(run.environment()).evaluate(ranked, 0, ranked.size(), run.trials());
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return ranked.fitness[a] > ranked.fitness[b];
    });
    for (std::size_t k = 0; k < 8; ++k) {
      const auto g = p.genome(order[k]);
      genomes.emplace_back(g.begin(), g.end());
    }
  }
  ASSERT_EQ(genomes.size(), 160u);

  const Environment& env = run.environment();
  const std::vector<Trial> trials = draw_trials(env, config->seed, 3, TrialStream::training);
  ASSERT_EQ(trials.size(), 16u);
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  const std::size_t n = pointers.size() * trials.size();
  std::vector<Life> lives(n);
  std::vector<std::vector<Action>> actions(n);
  PopulationEvaluator fast(env);
  fast.evaluate_traced(pointers, trials, lives, actions);

  int long_lives = 0, brain = 0;
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    for (std::size_t t = 0; t < trials.size(); ++t) {
      const std::size_t i = g * trials.size() + t;
      const LifeRecord ref = live_recorded(env, genomes[g], trials[t]);
      ASSERT_EQ(lives[i], ref.life) << "genome " << g << " trial " << t;
      ASSERT_EQ(actions[i].size(), ref.steps.size()) << "genome " << g << " trial " << t;
      for (std::size_t k = 0; k < ref.steps.size(); ++k)
        ASSERT_EQ(actions[i][k], ref.steps[k].action)
            << "genome " << g << " trial " << t << " step " << k + 1;
      long_lives += ref.life.age > 20;
      brain += ref.life.cause == DeathCause::brain;
    }
  }
  EXPECT_GT(long_lives, 100) << "of " << n;  // beyond the ten steps of the initial reserves
  if (config->network.activation == Activation::linear) {
    EXPECT_GT(brain, 0);
  }

  // Population evaluation: the same scores on both paths, for both aggregates, and the sum or
  // the lowest of the lives above.
  for (Aggregate aggregate : {Aggregate::mean, Aggregate::min}) {
    Environment e = env;
    e.aggregate = aggregate;
    Population p(genomes.size(), L);
    for (std::size_t g = 0; g < genomes.size(); ++g)
      std::copy(genomes[g].begin(), genomes[g].end(), p.genome(g).begin());
    Population q = p;
    PopulationEvaluator f(e), reference(e, PopulationEvaluator::Path::reference);
    EXPECT_EQ(f.evaluate(p, 0, p.size(), trials), reference.evaluate(q, 0, q.size(), trials));
    EXPECT_EQ(p.fitness, q.fitness);
    for (std::size_t g = 0; g < genomes.size(); ++g) {
      int sum = 0, low = lives[g * trials.size()].age;
      for (std::size_t t = 0; t < trials.size(); ++t) {
        sum += lives[g * trials.size() + t].age;
        low = std::min(low, lives[g * trials.size() + t].age);
      }
      EXPECT_EQ(p.fitness[g], aggregate == Aggregate::mean ? sum : low);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(cases, worlds_agreement,
                         ::testing::Values(Case{"small_torus_slips_random_start",
                                                R"({"seed": 3, "runs": 1,
          "worlds": [{"generate": {"rows": 6, "cols": 6, "homes": 6, "energy": 12, "count": 8,
                                   "seed": 1}}],
          "agent": {"slip_probability": 0.1, "start": "random"}, "episodes": 2,
          "ga": {"population": 100, "max_generations": 60}})"},
                                           Case{"large_bounded_slips", R"({"seed": 4, "runs": 1,
          "worlds": [{"generate": {"rows": 10, "cols": 10, "homes": 15, "energy": 35, "count": 8,
                                   "seed": 2}, "topology": "bounded"}],
          "agent": {"slip_probability": 0.05}, "episodes": 2,
          "ga": {"population": 100, "max_generations": 60}})"},
                                           Case{"16x16_tanh", R"({"seed": 5, "runs": 1,
          "worlds": [{"generate": {"rows": 16, "cols": 16, "homes": 40, "energy": 90, "count": 4,
                                   "seed": 3}}],
          "agent": {"slip_probability": 0.1, "start": "random"}, "episodes": 4,
          "network": {"activation": "tanh", "hidden": 12,
          "context": 7}, "ga": {"population": 100, "max_generations": 60}})"},
                                           Case{"mixed_sizes_relu", R"({"seed": 6, "runs": 1,
          "worlds": [{"layout": ["HEE0E", "E0HE0", "0EEHE", "E0E0H"]},
                     {"generate": {"rows": 16, "cols": 16, "homes": 40, "energy": 90, "count": 3,
                                   "seed": 4}, "topology": "bounded"},
                     {"layout": ["H000", "0000", "000E", "0E00"], "topology": "bounded"},
                     {"generate": {"rows": 3, "cols": 7, "count": 3, "seed": 5}}],
          "agent": {"start": "random", "slip_probability": 0.02}, "episodes": 2,
          "network": {"activation": "relu"}, "ga": {"population": 100, "max_generations": 60}})"}),
                         [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace ala

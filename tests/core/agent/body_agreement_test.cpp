// The fast PopulationEvaluator against the reference for agents with further variables
// (agent.variables): same age, same cause (and variable) and the same actions, over 10,000
// lives (8 cases of 1,250: random genomes, every tenth with huge weights, and the fittest of a
// short evolving run), across variable counts (1 to 3, regrowing or not), hidden layer counts
// and sizes, activations and topologies.
#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"
#include "genome_sample.hpp"

namespace ala {
namespace {

using nlohmann::json;

struct Case {
  const char* name;
  json hidden;
  int context;
  json activation;  // one name, or one per hidden layer and the output layer
  const char* topology;
  // A vector, not a json: clang 14 reads the braces of {kWater} as a copy of the one object,
  // GCC as an array of it (nlohmann/json's single-element initializer list).
  std::vector<json> variables;
  std::vector<std::string> layout;
};

const json kWater = {{"name", "water"}, {"cell", "W"}, {"cost", 0.06}};
const json kSlowWater = {{"name", "water"}, {"cell", "W"}, {"cost", 0.05}, {"regrowth_delay", 4}};
const json kSalt = {{"name", "salt"}, {"cell", "S"},    {"cost", 0.04},       {"max", 2},
                    {"refill", 0.7},  {"initial", 0.6}, {"regrowth_delay", 2}};
const json kShade = {{"name", "shade"}, {"cell", "D"}, {"cost", 0.07}};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class body_agreement : public ::testing::TestWithParam<Case> {};

TEST_P(body_agreement, fast_path_lives_every_life_as_the_reference) {
  const Case& k = GetParam();
  const json j = {
      {"world", {{"layout", k.layout}, {"topology", k.topology}}},
      // Cheaper energy and maintenance than the paper's, so that evolution finds
      // long lives within a few generations.
      {"agent", {{"variables", k.variables}, {"energy_cost", 0.05}, {"maintenance_cost", 0.05}}},
      {"network", {{"hidden", k.hidden}, {"context", k.context}, {"activation", k.activation}}},
      {"ga", {{"population", 200}, {"max_generations", 120}}},
      {"seed", 211 + k.layout.size() * 7 + k.variables.size()}};
  auto config = std::make_shared<JobConfig>(parse_job_config(j));
  const auto genomes = testing::sample_genomes(config, 1250, 5, 15);
  ASSERT_EQ(genomes.size(), 1250u);

  const Environment env(*config);
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  int refilled = 0, variable_deaths = 0, long_lives = 0;
  for (auto set : {PopulationEvaluator::best_instruction_set(),
                   PopulationEvaluator::InstructionSet::baseline}) {
    const std::size_t n =
        set == PopulationEvaluator::best_instruction_set() ? pointers.size() : 250;
    std::vector<Life> lives(n);
    std::vector<std::vector<Action>> actions(n);
    PopulationEvaluator fast(env, PopulationEvaluator::Path::fast, set);
    fast.evaluate_traced({pointers.data(), n}, lives, actions);
    for (std::size_t i = 0; i < n; ++i) {
      const LifeRecord ref = live_recorded(env, genomes[i]);
      ASSERT_EQ(lives[i], ref.life)
          << "genome " << i << " on " << to_string(set) << ": " << ref.cause;
      ASSERT_EQ(actions[i].size(), ref.steps.size()) << "genome " << i;
      for (std::size_t s = 0; s < ref.steps.size(); ++s)
        ASSERT_EQ(actions[i][s], ref.steps[s].action) << "genome " << i << " step " << s + 1;
      if (set != PopulationEvaluator::best_instruction_set()) continue;
      // A life in which some further variable was refilled (its level rose).
      bool rose = false;
      for (std::size_t s = 1; s < ref.steps.size(); ++s)
        for (std::size_t v = 0; v < ref.steps[s].variables.size(); ++v)
          rose = rose || ref.steps[s].variables[v] > ref.steps[s - 1].variables[v];
      refilled += rose;
      long_lives += ref.life.age > 20;
      variable_deaths += ref.life.cause == DeathCause::variable;
    }
  }
  // Refills of the further variables, lives beyond what the starting levels allow, and deaths
  // of the further variables.
  EXPECT_GT(refilled, 50);
  EXPECT_GT(long_lives, 10);
  EXPECT_GT(variable_deaths, 0);
}

// Crowded worlds, where most moves find food, home or a variable's cell.
const std::vector<std::string> kCrowdedW = {"HEW0W", "W0HEW", "0EWHE", "WWE0H"};
const std::vector<std::string> kCrowdedWS = {"HEW0S", "W0HES", "0EWHE", "SWE0H"};
const std::vector<std::string> kCrowdedDW = {"HDW0E", "W0HDE", "DEWHE", "0WE0H"};
const std::vector<std::string> kCrowdedWSD = {"HEWSD", "W0HES", "DEWHE", "SWED0"};

INSTANTIATE_TEST_SUITE_P(
    variable_counts_layers_and_sizes, body_agreement,
    ::testing::Values(
        // The paper's network with water, and with three further variables.
        Case{"paper_water", 20, 15, "linear", "torus", {kWater}, {"H000", "0000", "000E", "0EW0"}},
        Case{"paper_three", 20, 15, "linear", "torus", {kSlowWater, kSalt, kShade}, kCrowdedWSD},
        Case{"two_layers_water", {20, 10}, 15, "linear", "torus", {kSlowWater}, kCrowdedW},
        Case{"two_layers_two", {7, 3}, 3, "tanh", "torus", {kWater, kSalt}, kCrowdedWS},
        Case{"three_layers_two", {5, 5, 5}, 5, "relu", "torus", {kSalt, kSlowWater}, kCrowdedWS},
        Case{"one_small_layer_water", 6, 2, "sigmoid", "bounded", {kSlowWater}, kCrowdedW},
        Case{"four_layers_three",
             {12, 8, 6, 4},
             6,
             "linear",
             "torus",
             {kWater, kSalt, kShade},
             kCrowdedWSD},
        Case{"wide_two", {40, 11}, 20, "tanh", "bounded", {kShade, kSlowWater}, kCrowdedDW},
        // Mixed activations per layer (hidden layers, then the output layer).
        Case{"mixed_one_layer_water", 20, 15, {"tanh", "linear"}, "torus", {kSlowWater}, kCrowdedW},
        Case{"mixed_two_layers_two",
             {7, 3},
             3,
             {"linear", "relu", "sigmoid"},
             "torus",
             {kWater, kSalt},
             kCrowdedWS}),
    [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace ala

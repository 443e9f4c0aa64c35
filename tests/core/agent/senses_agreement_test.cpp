// The fast PopulationEvaluator against the reference for agents with further senses
// (agent.senses): same age, same cause and the same actions, over 11,250 lives (9 cases of 1,250
// lives: random genomes, every tenth with huge weights, and the fittest of a short evolving run),
// across sense combinations, several worlds of a list (generated, torus and bounded; up to six
// energy cells), further variables, hidden layers and activations, on every instruction set's
// kernel this processor has.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <vector>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/life/trial.hpp"
#include "genome_sample.hpp"

namespace ala {
namespace {

using nlohmann::json;

struct Case {
  const char* name;
  json senses;
  // A vector, not a json: clang 14 reads the braces of {kGen6} as a copy of the one object, GCC
  // as an array of it (nlohmann/json's single-element initializer list); so json::array below.
  std::vector<json> worlds;
  json network;
  json variables;
  int genomes;  // each lives in every world of the list
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class senses_agreement : public ::testing::TestWithParam<Case> {};

TEST_P(senses_agreement, fast_path_lives_every_life_as_the_reference) {
  const Case& k = GetParam();
  json agent = {{"senses", k.senses}, {"energy_cost", 0.05}, {"maintenance_cost", 0.05}};
  if (!k.variables.is_null()) agent["variables"] = k.variables;
  const json j = {{"worlds", k.worlds},
                  {"agent", agent},
                  {"network", k.network},
                  {"ga", {{"population", 120}, {"max_generations", 40}}},
                  {"seed", 307}};
  auto config = std::make_shared<JobConfig>(parse_job_config(j));
  const auto genomes = testing::sample_genomes(config, std::size_t(k.genomes), 4, 10);
  const Environment env(*config);
  const std::vector<Trial> trials = draw_trials(env, 0, 0, TrialStream::training);
  ASSERT_EQ(std::size_t(k.genomes) * trials.size(), 1250u);
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  const std::size_t n = pointers.size() * trials.size();
  std::vector<LifeRecord> refs;
  for (std::size_t g = 0; g < pointers.size(); ++g)
    for (std::size_t t = 0; t < trials.size(); ++t)
      refs.push_back(live_recorded(env, genomes[g], trials[t]));
  // Every instruction set's kernel (lanes of 2, 4 and 8), where this processor has it.
  using Set = PopulationEvaluator::InstructionSet;
  for (Set set : {Set::baseline, Set::avx2, Set::avx512}) {
    if (set > PopulationEvaluator::best_instruction_set()) continue;
    std::vector<Life> lives(n);
    std::vector<std::vector<Action>> actions(n);
    PopulationEvaluator fast(env, PopulationEvaluator::Path::fast, set);
    fast.evaluate_traced(pointers, trials, lives, actions);
    for (std::size_t i = 0; i < n; ++i) {
      const LifeRecord& ref = refs[i];
      ASSERT_EQ(lives[i], ref.life) << to_string(set) << ", genome " << i / trials.size()
                                    << " world " << i % trials.size() << ": " << ref.cause;
      ASSERT_EQ(actions[i].size(), ref.steps.size()) << to_string(set);
      for (std::size_t s = 0; s < ref.steps.size(); ++s)
        ASSERT_EQ(actions[i][s], ref.steps[s].action)
            << to_string(set) << ", life " << i << " step " << s + 1;
    }
  }
  int long_lives = 0, refills = 0;
  for (const LifeRecord& ref : refs) {
    long_lives += ref.life.age > 20;  // the starting levels last 20 steps
    for (std::size_t s = 1; s < ref.steps.size(); ++s)
      refills += ref.steps[s].energy > ref.steps[s - 1].energy;
  }
  // Lives that found food, and lives beyond what the starting levels allow.
  EXPECT_GT(refills, 50);
  EXPECT_GT(long_lives, 5);
}

const json kGen6 = {{"generate", {{"rows", 6}, {"cols", 6}, {"count", 5}, {"seed", 4}}}};
const json kGen6Many = {
    {"generate", {{"rows", 6}, {"cols", 6}, {"count", 5}, {"energy", 6}, {"seed", 9}}}};
const json kGen5Bounded = {{"generate", {{"rows", 5}, {"cols", 7}, {"count", 5}, {"energy", 3}}},
                           {"topology", "bounded"}};
const json kWater = {{"name", "water"}, {"cell", "W"}, {"cost", 0.04}, {"regrowth_delay", 3}};
const json kGenWater = {
    {"generate", {{"rows", 5}, {"cols", 5}, {"count", 5}, {"variables", {{"water", 2}}}}}};
const json kGenWater4 = {
    {"generate", {{"rows", 4}, {"cols", 6}, {"count", 4}, {"variables", {{"water", 1}}}}}};

INSTANTIATE_TEST_SUITE_P(
    senses_worlds_and_networks, senses_agreement,
    ::testing::Values(
        Case{"neighbours",
             {"cell", "neighbours"},
             {kGen6},
             {{"hidden", 20}, {"context", 15}},
             nullptr,
             250},
        Case{"smell",
             {"cell", "smell"},
             {kGen6},
             {{"hidden", 12}, {"context", 6}, {"activation", "tanh"}},
             nullptr,
             250},
        Case{"drive_last_action_bounded",
             {"cell", "drive", "last_action"},
             {kGen5Bounded},
             {{"hidden", 8}, {"context", 8}},
             nullptr,
             250},
        Case{"all_bounded",
             {"cell", "neighbours", "smell", "last_action"},
             {kGen5Bounded},
             {{"hidden", 20}, {"context", 15}, {"activation", "relu"}},
             nullptr,
             250},
        Case{"all_two_layers",
             {"last_action", "smell", "cell", "neighbours"},
             {kGen6},
             {{"hidden", {10, 6}}, {"context", 4}, {"activation", {"tanh", "relu", "linear"}}},
             nullptr,
             250},
        Case{"smell_drive_water",
             {"cell", "smell", "drive"},
             {kGenWater},
             {{"hidden", 16}, {"context", 8}},
             json::array({kWater}),
             250},
        Case{"all_water_mixed_worlds",
             {"cell", "neighbours", "drive", "smell", "last_action"},
             {kGenWater4, {{"layout", {"HEW", "0E0"}}, {"topology", "bounded"}}},
             {{"hidden", 10}, {"context", 10}, {"activation", "sigmoid"}},
             json::array({kWater}),
             250},
        Case{"neighbours_three_layers",
             {"cell", "neighbours"},
             {kGen6, kGen5Bounded},
             {{"hidden", {6, 6, 6}}, {"context", 3}},
             nullptr,
             125},
        // Worlds with more energy cells than the fast path's per-set tables cover (six), beside
        // worlds with two: lanes of both kinds in one step.
        Case{"many_energy_cells_mixed",
             {"cell", "neighbours", "smell", "drive"},
             {kGen6Many, kGen6},
             {{"hidden", 20}, {"context", 15}},
             nullptr,
             125}),
    [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace ala

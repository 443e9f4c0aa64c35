// Activations per layer (network.activation as a list: one per hidden layer, then the output
// layer): a hand-written forward pass with a different function in each layer, the brain-death
// rule layer by layer, the fast evaluator against the reference on mixed networks, the JSON forms
// of a job and of a genome file, and the refusals naming the field.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/random/random.hpp"
#include "ala/run/genome_file.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala {
namespace {

using nlohmann::json;

JobConfig job(const char* network) {
  return parse_job_config(json{{"network", json::parse(network)}});
}

// The first action of a [6, 4] network with 2 context nodes, tanh in layer 1, relu in layer 2
// and sigmoid at the outputs, written out from the layout in docs/brains.md without NetworkShape.
int first_action_by_hand(const std::vector<double>& g) {
  const double x[5] = {1.0, 0.0, 0.0, 1.0, 1.0};  // on home, full energy and maintenance
  std::size_t at = 0;
  const std::size_t w_in = at;
  at += 6 * 5;
  const std::size_t w_ctx = at;
  at += 6 * 2;
  const std::size_t b1 = at;
  at += 6;
  const std::size_t w2 = at;
  at += 4 * 6;
  const std::size_t b2 = at;
  at += 4;
  const std::size_t w_out = at;
  at += 5 * 4;
  const std::size_t b_out = at;
  at += 5;
  const std::size_t c0 = at;
  at += 2;
  EXPECT_EQ(at, g.size());
  double h1[6], h2[4], o[5];
  for (int i = 0; i < 6; ++i) {
    double s = g[b1 + i];
    for (int j = 0; j < 5; ++j) s += g[w_in + i * 5 + j] * x[j];
    for (int k = 0; k < 2; ++k) s += g[w_ctx + i * 2 + k] * g[c0 + k];
    h1[i] = std::tanh(s);
  }
  for (int i = 0; i < 4; ++i) {
    double s = g[b2 + i];
    for (int j = 0; j < 6; ++j) s += g[w2 + i * 6 + j] * h1[j];
    h2[i] = s > 0.0 ? s : 0.0;
  }
  for (int k = 0; k < 5; ++k) {
    double s = g[b_out + k];
    for (int i = 0; i < 4; ++i) s += g[w_out + k * 4 + i] * h2[i];
    o[k] = 1.0 / (1.0 + std::exp(-s));
  }
  return int(std::max_element(o, o + 5) - o);  // the first of equal largest
}

TEST(layer_activation, both_evaluators_agree_with_a_hand_written_forward_pass) {
  const JobConfig c =
      job(R"({"hidden": [6, 4], "context": 2, "activation": ["tanh", "relu", "sigmoid"]})");
  ASSERT_EQ(c.network.activations,
            (std::vector<Activation>{Activation::tanh, Activation::relu, Activation::sigmoid}));
  JobConfig tanh_everywhere = c;
  tanh_everywhere.network.activation = Activation::tanh;
  tanh_everywhere.network.activations.clear();
  const Environment env(c), env_tanh(tanh_everywhere);
  PopulationEvaluator fast(env);
  Random rng(5);
  int moved = 0, differs = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<double> g(genome_length(c.network));
    for (double& v : g) v = rng.gene();
    const LifeRecord r = live_recorded(env, g);
    ASSERT_FALSE(r.steps.empty());
    const int by_hand = first_action_by_hand(g);
    ASSERT_EQ(int(r.steps[0].action), by_hand) << "genome " << i;
    std::vector<Action> trace;
    Life life;
    const double* p = g.data();
    fast.evaluate_traced({&p, 1}, {&life, 1}, {&trace, 1});
    EXPECT_EQ(life, r.life) << "genome " << i;
    ASSERT_FALSE(trace.empty());
    EXPECT_EQ(int(trace[0]), by_hand) << "genome " << i;
    moved += by_hand != int(Action::stay);
    // The layers' own functions are used: tanh everywhere often acts otherwise.
    differs += int(live_recorded(env_tanh, g).steps[0].action) != by_hand;
  }
  EXPECT_GT(moved, 100);  // the sample covers more than one action
  EXPECT_GT(differs, 30);
}

// hidden [1], no context, the paper's world and agent. Neuron h gets 1e308 from the home input
// and 1e308 from the energy input: on the start cell (home, energy 1) its sum is +infinity.
// Linear in the hidden layer, that infinity is a dead brain, even though tanh at the outputs
// turns it into 1 (finite); with tanh in the hidden layer the life goes on.
TEST(layer_activation, a_non_finite_value_in_any_layer_is_a_dead_brain) {
  const auto genome = [](const NetworkShape& s) {
    std::vector<double> g(s.genome_length(), 0.0);
    g[s.w_in() + 0] = 1e308;
    g[s.w_in() + 3] = 1e308;
    g[s.w_out() + 2 * s.last_hidden() + 0] = 1.0;  // east <- h
    return g;
  };
  struct Expect {
    const char* network;
    DeathCause cause;
    int age;
  };
  // The hidden layer [2, 1] passes h through the second layer (weight 1) in the third case.
  for (const Expect& e : {
           Expect{R"({"hidden": 1, "context": 0, "activation": ["linear", "tanh"]})",
                  DeathCause::brain, 0},
           Expect{R"({"hidden": 1, "context": 0, "activation": ["tanh", "linear"]})",
                  DeathCause::energy, 10},
           Expect{R"({"hidden": 1, "context": 0, "activation": ["relu", "sigmoid"]})",
                  DeathCause::brain, 0},
       }) {
    const JobConfig c = job(e.network);
    const NetworkShape s = NetworkShape::from(c.network);
    const std::vector<double> g = genome(s);
    const Environment env(c);
    const Life ref = live(env, g);
    EXPECT_EQ(ref, (Life{e.age, e.cause})) << e.network;
    Life fast;
    const double* p = g.data();
    PopulationEvaluator(env).evaluate({&p, 1}, {&fast, 1});
    EXPECT_EQ(fast, ref) << e.network;
  }
  // The same in a second hidden layer: layer 1 tanh (finite), layer 2 linear (infinite), tanh
  // at the outputs.
  const JobConfig c = job(R"({"hidden": [1, 1], "context": 0,
                               "activation": ["linear", "linear", "tanh"]})");
  const NetworkShape s = NetworkShape::from(c.network);
  std::vector<double> g(s.genome_length(), 0.0);
  g[s.w_in() + 0] = 1.0;    // h1 <- home
  g[s.w_layer(1)] = 1e308;  // h2 <- h1
  g[s.b_layer(1)] = 1e308;  // h2 = 1e308 + 1e308 h1: infinite at home
  g[s.w_out() + 2] = 1.0;   // east <- h2
  const Environment env(c);
  EXPECT_EQ(live(env, g), (Life{0, DeathCause::brain}));
  Life fast;
  const double* p = g.data();
  PopulationEvaluator(env).evaluate({&p, 1}, {&fast, 1});
  EXPECT_EQ(fast, (Life{0, DeathCause::brain}));
}

// Random genomes (every tenth with huge weights, so that sums overflow) and the fittest of a
// short evolving run, lived by both evaluators on both instruction sets.
class layer_activation_agreement : public ::testing::TestWithParam<const char*> {};

TEST_P(layer_activation_agreement, fast_path_lives_every_life_as_the_reference) {
  auto config = std::make_shared<JobConfig>(
      parse_job_config(json{{"network", json::parse(GetParam())},
                            {"world", {{"layout", {"HEE0E", "E0HE0", "0EEHE", "E0E0H"}}}},
                            {"ga", {{"population", 100}, {"max_generations", 40}}},
                            {"seed", 41}}));
  ASSERT_FALSE(config->network.activations.empty());
  std::vector<std::vector<double>> genomes;
  Random rng(17);
  const std::size_t L = genome_length(config->network);
  for (int i = 0; i < 600; ++i) {
    std::vector<double> g(L);
    const double scale = i % 10 == 0 ? 1e100 : 1.0;
    for (double& x : g) x = scale * rng.gene();
    genomes.push_back(std::move(g));
  }
  const Environment env(*config);
  ala::Run run(config, 0);
  ThreadPool pool(2);
  // The longest-lived genomes of every generation (the run may solve within a few), then of
  // the last one until there are 900 genomes.
  auto take_fittest = [&](const Population& p, std::size_t n) {
    std::vector<std::pair<int, std::size_t>> ages;
    for (std::size_t i = 0; i < p.size(); ++i) ages.emplace_back(-live(env, p.genome(i)).age, i);
    std::stable_sort(ages.begin(), ages.end());
    for (std::size_t k = 0; k < n; ++k) {
      const auto g = p.genome(ages[k % ages.size()].second);
      genomes.emplace_back(g.begin(), g.end());
    }
  };
  while (!run.finished() && genomes.size() < 880) {
    run.step(pool);
    take_fittest(run.population(), 20);
  }
  take_fittest(run.population(), 900 - genomes.size());
  ASSERT_EQ(genomes.size(), 900u);
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  int long_lives = 0, brain = 0;
  for (auto set : {PopulationEvaluator::best_instruction_set(),
                   PopulationEvaluator::InstructionSet::baseline}) {
    const std::size_t n = pointers.size();
    std::vector<Life> lives(n);
    std::vector<std::vector<Action>> actions(n);
    PopulationEvaluator(env, PopulationEvaluator::Path::fast, set)
        .evaluate_traced({pointers.data(), n}, lives, actions);
    for (std::size_t i = 0; i < n; ++i) {
      const LifeRecord ref = live_recorded(env, genomes[i]);
      ASSERT_EQ(lives[i], ref.life) << "genome " << i << " on " << to_string(set);
      ASSERT_EQ(actions[i].size(), ref.steps.size()) << "genome " << i;
      for (std::size_t s = 0; s < ref.steps.size(); ++s)
        ASSERT_EQ(actions[i][s], ref.steps[s].action) << "genome " << i << " step " << s + 1;
      if (set != PopulationEvaluator::best_instruction_set()) continue;
      long_lives += ref.life.age > 10;
      brain += ref.life.cause == DeathCause::brain;
    }
  }
  EXPECT_GT(long_lives, 10);  // beyond the ten-step lives of genomes that never refill
  // A linear or relu first layer feeds huge context values back until they overflow; tanh and
  // sigmoid keep the context bounded, and the later layers' sums of huge weights stay finite.
  const Activation first = config->network.activations.front();
  if (first == Activation::linear || first == Activation::relu)
    EXPECT_GT(brain, 0);
  else
    EXPECT_EQ(brain, 0);
}

INSTANTIATE_TEST_SUITE_P(
    mixed_networks, layer_activation_agreement,
    ::testing::Values(
        // The paper's sizes, which otherwise take the kernel compiled for them.
        R"({"hidden": 20, "context": 15, "activation": ["tanh", "linear"]})",
        R"({"hidden": 20, "context": 15, "activation": ["linear", "sigmoid"]})",
        R"({"hidden": [20, 10], "context": 15, "activation": ["relu", "linear", "tanh"]})",
        R"({"hidden": [7, 3], "context": 3, "activation": ["sigmoid", "relu", "linear"]})",
        R"({"hidden": [5, 5, 5], "context": 5,
            "activation": ["linear", "tanh", "relu", "linear"]})",
        R"({"hidden": [12, 8, 6, 4], "context": 6,
            "activation": ["tanh", "linear", "sigmoid", "relu", "linear"]})"));

TEST(layer_activation, config_takes_a_name_or_a_list_and_writes_it_back) {
  const JobConfig c = job(R"({"hidden": [20, 10], "activation": ["tanh", "relu", "linear"]})");
  EXPECT_EQ(job_config_to_json(c)["network"]["activation"],
            json::parse(R"(["tanh", "relu", "linear"])"));
  EXPECT_EQ(parse_job_config(job_config_to_json(c)).network.activations, c.network.activations);
  // The same name in every layer is that name: one network, one form.
  const JobConfig same = job(R"({"hidden": [20, 10], "activation": ["tanh", "tanh", "tanh"]})");
  EXPECT_TRUE(same.network.activations.empty());
  EXPECT_EQ(same.network.activation, Activation::tanh);
  EXPECT_EQ(job_config_to_json(same), job_config_to_json(job(R"({"hidden": [20, 10],
                                                                 "activation": "tanh"})")));
  // The paper's job is written as before.
  EXPECT_EQ(job_config_to_json(job(R"({"activation": ["linear", "linear"]})")),
            job_config_to_json(JobConfig{}));
  EXPECT_EQ(job_config_to_json(JobConfig{})["network"]["activation"], "linear");
}

TEST(layer_activation, config_refuses_bad_lists_naming_the_field) {
  auto refusal = [](const char* network) -> std::string {
    try {
      job(network);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_EQ(refusal(R"({"hidden": [20, 10], "activation": ["tanh", "linear"]})"),
            "network.activation: must be one name or a list of 3 names, one per hidden layer "
            "(2) and one for the output layer (got 2)");
  EXPECT_EQ(refusal(R"({"activation": []})").substr(0, 19), "network.activation:");
  EXPECT_EQ(refusal(R"({"activation": ["tanh", "softmax"]})"),
            "network.activation[1]: must be one of \"linear\", \"tanh\", \"sigmoid\", \"relu\" "
            "(got \"softmax\")");
  EXPECT_EQ(refusal(R"({"activation": [1, "tanh"]})").substr(0, 22), "network.activation[0]:");
  EXPECT_EQ(refusal(R"({"activation": "softmax"})").substr(0, 19), "network.activation:");
}

TEST(layer_activation, genome_files_record_the_list_and_refuse_a_bad_one) {
  GenomeFile g;
  g.network = NetworkShape::from(
      job(R"({"hidden": [6, 4], "context": 2, "activation": ["tanh", "relu", "sigmoid"]})")
          .network);
  g.genes.assign(g.network.genome_length(), 0.25);
  json j = to_json(g);
  EXPECT_EQ(j["network"]["activation"], json::parse(R"(["tanh", "relu", "sigmoid"])"));
  EXPECT_EQ(genome_file_from_json(j).network, g.network);
  // A one-activation genome file is written as before: one name.
  GenomeFile paper;
  paper.network = NetworkShape::from(NetworkConfig{});
  paper.genes.assign(paper.network.genome_length(), 0.0);
  EXPECT_EQ(to_json(paper)["network"]["activation"], "linear");
  auto field_of = [](const json& file) -> std::string {
    try {
      genome_file_from_json(file);
    } catch (const InputError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  j["network"]["activation"] = json::parse(R"(["tanh", "relu"])");
  EXPECT_EQ(field_of(j), "network.activation");
  j["network"]["activation"] = json::parse(R"(["tanh", "relu", "gelu"])");
  EXPECT_EQ(field_of(j), "network.activation[2]");
}

}  // namespace
}  // namespace ala

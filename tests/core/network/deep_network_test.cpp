// Several hidden layers (network.hidden as a list): the genome layout of SPEC section 4 extended
// layer by layer, a hand-computed life of a two-layer network, a hand-written forward pass
// against the reference, the fast evaluator against the reference over 10,000 lives of many
// layer counts and sizes, and the refusals of bad shapes naming the field.
#include <algorithm>
#include <numeric>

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
#include "genome_sample.hpp"

namespace ala {
namespace {

using nlohmann::json;

NetworkConfig net(std::vector<int> layers, int context,
                  Activation activation = Activation::linear) {
  NetworkConfig n;
  n.hidden = layers.front();
  n.further.assign(layers.begin() + 1, layers.end());
  n.context = context;
  n.activation = activation;
  return n;
}

TEST(deep_network, one_layer_keeps_the_paper_layout_and_540_genes) {
  const NetworkShape s = NetworkShape::from(NetworkConfig{});
  EXPECT_EQ(s.layers(), 1);
  EXPECT_EQ(s.w_ctx(), 100u);
  EXPECT_EQ(s.b_hidden(), 400u);
  EXPECT_EQ(s.w_out(), 420u);
  EXPECT_EQ(s.b_out(), 520u);
  EXPECT_EQ(s.context_init(), 525u);
  EXPECT_EQ(s.genome_length(), 540u);
}

TEST(deep_network, further_layers_sit_between_b_hidden_and_w_out) {
  // [20, 10, 4], 15 context nodes: W_in 100, W_ctx 300, b_h 20, W_2 200, b_2 10, W_3 40, b_3 4,
  // W_out 20, b_out 5, c0 15.
  const NetworkShape s = NetworkShape::from(net({20, 10, 4}, 15));
  EXPECT_EQ(s.b_hidden(), 400u);
  EXPECT_EQ(s.w_layer(1), 420u);
  EXPECT_EQ(s.b_layer(1), 620u);
  EXPECT_EQ(s.w_layer(2), 630u);
  EXPECT_EQ(s.b_layer(2), 670u);
  EXPECT_EQ(s.w_out(), 674u);
  EXPECT_EQ(s.b_out(), 694u);
  EXPECT_EQ(s.context_init(), 699u);
  EXPECT_EQ(s.genome_length(), 714u);
  EXPECT_EQ(genome_length(net({20, 10}, 15)), 100u + 300 + 20 + 200 + 10 + 50 + 5 + 15);
}

// hidden [2, 2], one context node (neuron 0 of layer 1), linear, the paper's world and agent.
//   layer 1: h1_0 = home;  h1_1 = -2 + 5 * context (context = h1_0 of the step before, c0 = 0)
//   layer 2: h2_0 = 0.5 + 3 h1_0 + h1_1;  h2_1 = -h1_1
//   outputs: east = h2_0, south = h2_1, stay = north = west = 0.
// Step 1 on H: h1 = (1, -2), h2 = (1.5, 2): south. Step 2 on (1,0), context 1: h1 = (0, 3),
// h2 = (3.5, -3): east. After that the agent is never home again, the context stays 0,
// h2 = (-1.5, 2): south every step, down column 1, until energy runs out after 10 steps.
TEST(deep_network, a_two_layer_life_computed_by_hand) {
  JobConfig c;
  c.network = net({2, 2}, 1);
  const NetworkShape s = NetworkShape::from(c.network);
  ASSERT_EQ(s.genome_length(), 10u + 2 + 2 + 4 + 2 + 10 + 5 + 1);
  std::vector<double> g(s.genome_length(), 0.0);
  g[s.w_in() + 0 * 5 + 0] = 1.0;   // h1_0 <- home
  g[s.w_ctx() + 1 * 1 + 0] = 5.0;  // h1_1 <- context 0
  g[s.b_hidden() + 1] = -2.0;
  g[s.w_layer(1) + 0 * 2 + 0] = 3.0;   // h2_0 <- h1_0
  g[s.w_layer(1) + 0 * 2 + 1] = 1.0;   // h2_0 <- h1_1
  g[s.w_layer(1) + 1 * 2 + 1] = -1.0;  // h2_1 <- h1_1
  g[s.b_layer(1) + 0] = 0.5;
  g[s.w_out() + 2 * 2 + 0] = 1.0;  // east <- h2_0
  g[s.w_out() + 3 * 2 + 1] = 1.0;  // south <- h2_1

  const Environment env(c);
  const LifeRecord r = live_recorded(env, g);
  EXPECT_EQ(r.life, (Life{10, DeathCause::energy}));
  ASSERT_EQ(r.steps.size(), 10u);
  const std::vector<std::pair<int, int>> cells = {{1, 0}, {1, 1}, {2, 1}, {3, 1}, {0, 1},
                                                  {1, 1}, {2, 1}, {3, 1}, {0, 1}, {1, 1}};
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.steps[k].action, k == 1 ? Action::east : Action::south) << "step " << k + 1;
    EXPECT_EQ(std::make_pair(r.steps[k].row, r.steps[k].col), cells[std::size_t(k)])
        << "step " << k + 1;
  }
  std::vector<Action> trace;
  Life fast;
  const double* p = g.data();
  PopulationEvaluator(env).evaluate_traced({&p, 1}, {&fast, 1}, {&trace, 1});
  EXPECT_EQ(fast, r.life);
}

// The first action of a [6, 4, 3] network with 2 context nodes, written out from the layout in
// docs (W_in, W_ctx, b_1, W_2, b_2, W_3, b_3, W_out, b_out, c0) without NetworkShape.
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
  const std::size_t w3 = at;
  at += 3 * 4;
  const std::size_t b3 = at;
  at += 3;
  const std::size_t w_out = at;
  at += 5 * 3;
  const std::size_t b_out = at;
  at += 5;
  const std::size_t c0 = at;
  at += 2;
  EXPECT_EQ(at, g.size());
  double h1[6], h2[4], h3[3], o[5];
  for (int i = 0; i < 6; ++i) {
    double s = g[b1 + i];
    for (int j = 0; j < 5; ++j) s += g[w_in + i * 5 + j] * x[j];
    for (int k = 0; k < 2; ++k) s += g[w_ctx + i * 2 + k] * g[c0 + k];
    h1[i] = std::tanh(s);
  }
  for (int i = 0; i < 4; ++i) {
    double s = g[b2 + i];
    for (int j = 0; j < 6; ++j) s += g[w2 + i * 6 + j] * h1[j];
    h2[i] = std::tanh(s);
  }
  for (int i = 0; i < 3; ++i) {
    double s = g[b3 + i];
    for (int j = 0; j < 4; ++j) s += g[w3 + i * 4 + j] * h2[j];
    h3[i] = std::tanh(s);
  }
  for (int k = 0; k < 5; ++k) {
    double s = g[b_out + k];
    for (int i = 0; i < 3; ++i) s += g[w_out + k * 3 + i] * h3[i];
    o[k] = std::tanh(s);
  }
  return int(std::max_element(o, o + 5) - o);  // the first of equal largest
}

TEST(deep_network, the_reference_agrees_with_a_hand_written_forward_pass) {
  JobConfig c;
  c.network = net({6, 4, 3}, 2, Activation::tanh);
  const Environment env(c);
  Random rng(3);
  int moved = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<double> g(genome_length(c.network));
    for (double& v : g) v = rng.gene();
    const LifeRecord r = live_recorded(env, g);
    ASSERT_FALSE(r.steps.empty());
    ASSERT_EQ(int(r.steps[0].action), first_action_by_hand(g)) << "genome " << i;
    moved += r.steps[0].action != Action::stay;
  }
  EXPECT_GT(moved, 100);  // the sample covers more than one action
}

struct Case {
  std::vector<int> layers;
  int context;
  Activation activation;
  Topology topology;
  bool crowded;
};

class deep_agreement : public ::testing::TestWithParam<Case> {};

// 8 cases of 1,250 lives: 10,000 lives, each checked for age, cause and every action, on the
// widest instruction set; a fifth of them also on the narrowest.
TEST_P(deep_agreement, fast_path_lives_every_life_as_the_reference) {
  const Case& k = GetParam();
  auto config = std::make_shared<JobConfig>();
  config->network = net(k.layers, k.context, k.activation);
  config->world.topology = k.topology;
  if (k.crowded) config->world.layout = {"HEE0E", "E0HE0", "0EEHE", "E0E0H"};
  config->ga.population = 100;
  config->ga.max_generations = 40;
  config->seed = 101 + std::uint64_t(k.layers.size()) * 10 + std::uint64_t(k.layers.back());
  const auto genomes = testing::sample_genomes(config, 1250, 3, 25);
  ASSERT_EQ(genomes.size(), 1250u);

  const Environment env(*config);
  std::vector<const double*> pointers;
  for (const auto& g : genomes) pointers.push_back(g.data());
  int refilled = 0, brain = 0;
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
      ASSERT_EQ(lives[i], ref.life) << "genome " << i << " on " << to_string(set);
      ASSERT_EQ(actions[i].size(), ref.steps.size()) << "genome " << i;
      for (std::size_t s = 0; s < ref.steps.size(); ++s)
        ASSERT_EQ(actions[i][s], ref.steps[s].action) << "genome " << i << " step " << s + 1;
      if (set != PopulationEvaluator::best_instruction_set()) continue;
      refilled += ref.life.age > 10;
      brain += ref.life.cause == DeathCause::brain;
    }
  }
  // Beyond the ten-step lives of genomes that never refill, and through overflowing networks.
  EXPECT_GT(refilled, 20);
  // Linear and relu sums overflow on huge weights; tanh and sigmoid stay bounded.
  if (k.activation == Activation::linear || k.activation == Activation::relu)
    EXPECT_GT(brain, 0);
  else
    EXPECT_EQ(brain, 0);
}

INSTANTIATE_TEST_SUITE_P(
    layer_counts_and_sizes, deep_agreement,
    ::testing::Values(Case{{20, 10}, 15, Activation::linear, Topology::torus, false},
                      Case{{20, 10}, 15, Activation::tanh, Topology::torus, true},
                      Case{{7, 3}, 3, Activation::linear, Topology::bounded, true},
                      Case{{5, 5, 5}, 5, Activation::relu, Topology::torus, true},
                      Case{{3, 30}, 0, Activation::sigmoid, Topology::bounded, true},
                      Case{{12, 8, 6, 4}, 6, Activation::linear, Topology::torus, true},
                      Case{{40, 11}, 20, Activation::tanh, Topology::bounded, false},
                      Case{{1, 1}, 1, Activation::linear, Topology::torus, true}),
    [](const auto& test) {
      std::string name;
      for (int s : test.param.layers) name += std::to_string(s) + "_";
      return name + to_string(test.param.activation) + "_" + to_string(test.param.topology);
    });

std::string field_of(const json& j) {
  try {
    parse_job_config(j);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(deep_network, config_takes_an_integer_or_a_list_and_writes_it_back) {
  const JobConfig c = parse_job_config(json::parse(R"({"network": {"hidden": [20, 10]}})"));
  EXPECT_EQ(c.network.hidden, 20);
  EXPECT_EQ(c.network.further, std::vector<int>{10});
  EXPECT_EQ(genome_length(c.network), 700u);
  EXPECT_EQ(job_config_to_json(c)["network"]["hidden"], json::parse("[20, 10]"));
  EXPECT_EQ(parse_job_config(job_config_to_json(c)).network.further, std::vector<int>{10});
  // One layer, as a list or as an integer, is the paper's network and writes an integer.
  const JobConfig one = parse_job_config(json::parse(R"({"network": {"hidden": [20]}})"));
  EXPECT_TRUE(one.network.further.empty());
  EXPECT_EQ(job_config_to_json(one), job_config_to_json(JobConfig{}));
}

TEST(deep_network, config_refuses_bad_shapes_naming_the_field) {
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": []}})")), "network.hidden");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": [20, 0]}})")), "network.hidden[1]");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": [20, "10"]}})")), "network.hidden[1]");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": [1001]}})")), "network.hidden[0]");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": [1,1,1,1,1,1,1,1,1]}})")),
            "network.hidden");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": [4, 30], "context": 5}})")),
            "network.context");
  EXPECT_EQ(field_of(json::parse(R"({"network": {"hidden": "20"}})")), "network.hidden");
}

TEST(deep_network, genome_files_record_the_layer_sizes_and_refuse_a_mismatch) {
  GenomeFile g;
  g.network = NetworkShape::from(net({20, 10}, 15));
  g.genes.assign(g.network.genome_length(), 0.25);
  const json j = to_json(g);
  EXPECT_EQ(j["network"]["hidden"], json::parse("[20, 10]"));
  EXPECT_EQ(j["layout"], json::parse(R"(["w_in", "w_ctx", "b_hidden", "w_2", "b_2", "w_out",
                                         "b_out", "context_init"])"));
  const GenomeFile back = genome_file_from_json(j);
  EXPECT_EQ(back.network, g.network);
  EXPECT_EQ(back.genes, g.genes);
  EXPECT_EQ(network_config(back.network).further, std::vector<int>{10});

  auto field = [](const json& bad) {
    try {
      genome_file_from_json(bad);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  json fewer = j;
  fewer["genes"].erase(fewer["genes"].size() - 1);
  EXPECT_EQ(field(fewer), "genes");
  json one_layer = j;  // 700 genes are not a one-layer network of 20
  one_layer["network"]["hidden"] = 20;
  one_layer.erase("layout");
  EXPECT_EQ(field(one_layer), "genes");
  json old_layout = j;
  old_layout["layout"] =
      json::parse(R"(["w_in","w_ctx","b_hidden","w_out","b_out","context_init"])");
  EXPECT_EQ(field(old_layout), "layout");
  json zero = j;
  zero["network"]["hidden"] = json::parse("[20, 0]");
  EXPECT_EQ(field(zero), "network.hidden[1]");
  json empty = j;
  empty["network"]["hidden"] = json::array();
  EXPECT_EQ(field(empty), "network.hidden");
}

}  // namespace
}  // namespace ala

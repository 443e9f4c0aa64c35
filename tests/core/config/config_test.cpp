// The job configuration: defaults, and one test per refused rule, each checking the field that
// the error names (SPEC section 9).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"

namespace ala {
namespace {

using nlohmann::json;

TEST(config_defaults, empty_object_gives_table_1) {
  const JobConfig c = parse_job_config(json::object());
  EXPECT_EQ(c.name, "table-1");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.runs, 10);
  EXPECT_EQ(c.stop_when_solved, StopWhenSolved::run);
  EXPECT_EQ(c.world.layout, (std::vector<std::string>{"H000", "0000", "000E", "0E00"}));
  EXPECT_EQ(c.world.topology, Topology::torus);
  EXPECT_EQ(c.world.energy_regrowth_delay, 7);
  EXPECT_EQ(c.agent.max_age, 500);
  EXPECT_EQ(c.agent.energy_cost, 0.1);
  EXPECT_EQ(c.network.hidden, 20);
  EXPECT_EQ(c.network.context, 15);
  EXPECT_EQ(c.ga.population, 500);
  EXPECT_EQ(c.ga.max_generations, 2000);
  EXPECT_EQ(c.ga.tournament_size, 5);
  EXPECT_EQ(c.ga.crossover_rate, 0.5);
  EXPECT_EQ(c.ga.gene_mutation_probability, 0.02);
  EXPECT_EQ(c.ga.elitism, 0);
}

TEST(config_defaults, to_json_round_trips_and_fills_every_field) {
  JobConfig c = parse_job_config(json::parse(
      R"({"seed": 42, "world": {"topology": "bounded"}, "ga": {"crossover": "uniform"}})"));
  const json full = job_config_to_json(c);
  EXPECT_EQ(full["seed"], 42);
  EXPECT_EQ(full["world"]["topology"], "bounded");
  EXPECT_EQ(full["agent"]["start"], json::array({0, 0}));
  EXPECT_EQ(full["ga"]["mutation_rate"], 0.4);
  EXPECT_EQ(job_config_to_json(parse_job_config(full)), full);
}

TEST(config_defaults, integers_are_accepted_for_real_fields) {
  const JobConfig c = parse_job_config(json::parse(R"({"agent": {"initial_energy": 2}})"));
  EXPECT_EQ(c.agent.initial_energy, 2.0);
}

TEST(config_defaults, run_seeds_follow_the_job_seed) {
  JobConfig c;
  c.seed = 100;
  EXPECT_EQ(run_seed(c, 0), 100u);
  EXPECT_EQ(run_seed(c, 3), 103u);
}

struct Refusal {
  const char* name;
  const char* body;
  const char* field;
};

class config_refusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(config_refusal, names_the_field) {
  const Refusal& r = GetParam();
  try {
    parse_job_config(json::parse(r.body));
    FAIL() << "accepted " << r.body;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), r.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(r.field), std::string::npos) << e.what();
  }
}

const Refusal kRefusals[] = {
    {"not_an_object", R"([1, 2])", ""},
    {"unknown_top_level_field", R"({"population": 500})", "population"},
    {"unknown_nested_field", R"({"ga": {"populaton": 500}})", "ga.populaton"},
    {"name_wrong_type", R"({"name": 7})", "name"},
    {"name_too_long",
     R"({"name": "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"})",
     "name"},
    {"seed_negative", R"({"seed": -1})", "seed"},
    {"seed_too_large", R"({"seed": 9007199254740992})", "seed"},
    {"seed_fraction", R"({"seed": 1.5})", "seed"},
    {"runs_zero", R"({"runs": 0})", "runs"},
    {"runs_too_many", R"({"runs": 101})", "runs"},
    {"runs_string", R"({"runs": "10"})", "runs"},
    {"stop_when_solved_unknown", R"({"stop_when_solved": "always"})", "stop_when_solved"},
    {"world_not_object", R"({"world": []})", "world"},
    {"layout_empty", R"({"world": {"layout": []}})", "world.layout"},
    {"layout_not_array", R"({"world": {"layout": "H000"}})", "world.layout"},
    {"layout_row_not_string", R"({"world": {"layout": ["H0", 5]}})", "world.layout[1]"},
    {"layout_ragged", R"({"world": {"layout": ["H000", "000"]}})", "world.layout[1]"},
    {"layout_bad_character", R"({"world": {"layout": ["H0X0"]}})", "world.layout[0]"},
    {"layout_empty_row", R"({"world": {"layout": [""]}})", "world.layout[0]"},
    {"topology_unknown", R"({"world": {"topology": "sphere"}})", "world.topology"},
    {"energy_per_cell_negative", R"({"world": {"energy_per_cell": -1}})", "world.energy_per_cell"},
    {"maintenance_per_home_string", R"({"world": {"maintenance_per_home": "1"}})",
     "world.maintenance_per_home"},
    {"regrowth_delay_fraction", R"({"world": {"energy_regrowth_delay": 7.5}})",
     "world.energy_regrowth_delay"},
    {"regrowth_delay_negative", R"({"world": {"energy_regrowth_delay": -1}})",
     "world.energy_regrowth_delay"},
    {"start_outside", R"({"agent": {"start": [4, 0]}})", "agent.start"},
    {"start_outside_smaller_world", R"({"world": {"layout": ["H0"]}, "agent": {"start": [0, 2]}})",
     "agent.start"},
    {"start_not_pair", R"({"agent": {"start": [0]}})", "agent.start"},
    {"initial_energy_negative", R"({"agent": {"initial_energy": -0.5}})", "agent.initial_energy"},
    {"initial_maintenance_bool", R"({"agent": {"initial_maintenance": true}})",
     "agent.initial_maintenance"},
    {"max_energy_zero", R"({"agent": {"max_energy": 0}})", "agent.max_energy"},
    {"max_maintenance_huge", R"({"agent": {"max_maintenance": 1e300}})", "agent.max_maintenance"},
    {"energy_cost_negative", R"({"agent": {"energy_cost": -0.1}})", "agent.energy_cost"},
    {"maintenance_cost_null", R"({"agent": {"maintenance_cost": null}})", "agent.maintenance_cost"},
    {"max_age_zero", R"({"agent": {"max_age": 0}})", "agent.max_age"},
    {"max_age_too_large", R"({"agent": {"max_age": 100001}})", "agent.max_age"},
    {"hidden_zero", R"({"network": {"hidden": 0}})", "network.hidden"},
    {"context_negative", R"({"network": {"context": -1}})", "network.context"},
    {"context_above_hidden", R"({"network": {"hidden": 10, "context": 11}})", "network.context"},
    {"activation_unknown", R"({"network": {"activation": "softmax"}})", "network.activation"},
    {"population_one", R"({"ga": {"population": 1}})", "ga.population"},
    {"population_too_large", R"({"ga": {"population": 100001}})", "ga.population"},
    {"population_float", R"({"ga": {"population": 500.0}})", "ga.population"},
    {"max_generations_zero", R"({"ga": {"max_generations": 0}})", "ga.max_generations"},
    {"crossover_rate_above_one", R"({"ga": {"crossover_rate": 1.5}})", "ga.crossover_rate"},
    {"mutation_rate_negative", R"({"ga": {"mutation_rate": -0.1}})", "ga.mutation_rate"},
    {"rates_do_not_sum_to_one",
     R"({"ga": {"crossover_rate": 0.5, "mutation_rate": 0.5, "reproduction_rate": 0.5}})",
     "ga.reproduction_rate"},
    {"tournament_zero", R"({"ga": {"tournament_size": 0}})", "ga.tournament_size"},
    {"tournament_above_population", R"({"ga": {"population": 4, "tournament_size": 5}})",
     "ga.tournament_size"},
    {"crossover_unknown", R"({"ga": {"crossover": "three_point"}})", "ga.crossover"},
    {"gene_mutation_probability_above_one", R"({"ga": {"gene_mutation_probability": 2}})",
     "ga.gene_mutation_probability"},
    {"elitism_negative", R"({"ga": {"elitism": -1}})", "ga.elitism"},
    {"elitism_whole_population", R"({"ga": {"population": 10, "elitism": 10}})", "ga.elitism"},
    {"memory_bound", R"({"runs": 100, "ga": {"population": 100000}})", "ga.population"},
    {"tags_not_a_list", R"({"tags": "a"})", "tags"},
    {"tag_not_a_string", R"({"tags": ["a", 3]})", "tags[1]"},
    {"tag_with_a_space", R"({"tags": ["two words"]})", "tags[0]"},
    {"tag_empty", R"({"tags": [""]})", "tags[0]"},
    {"tag_repeated", R"({"tags": ["a", "b", "a"]})", "tags[2]"},
    {"metadata_not_an_object", R"({"metadata": [1]})", "metadata"},
};

INSTANTIATE_TEST_SUITE_P(every_rule, config_refusal, ::testing::ValuesIn(kRefusals),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(config_messages, name_the_value_received) {
  try {
    parse_job_config(json::parse(R"({"ga": {"population": 1}})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ga.population: must be between 2 and 100000 (got 1)");
  }
}

TEST(config_messages, memory_bound_gives_the_reason) {
  try {
    parse_job_config(json::parse(R"({"runs": 100, "ga": {"population": 100000}})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
  }
}

// Tags and metadata come back as given, and are absent when not given: the canonical form of
// every earlier configuration is what it was.
TEST(config_tags, round_trip_and_absent_by_default) {
  const JobConfig plain = parse_job_config(json::object());
  EXPECT_FALSE(job_config_to_json(plain).contains("tags"));
  EXPECT_FALSE(job_config_to_json(plain).contains("metadata"));
  const JobConfig c = parse_job_config(
      json::parse(R"({"tags": ["senses", "6x6/v2"], "metadata": {"by": "ana", "notes": [1, 2]}})"));
  EXPECT_EQ(c.tags, (std::vector<std::string>{"senses", "6x6/v2"}));
  const json j = job_config_to_json(c);
  EXPECT_EQ(j["tags"], json::parse(R"(["senses", "6x6/v2"])"));
  EXPECT_EQ(j["metadata"], json::parse(R"({"by": "ana", "notes": [1, 2]})"));
  EXPECT_EQ(job_config_to_json(parse_job_config(j)), j);
  std::string big(5000, 'x');
  EXPECT_THROW(parse_job_config(json{{"metadata", {{"k", big}}}}), InputError);
}

}  // namespace
}  // namespace ala

// agent.variables in the job configuration: accepted shapes, the canonical form, and refusals
// that name the field; layouts and the world generator with the variables' letters; genome
// files of a network with more inputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/run/genome_file.hpp"
#include "ala/world/world.hpp"
#include "ala/world/world_generator.hpp"

namespace ala {
namespace {

using nlohmann::json;

const json kWater = {{"name", "water"}, {"cell", "W"}};

json with_variables(json vars, json world = {{"layout", {"H000", "0000", "000E", "0EW0"}}}) {
  return {{"world", std::move(world)}, {"agent", {{"variables", std::move(vars)}}}};
}

// The field named by the refusal, and its message.
std::pair<std::string, std::string> refusal(const json& j) {
  try {
    parse_job_config(j);
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {"(accepted)", ""};
}

TEST(variable_config, defaults_and_canonical_form) {
  const JobConfig c = parse_job_config(with_variables(json::array({kWater})));
  ASSERT_EQ(c.agent.variables.size(), 1u);
  const VariableConfig& v = c.agent.variables[0];
  EXPECT_EQ(v.name, "water");
  EXPECT_EQ(v.cell, 'W');
  EXPECT_EQ(v.initial, 1.0);
  EXPECT_EQ(v.max, 1.0);
  EXPECT_EQ(v.cost, 0.1);
  EXPECT_EQ(v.refill, 1.0);
  EXPECT_EQ(v.regrowth_delay, 0);
  const json canonical = job_config_to_json(c);
  EXPECT_EQ(canonical["agent"]["variables"][0]["cell"], "W");
  const JobConfig again = parse_job_config(canonical);
  EXPECT_EQ(again.agent.variables, c.agent.variables);
  EXPECT_EQ(again.network.inputs, c.network.inputs);
  EXPECT_EQ(job_config_to_json(again), canonical);
  // The paper's job has no such member.
  EXPECT_FALSE(job_config_to_json(JobConfig{})["agent"].contains("variables"));
}

TEST(variable_config, the_world_learns_the_declared_letters) {
  const JobConfig c = parse_job_config(with_variables(json::array({kWater})));
  const World w(c.world, c.agent.variables);
  EXPECT_EQ(w.cell(3, 2), Cell::variable);
  EXPECT_EQ(w.variable(3, 2), 0);
  EXPECT_EQ(w.variable_slot(3, 2), 0);
  EXPECT_EQ(w.variable(0, 0), -1);
  EXPECT_EQ(w.variable_cells(), 1);
  EXPECT_EQ(w.energy_cells(), 2);
}

TEST(variable_config, refuses_bad_variables_naming_the_field) {
  struct Bad {
    json variables;
    std::string field;
  };
  const Bad cases[] = {
      {json::array({kWater, {{"name", "salt"}, {"cell", "W"}}}), "agent.variables[1].cell"},
      {json::array({kWater, {{"name", "water"}, {"cell", "S"}}}), "agent.variables[1].name"},
      {json::array({{{"name", "water"}, {"cell", "E"}}}), "agent.variables[0].cell"},
      {json::array({{{"name", "water"}, {"cell", "H"}}}), "agent.variables[0].cell"},
      {json::array({{{"name", "water"}, {"cell", "0"}}}), "agent.variables[0].cell"},
      {json::array({{{"name", "water"}, {"cell", "w"}}}), "agent.variables[0].cell"},
      {json::array({{{"name", "water"}, {"cell", "WW"}}}), "agent.variables[0].cell"},
      {json::array({{{"name", "water"}}}), "agent.variables[0].cell"},
      {json::array({{{"cell", "W"}}}), "agent.variables[0].name"},
      {json::array({{{"name", "energy"}, {"cell", "W"}}}), "agent.variables[0].name"},
      {json::array({{{"name", "Water"}, {"cell", "W"}}}), "agent.variables[0].name"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"cost", -0.1}}}),
       "agent.variables[0].cost"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"max", 0}}}), "agent.variables[0].max"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"initial", "1"}}}),
       "agent.variables[0].initial"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"refill", -1}}}),
       "agent.variables[0].refill"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"regrowth_delay", -1}}}),
       "agent.variables[0].regrowth_delay"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"regrowth_delay", 1.5}}}),
       "agent.variables[0].regrowth_delay"},
      {json::array({{{"name", "water"}, {"cell", "W"}, {"colour", "blue"}}}),
       "agent.variables[0].colour"},
      {json::array({"water"}), "agent.variables[0]"},
      {json{{"name", "water"}}, "agent.variables"},
  };
  for (const Bad& b : cases) {
    const auto [field, message] = refusal(with_variables(b.variables));
    EXPECT_EQ(field, b.field) << b.variables.dump() << ": " << message;
  }
  EXPECT_NE(refusal(with_variables(json::array({kWater, {{"name", "salt"}, {"cell", "W"}}})))
                .second.find("already the cell of agent.variables[0]"),
            std::string::npos);
  json nine = json::array();
  for (int i = 0; i < 9; ++i)
    nine.push_back(
        {{"name", std::string(1, char('a' + i))}, {"cell", std::string(1, char('A' + i))}});
  EXPECT_EQ(refusal(with_variables(nine)).first, "agent.variables");
}

TEST(variable_config, layouts_accept_a_letter_only_once_declared) {
  const json world = {{"layout", {"H0W0", "0000", "000E", "0E00"}}};
  auto [field, message] = refusal({{"world", world}});
  EXPECT_EQ(field, "world.layout[0]");
  EXPECT_NE(message.find("'W'"), std::string::npos) << message;
  EXPECT_EQ(refusal(with_variables(json::array({kWater}), world)).first, "(accepted)");
  // Another letter than the declared one is still refused, and the message lists W.
  std::tie(field, message) =
      refusal(with_variables(json::array({kWater}), {{"layout", {"H0S0", "000E"}}}));
  EXPECT_EQ(field, "world.layout[0]");
  EXPECT_NE(message.find("W (water)"), std::string::npos) << message;
  // In a list of worlds too.
  EXPECT_EQ(refusal({{"worlds", {{{"layout", {"HW", "E0"}}}}}}).first, "worlds[0].layout[0]");
}

TEST(variable_config, the_generator_places_each_variables_cells_after_the_others) {
  const json gen = {{"rows", 5},   {"cols", 5},  {"homes", 1},
                    {"energy", 2}, {"count", 8}, {"seed", 3}};
  json with = gen;
  with["variables"] = {{"water", 2}};
  const JobConfig plain = parse_job_config({{"worlds", {{{"generate", gen}}}}});
  json j = {{"worlds", {{{"generate", with}}}}, {"agent", {{"variables", {kWater}}}}};
  const JobConfig watered = parse_job_config(j);
  ASSERT_EQ(watered.worlds.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    int w = 0;
    for (std::size_t r = 0; r < 5; ++r)
      for (std::size_t k = 0; k < 5; ++k) {
        const char c = watered.worlds[i].layout[r][k];
        w += c == 'W';
        // Homes and energy cells sit where they do without water.
        if (c != 'W')
          EXPECT_EQ(c, plain.worlds[i].layout[r][k]);
        else
          EXPECT_EQ(plain.worlds[i].layout[r][k], '0');
      }
    EXPECT_EQ(w, 2) << "world " << i;
  }
  with["variables"] = {{"salt", 1}};
  j["worlds"][0]["generate"] = with;
  EXPECT_EQ(refusal(j).first, "worlds[0].generate.variables.salt");
  with["variables"] = {{"water", -1}};
  j["worlds"][0]["generate"] = with;
  EXPECT_EQ(refusal(j).first, "worlds[0].generate.variables.water");
  with["variables"] = {{"water", 23}};
  j["worlds"][0]["generate"] = with;
  EXPECT_EQ(refusal(j).first, "worlds[0].generate.energy");
}

TEST(variable_config, genome_files_carry_the_inputs_and_refuse_a_mismatch) {
  const JobConfig c = parse_job_config(with_variables(json::array({kWater})));
  GenomeFile g;
  g.network = NetworkShape::from(c.network);
  g.genes.assign(g.network.genome_length(), 0.5);
  const json j = to_json(g);
  EXPECT_EQ(j["network"]["inputs"], 7);
  EXPECT_EQ(genome_file_from_json(j).network, g.network);
  json wrong = j;
  wrong["network"]["inputs"] = 6;
  try {
    genome_file_from_json(wrong);
    FAIL() << "accepted a genome whose length does not match its inputs";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "genes");
  }
  wrong["network"]["inputs"] = 4;
  try {
    genome_file_from_json(wrong);
    FAIL() << "accepted 4 inputs";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "network.inputs");
  }
}

}  // namespace
}  // namespace ala

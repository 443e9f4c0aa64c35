// Lives of an agent with three internal variables (energy, maintenance and water), computed by
// hand (SPEC section 2 with agent.variables, docs/bodies.md), each checked on the reference
// evaluator and on the fast population evaluator.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/life/life.hpp"
#include "ala/life/life_record.hpp"
#include "ala/life/population_evaluator.hpp"
#include "genome_builder.hpp"

namespace ala {
namespace {

using nlohmann::json;
using testing::GenomeBuilder;

constexpr int kStay = 0, kEast = 2;
// With water as the one further variable: x5 on a water cell, then (only when water cells
// regrow) x6 the water cell full here, then the water level.
constexpr int kOnWater = 5;

JobConfig job(const std::vector<std::string>& layout, const json& water, json agent = json{}) {
  agent["variables"] = json::array({water});
  return parse_job_config({{"world", {{"layout", layout}}}, {"agent", agent}});
}

LifeRecord both(const JobConfig& c, const std::vector<double>& genes) {
  const Environment env(c);
  LifeRecord r = live_recorded(env, genes);
  EXPECT_EQ(live(env, genes), r.life);
  for (auto set : {PopulationEvaluator::best_instruction_set(),
                   PopulationEvaluator::InstructionSet::baseline}) {
    PopulationEvaluator fast(env, PopulationEvaluator::Path::fast, set);
    const double* g = genes.data();
    Life lives[1];
    fast.evaluate(std::span<const double* const>(&g, 1), lives);
    EXPECT_EQ(lives[0], r.life) << "the fast evaluator disagrees on " << to_string(set);
  }
  EXPECT_EQ(r.steps.size(), std::size_t(r.life.age));
  return r;
}

TEST(body_life, water_adds_two_inputs_and_one_more_when_its_cells_regrow) {
  const JobConfig never = job({"H000"}, {{"name", "water"}, {"cell", "W"}});
  EXPECT_EQ(never.network.inputs, 7);
  EXPECT_EQ(genome_length(never.network), 540u + 20 * 2);
  const JobConfig regrows =
      job({"H000"}, {{"name", "water"}, {"cell", "W"}, {"regrowth_delay", 3}});
  EXPECT_EQ(regrows.network.inputs, 8);
  EXPECT_EQ(JobConfig{}.network.inputs, 5);
}

TEST(body_life, staying_at_home_drains_water_alongside_energy) {
  // Water costs 0.05 a step: 0.5 left when energy runs out at age 10.
  const JobConfig c = job({"H000"}, {{"name", "water"}, {"cell", "W"}, {"cost", 0.05}});
  const LifeRecord r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  ASSERT_EQ(r.life.age, 10);
  EXPECT_EQ(r.life.cause, DeathCause::energy);
  EXPECT_EQ(r.cause, "energy");
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(r.steps[k].variables.size(), 1u);
    EXPECT_NEAR(r.steps[k].variables[0], 1.0 - 0.05 * (k + 1), 1e-12);
    EXPECT_EQ(r.steps[k].maintenance, 1.0);
  }
}

TEST(body_life, running_out_of_water_kills_and_the_cause_names_it) {
  // 1 - 4 x 0.25 = 0: dead of water at age 4, energy still 0.6.
  const JobConfig c = job({"H000"}, {{"name", "water"}, {"cell", "W"}, {"cost", 0.25}});
  const LifeRecord r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 4);
  EXPECT_EQ(r.life.cause, DeathCause::variable);
  EXPECT_EQ(r.life.variable, 0);
  EXPECT_EQ(r.cause, "water");
  EXPECT_NEAR(r.steps[3].energy, 0.6, 1e-12);
  const json j = to_json(r);
  EXPECT_EQ(j["cause"], "water");
  EXPECT_EQ(j["steps"][3]["variables"]["water"], 0.0);
}

TEST(body_life, energy_is_checked_before_water_and_water_before_a_later_variable) {
  // Energy and water both run out at step 10: energy's death comes first.
  JobConfig c = job({"H000"}, {{"name", "water"}, {"cell", "W"}});
  LifeRecord r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "energy");
  // Water and salt both run out at step 5: the first declared is the cause.
  c = parse_job_config(json::parse(R"({"world": {"layout": ["H000"]}, "agent": {"variables": [
      {"name": "water", "cell": "W", "cost": 0.2}, {"name": "salt", "cell": "S", "cost": 0.2}]}})"));
  EXPECT_EQ(c.network.inputs, 9);
  r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 5);
  EXPECT_EQ(r.cause, "water");
}

TEST(body_life, a_water_cell_that_never_runs_out_refills_every_stay) {
  // Stays while on water (o_stay = 2 x5), else walks east (o_east = 1): t1 east onto the W
  // cell, then stays there; water is refilled to its cap every step; energy runs out at t10.
  const JobConfig c = job({"0W00"}, {{"name", "water"}, {"cell", "W"}, {"cost", 0.1}});
  const LifeRecord r = both(c, GenomeBuilder(c.network)
                                   .w_in(0, kOnWater, 1.0)
                                   .w_out(kStay, 0, 2.0)
                                   .b_out(kEast, 1.0)
                                   .genes());
  ASSERT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "energy");
  EXPECT_EQ(r.steps[0].action, Action::east);
  EXPECT_NEAR(r.steps[0].variables[0], 0.9, 1e-12);
  for (int k = 1; k < 10; ++k) {
    EXPECT_EQ(r.steps[k].action, Action::stay) << "step " << k + 1;
    EXPECT_EQ(r.steps[k].col, 1);
    EXPECT_EQ(r.steps[k].variables[0], 1.0) << "step " << k + 1;  // min(1, 0.9 + 1)
  }
}

TEST(body_life, a_regrowing_water_cell_empties_and_is_full_again_after_its_delay) {
  // 1 x 4 torus "W000", water: initial 0.5, cost 0.2, refill 1, regrowth delay 3. Stays on a
  // full water cell (o_stay = 2 x6), else walks east. t1: stay, 0.5 - 0.2 + 1 -> 1.0 (capped),
  // the cell empties for t2..t4; t2..t5 east round the ring (0.8, 0.6, 0.4, 0.2); t6 back on
  // the full cell: 0.2 - 0.2 = 0, refilled to 1.0 before the death check. Every fifth step
  // repeats this, until energy (cost 0.05) runs out at t20.
  const JobConfig c = job(
      {"W000"},
      {{"name", "water"}, {"cell", "W"}, {"initial", 0.5}, {"cost", 0.2}, {"regrowth_delay", 3}},
      {{"energy_cost", 0.05}, {"maintenance_cost", 0.01}});
  ASSERT_EQ(c.network.inputs, 8);
  const int kFullWater = 6;
  const LifeRecord r = both(c, GenomeBuilder(c.network)
                                   .w_in(0, kFullWater, 1.0)
                                   .w_out(kStay, 0, 2.0)
                                   .b_out(kEast, 1.0)
                                   .genes());
  ASSERT_EQ(r.life.age, 20);
  EXPECT_EQ(r.cause, "energy");
  const double water[] = {1.0, 0.8, 0.6, 0.4, 0.2};
  const int cols[] = {0, 1, 2, 3, 0};
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(r.steps[k].action, k % 5 == 0 ? Action::stay : Action::east) << "step " << k + 1;
    EXPECT_EQ(r.steps[k].col, cols[k % 5]) << "step " << k + 1;
    EXPECT_NEAR(r.steps[k].variables[0], water[k % 5], 1e-12) << "step " << k + 1;
    EXPECT_NEAR(r.steps[k].maintenance, 1.0 - 0.01 * (k + 1), 1e-12);
  }
}

TEST(body_life, the_network_reads_the_water_level_as_its_last_input) {
  // x6 is the level (no regrowth: no "full" input). h0 = x6, o_east = h0, o_stay = 0.55: walks
  // east while the level before the step exceeds 0.55 (t1..t5: 1.0 .. 0.6), then stays; at
  // t10 energy and maintenance (off home) run out, energy first.
  const JobConfig c = job({"H000"}, {{"name", "water"}, {"cell", "W"}, {"cost", 0.1}});
  const LifeRecord r = both(
      c, GenomeBuilder(c.network).w_in(0, 6, 1.0).w_out(kEast, 0, 1.0).b_out(kStay, 0.55).genes());
  ASSERT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "energy");
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(r.steps[k].action, k < 5 ? Action::east : Action::stay) << "step " << k + 1;
  EXPECT_NEAR(r.steps[9].variables[0], 0.0, 1e-12);
}

TEST(body_life, three_variables_on_one_ring_each_cell_refills_its_own) {
  // 1 x 3 torus "HEW": the agent always stays where it starts, and only that cell's variable
  // refills. On W: water stays full; energy and maintenance run out together at t10, energy
  // first.
  const json water = {{"name", "water"}, {"cell", "W"}, {"cost", 0.3}};
  JobConfig c = job({"HEW"}, water, {{"start", {0, 2}}});
  LifeRecord r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "energy");
  EXPECT_EQ(r.steps[9].variables[0], 1.0);
  EXPECT_NEAR(r.steps[9].maintenance, 0.0, 1e-12);
  // ... and from H, water (cost 0.3) is the first to run out: 1 - 4 x 0.3 < 0 at t4.
  c = job({"HEW"}, water, {{"start", {0, 0}}});
  r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 4);
  EXPECT_EQ(r.cause, "water");
  EXPECT_EQ(r.steps[3].maintenance, 1.0);
  // From E: the energy cell refills at t1 (regrowing 7 steps, full again at t9), water runs
  // out at t4.
  c = job({"HEW"}, water, {{"start", {0, 1}}});
  r = both(c, GenomeBuilder(c.network).b_out(kStay, 1.0).genes());
  EXPECT_EQ(r.life.age, 4);
  EXPECT_EQ(r.cause, "water");
  EXPECT_EQ(r.steps[0].energy, 1.0);
  EXPECT_NEAR(r.steps[3].energy, 0.7, 1e-12);
}

}  // namespace
}  // namespace ala

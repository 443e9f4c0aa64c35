// Lives computed by hand for each sense of agent.senses (senses.hpp): what the agent senses at
// chosen steps (the record's inputs), the actions those inputs lead to, and the life's end; the
// fast evaluator lives each of them the same.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "genome_builder.hpp"

namespace ala {
namespace {

using nlohmann::json;

JobConfig job(std::vector<std::string> layout, const char* topology, json senses,
              json agent_extra = json::object(), int hidden = 4) {
  json agent = {{"senses", std::move(senses)}};
  agent.update(agent_extra);
  return parse_job_config({{"world", {{"layout", layout}, {"topology", topology}}},
                           {"agent", agent},
                           {"network", {{"hidden", hidden}, {"context", 0}}}});
}

// The fast evaluator's life and actions of one genome.
void expect_fast_agrees(const Environment& env, const std::vector<double>& genes,
                        const LifeRecord& ref) {
  const double* g = genes.data();
  std::vector<Life> lives(1);
  std::vector<std::vector<Action>> actions(1);
  PopulationEvaluator fast(env);
  fast.evaluate_traced(std::span<const double* const>(&g, 1), lives, actions);
  EXPECT_EQ(lives[0], ref.life);
  ASSERT_EQ(actions[0].size(), ref.steps.size());
  for (std::size_t s = 0; s < ref.steps.size(); ++s) EXPECT_EQ(actions[0][s], ref.steps[s].action);
}

TEST(senses, the_default_is_the_papers_five_inputs) {
  const JobConfig c = parse_job_config(json::object());
  EXPECT_TRUE(c.agent.senses.paper());
  EXPECT_EQ(c.network.inputs, 5);
  EXPECT_FALSE(job_config_to_json(c)["agent"].contains("senses"));
  EXPECT_EQ(job({"H0"}, "torus", {"cell"}).network.inputs, 5);
  EXPECT_EQ(job({"H0"}, "torus", {"cell", "neighbours"}).network.inputs, 17);
  EXPECT_EQ(job({"H0"}, "torus", {"smell", "cell"}).network.inputs, 20);
  EXPECT_EQ(job({"H0"}, "torus", {"cell", "last_action"}).network.inputs, 10);
  EXPECT_EQ(job({"H0"}, "torus", {"cell", "neighbours", "smell", "last_action"}).network.inputs,
            37);
  EXPECT_EQ(job({"H0"}, "torus", {"cell", "drive"}).network.inputs, 10);
}

TEST(senses, a_list_is_checked_naming_the_entry) {
  auto refused = [](json senses, const std::string& field, const std::string& says) {
    try {
      job({"H0"}, "torus", std::move(senses));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({"cell", "sight"}, "agent.senses[1]", "must be one of");
  refused({"cell", "smell", "smell"}, "agent.senses[2]", "twice");
  refused({"smell"}, "agent.senses", "must hold \"cell\"");
  refused(json::array(), "agent.senses", "non-empty list");
  refused("smell", "agent.senses", "non-empty list");
  refused({"cell", 3}, "agent.senses[1]", "must be one of");
}

TEST(senses, the_canonical_form_keeps_the_senses_in_input_order) {
  const JobConfig c = job({"H0"}, "torus", {"last_action", "cell", "smell"});
  const json j = job_config_to_json(c);
  EXPECT_EQ(j["agent"]["senses"], json({"cell", "smell", "last_action"}));
  EXPECT_EQ(parse_job_config(j).agent.senses, c.agent.senses);
}

// A 3x3 bounded world: home at the start (0, 0), energy east of it. North and west of the start
// are walls, which read as the agent's own cell (home).
TEST(senses, neighbours_read_the_four_cells_a_move_reaches_and_walls_as_here) {
  const JobConfig c = job({"HE0", "000", "00H"}, "bounded", {"cell", "neighbours"});
  const Environment env(c);
  // Inputs 5.. : north (home, energy, full), east, south, west.
  // Hidden 0 = east is a full energy cell; output east = hidden 0; stay = 0.5.
  const auto genes = testing::GenomeBuilder(c.network)
                         .w_in(0, 5 + 3 + 2, 1.0)
                         .w_out(2, 0, 1.0)
                         .b_out(0, 0.5)
                         .genes();
  const LifeRecord r = live_recorded(env, genes);
  ASSERT_GE(r.steps.size(), 3u);
  // Step 1 at (0, 0): north wall = home; east = full energy; south (1, 0) empty; west wall = home.
  EXPECT_EQ(r.steps[0].inputs, (std::vector<double>{1, 0, 0, 1, 1,  //
                                                    1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(r.steps[0].action, Action::east);
  // Step 2 at (0, 1), the energy cell: nothing full to the east, so it stays and eats.
  EXPECT_EQ(r.steps[1].inputs[1], 1.0);
  EXPECT_EQ(r.steps[1].inputs[2], 1.0);
  EXPECT_EQ(std::vector<double>(r.steps[1].inputs.begin() + 5, r.steps[1].inputs.end()),
            (std::vector<double>{0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0}));  // north: itself, full
  EXPECT_EQ(r.steps[1].action, Action::stay);
  EXPECT_EQ(r.steps[1].energy, 1.0);
  // Step 3: its own cell emptied, so north (the wall, itself) reads energy but not full.
  EXPECT_EQ(r.steps[2].inputs[5 + 1], 1.0);
  EXPECT_EQ(r.steps[2].inputs[5 + 2], 0.0);
  // It stays on until maintenance runs out at step 10.
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "maintenance");
  expect_fast_agrees(env, genes, r);

  // On a torus the same start's north is the bottom row's cell (2, 0), west is (0, 2).
  const JobConfig t = job({"HE0", "000", "E0H"}, "torus", {"cell", "neighbours"});
  const LifeRecord rt = live_recorded(Environment(t), genes);
  EXPECT_EQ(std::vector<double>(rt.steps[0].inputs.begin() + 5, rt.steps[0].inputs.end()),
            (std::vector<double>{0, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0}));
}

// A 1x5 torus, home at (0, 0), energy at (0, 4): rows + cols = 6, so a scent is 1 - d / 6.
TEST(senses, smell_falls_with_the_distance_of_the_nearest_cell) {
  const JobConfig c = job({"H000E"}, "torus", {"cell", "smell", "last_action"});
  const Environment env(c);
  // Inputs 5-9: full energy here, N, E, S, W; 10-14: any energy; 15-19: home; 20-24 the last
  // action. Output west = the full-energy scent to the west, east = that to the east, stay 0.9.
  const auto genes = testing::GenomeBuilder(c.network)
                         .w_in(0, 9, 1.0)
                         .w_in(1, 7, 1.0)
                         .w_out(4, 0, 1.0)
                         .w_out(2, 1, 1.0)
                         .b_out(0, 0.9)
                         .genes();
  const LifeRecord r = live_recorded(env, genes);
  ASSERT_EQ(r.input_names.size(), 25u);
  EXPECT_EQ(r.input_names[9], "scent_full_energy_west");
  EXPECT_EQ(r.input_names[20], "last_stay");
  const double d1 = 1 - 1.0 / 6, d2 = 1 - 2.0 / 6;
  // Step 1 at (0, 0): north and south are the cell itself (one row); east (0, 1) is 2 from the
  // energy, west (0, 4) is on it. Nothing was done before.
  const std::vector<double> first = {1,  0,  0,  1,  1,   //
                                     d1, d1, d2, d1, 1,   // full energy
                                     d1, d1, d2, d1, 1,   // any energy
                                     1,  1,  d1, 1,  d1,  // home
                                     0,  0,  0,  0,  0};
  EXPECT_EQ(r.steps[0].inputs, first);
  EXPECT_EQ(r.steps[0].action, Action::west);  // 1 > 0.9 > d2
  // Step 2 on the energy cell: both neighbours 1 away (0.83 < 0.9): it stays and eats; it went
  // west last.
  EXPECT_EQ(r.steps[1].inputs[5], 1.0);
  EXPECT_EQ(r.steps[1].inputs[24], 1.0);
  EXPECT_EQ(r.steps[1].action, Action::stay);
  // Step 3: the only energy cell is empty, so no full energy is smelt anywhere; all energy
  // cells still are; and it stayed last.
  for (int i = 5; i < 10; ++i) EXPECT_EQ(r.steps[2].inputs[std::size_t(i)], 0.0) << i;
  EXPECT_EQ(r.steps[2].inputs[10], 1.0);
  EXPECT_EQ(r.steps[2].inputs[20], 1.0);
  EXPECT_EQ(r.steps[2].inputs[24], 0.0);
  // Full again from step 10 (emptied at 2, delay 7): smelt, but the stay of step 10 does not
  // save maintenance, which runs out then.
  EXPECT_EQ(r.steps[9].inputs[5], 1.0);
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.cause, "maintenance");
  expect_fast_agrees(env, genes, r);
}

// The drive sense points to what the agent needs most: energy (all energy cells) while energy
// is the lower level or as low, else home. A network that goes where the drive points (the five
// drive inputs straight to the five actions, ties to the first) lives for ever in this 1x5 torus:
// west to the energy, eat; maintenance is now lower, so home is smelt: east, stay; energy again:
// west, and it waits on the emptied cell (still an energy cell) until it is full at step 10, eats,
// goes home.
TEST(senses, drive_smells_what_the_agent_needs_most) {
  const JobConfig c = job({"H000E"}, "torus", {"cell", "drive"}, json::object(), 5);
  ASSERT_EQ(c.network.inputs, 10);
  const Environment env(c);
  testing::GenomeBuilder b(c.network);
  for (int p = 0; p < 5; ++p) b.w_in(p, 5 + p, 1.0).w_out(p, p, 1.0);
  const auto genes = b.genes();
  const LifeRecord r = live_recorded(env, genes);
  auto drive = [&](int step) {
    return std::vector<double>(r.steps[std::size_t(step - 1)].inputs.begin() + 5,
                               r.steps[std::size_t(step - 1)].inputs.end());
  };
  // Here, north, east, south, west: which are nearest to what is needed.
  EXPECT_EQ(drive(1), (std::vector<double>{0, 0, 0, 0, 1}));  // a tie: energy, to the west
  EXPECT_EQ(drive(2), (std::vector<double>{1, 1, 0, 1, 0}));  // on it (north, south: itself)
  EXPECT_EQ(drive(3), (std::vector<double>{0, 0, 1, 0, 0}));  // fed: home, to the east
  EXPECT_EQ(drive(4), (std::vector<double>{1, 1, 0, 1, 0}));  // at home, still home
  EXPECT_EQ(drive(5), (std::vector<double>{0, 0, 0, 0, 1}));  // energy again
  std::string actions;
  for (std::size_t k = 0; k < 10; ++k) actions += to_string(r.steps[k].action)[0];
  EXPECT_EQ(actions, "wseswsssss");
  EXPECT_EQ(r.steps[9].energy, 1.0);  // eaten at step 10, when the cell is full again
  EXPECT_EQ(r.life.age, 500);
  EXPECT_EQ(r.cause, "max_age");
  EXPECT_EQ(r.input_names[5], "drive_here");
  expect_fast_agrees(env, genes, r);
}

// A world without homes smells no home; a bounded world measures straight distances.
TEST(senses, smell_of_what_a_world_lacks_is_zero_and_bounded_distances_do_not_wrap) {
  const JobConfig c = job({"E0000", "00000"}, "bounded", {"cell", "smell"});
  const LifeRecord r = live_recorded(Environment(c), testing::GenomeBuilder(c.network).genes());
  // The start (0, 0) is on the energy cell; east (0, 1) is 1 from it; rows + cols = 7.
  EXPECT_EQ(r.steps[0].inputs[5], 1.0);
  EXPECT_EQ(r.steps[0].inputs[7], 1 - 1.0 / 7);
  EXPECT_EQ(r.steps[0].inputs[6], 1.0);  // north is a wall: here
  for (int i = 15; i < 20; ++i) EXPECT_EQ(r.steps[0].inputs[std::size_t(i)], 0.0);
  const JobConfig far = job({"H0000", "0000E"}, "bounded", {"cell", "smell"});
  const LifeRecord rf =
      live_recorded(Environment(far), testing::GenomeBuilder(far.network).genes());
  EXPECT_EQ(rf.steps[0].inputs[5], 1 - 5.0 / 7);  // 1 row and 4 columns: 5, not 2
}

// The records of the paper's agent carry no inputs, so their JSON is what it always was.
TEST(senses, only_records_of_further_senses_name_their_inputs) {
  const JobConfig c = parse_job_config(json::object());
  const LifeRecord r = live_recorded(Environment(c), testing::GenomeBuilder(c.network).genes());
  EXPECT_TRUE(r.input_names.empty());
}

}  // namespace
}  // namespace ala

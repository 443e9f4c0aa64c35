// Several training worlds, test worlds, the world generator and the stochastic settings in the job
// configuration: what they parse to, the canonical form that repeats a run, and one test per
// refusal, each checking the field the error names.
#include <set>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/world/world_generator.hpp"

namespace ala {
namespace {

using nlohmann::json;

JobConfig parse(const char* text) { return parse_job_config(json::parse(text)); }

TEST(world_generator, is_a_pure_function_of_its_numbers) {
  const WorldGenerator g{6, 6, 1, 2, 16, 7};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(generate_layout(g, i), generate_layout(g, i));
  // Layout i does not depend on how many are generated.
  WorldGenerator more = g;
  more.count = 40;
  EXPECT_EQ(generate_layout(more, 3), generate_layout(g, 3));
  // Another seed or another index gives other layouts (all 16 distinct here).
  std::set<std::vector<std::string>> seen;
  for (int i = 0; i < 16; ++i) seen.insert(generate_layout(g, i));
  EXPECT_EQ(seen.size(), 16u);
  WorldGenerator other = g;
  other.seed = 8;
  EXPECT_NE(generate_layout(other, 0), generate_layout(g, 0));
}

TEST(world_generator, places_exactly_the_cells_asked_for) {
  for (const WorldGenerator& g :
       {WorldGenerator{6, 6, 1, 2, 1, 1}, WorldGenerator{16, 16, 3, 9, 1, 2},
        WorldGenerator{2, 3, 2, 4, 1, 3}, WorldGenerator{1, 9, 1, 1, 1, 4}}) {
    for (int i = 0; i < 20; ++i) {
      const auto layout = generate_layout(g, i);
      ASSERT_EQ(int(layout.size()), g.rows);
      int homes = 0, energy = 0;
      for (const auto& row : layout) {
        ASSERT_EQ(int(row.size()), g.cols);
        for (char c : row) {
          homes += c == 'H';
          energy += c == 'E';
          EXPECT_TRUE(c == 'H' || c == 'E' || c == '0');
        }
      }
      EXPECT_EQ(homes, g.homes);
      EXPECT_EQ(energy, g.energy);
    }
  }
}

TEST(world_generator, pinned_layouts) {
  // The generator is part of a job's record: a change would change what a stored job means.
  using Layout = std::vector<std::string>;
  EXPECT_EQ(generate_layout({4, 4, 1, 2, 2, 7}, 0), (Layout{"E000", "0H00", "0000", "0E00"}));
  EXPECT_EQ(generate_layout({4, 4, 1, 2, 2, 7}, 1), (Layout{"00E0", "0000", "0000", "E00H"}));
  EXPECT_EQ(generate_layout({6, 6, 1, 2, 1, 7}, 0),
            (Layout{"000000", "0000H0", "000000", "000000", "00EE00", "000000"}));
  const JobConfig c = parse(R"({"worlds": [{"generate": {"rows": 4, "cols": 4, "homes": 1,
                                "energy": 2, "count": 2, "seed": 7}}]})");
  ASSERT_EQ(c.worlds.size(), 2u);
  EXPECT_EQ(c.worlds[0].layout, generate_layout({4, 4, 1, 2, 1, 7}, 0));
  EXPECT_EQ(c.worlds[1].layout, generate_layout({4, 4, 1, 2, 1, 7}, 1));
  EXPECT_EQ(c.worlds[1].start, (std::pair{3, 3}));  // its first home cell
}

TEST(worlds_config, a_list_of_worlds_and_generators_expands_in_order) {
  const JobConfig c = parse(R"({
    "worlds": [{"layout": ["H0", "0E"], "start": [1, 0], "energy_regrowth_delay": 3},
               {"generate": {"rows": 16, "cols": 16, "homes": 2, "energy": 5, "count": 3,
                             "seed": 9}, "topology": "bounded", "energy_per_cell": 0.5}],
    "test_worlds": [{"generate": {"count": 4}}],
    "fitness": {"aggregate": "min"}, "episodes": 3,
    "agent": {"slip_probability": 0.1}})");
  ASSERT_EQ(c.worlds.size(), 4u);
  EXPECT_EQ(c.worlds[0].layout, (std::vector<std::string>{"H0", "0E"}));
  EXPECT_EQ(c.worlds[0].energy_regrowth_delay, 3);
  EXPECT_EQ(c.worlds[0].start, (std::pair{1, 0}));
  EXPECT_EQ(c.world.layout, c.worlds[0].layout);  // `world` mirrors the first training world
  for (int i = 1; i < 4; ++i) {
    const WorldConfig& w = c.worlds[std::size_t(i)];
    EXPECT_EQ(w.layout, generate_layout({16, 16, 2, 5, 3, 9}, i - 1));
    EXPECT_EQ(w.topology, Topology::bounded);
    EXPECT_EQ(w.energy_per_cell, 0.5);
    // A generated world starts on its first home cell in reading order.
    ASSERT_TRUE(w.start);
    EXPECT_EQ(w.layout[std::size_t(w.start->first)][std::size_t(w.start->second)], 'H');
    for (int r = 0; r < 16; ++r)
      for (int col = 0; col < 16; ++col)
        if (r * 16 + col < w.start->first * 16 + w.start->second) {
          EXPECT_NE(w.layout[std::size_t(r)][std::size_t(col)], 'H');
        }
  }
  ASSERT_EQ(c.test_worlds.size(), 4u);  // generator defaults: 6x6, 1 home, 2 energy, seed 1
  EXPECT_EQ(c.test_worlds[2].layout, generate_layout({6, 6, 1, 2, 4, 1}, 2));
  EXPECT_EQ(c.aggregate, Aggregate::min);
  EXPECT_EQ(c.episodes, 3);
  EXPECT_EQ(c.agent.slip_probability, 0.1);
  EXPECT_EQ(lives_per_genome(c), 12);
  EXPECT_EQ(fitness_scale(c), 1);  // min: the score is an age
  EXPECT_EQ(solved_score(c), 500);
}

TEST(worlds_config, agent_start_overrides_the_first_home_but_not_a_world_start) {
  const JobConfig c = parse(R"({"agent": {"start": [2, 3]},
    "worlds": [{"generate": {"rows": 5, "cols": 5, "count": 2}}, {"layout": ["H00"], "start": [0, 1]}]})");
  EXPECT_EQ(c.worlds[0].start, (std::pair{2, 3}));
  EXPECT_EQ(c.worlds[1].start, (std::pair{2, 3}));
  EXPECT_EQ(c.worlds[2].start, (std::pair{0, 1}));
  EXPECT_EQ(fitness_scale(c), 3);
  EXPECT_EQ(solved_score(c), 1500);
}

TEST(worlds_config, canonical_form_shows_the_layouts_and_repeats_the_job) {
  const JobConfig c = parse(R"({"worlds": [{"generate": {"count": 3, "seed": 5}}],
    "test_worlds": [{"generate": {"rows": 10, "cols": 10, "count": 2, "seed": 6}}],
    "agent": {"start": "random", "slip_probability": 0.05}, "episodes": 2})");
  const json j = job_config_to_json(c);
  ASSERT_EQ(j["worlds"].size(), 3u);
  EXPECT_EQ(j["worlds"][1]["layout"], json(generate_layout({6, 6, 1, 2, 3, 5}, 1)));
  EXPECT_FALSE(j["worlds"][1].contains("generate"));
  EXPECT_EQ(j["test_worlds"].size(), 2u);
  EXPECT_EQ(j["agent"]["start"], "random");
  EXPECT_EQ(j["agent"]["slip_probability"], 0.05);
  EXPECT_EQ(j["episodes"], 2);
  EXPECT_EQ(j["fitness"]["aggregate"], "mean");
  EXPECT_FALSE(j.contains("world"));
  EXPECT_EQ(job_config_to_json(parse_job_config(j)), j);

  const JobConfig fixed = parse(R"({"worlds": [{"generate": {"count": 2, "seed": 5}}]})");
  const json jf = job_config_to_json(fixed);
  EXPECT_EQ(jf["worlds"][0]["start"],
            json(std::vector<int>{fixed.worlds[0].start->first, fixed.worlds[0].start->second}));
  const JobConfig again = parse_job_config(jf);
  EXPECT_EQ(again.worlds[1].start, fixed.worlds[1].start);
  EXPECT_EQ(job_config_to_json(again), jf);
}

TEST(worlds_config, a_job_without_the_new_settings_keeps_its_old_canonical_form) {
  const json j = job_config_to_json(parse_job_config(json::object()));
  EXPECT_EQ(j.size(), 8u);  // name, seed, runs, stop_when_solved, world, agent, network, ga
  for (const char* key : {"worlds", "test_worlds", "fitness", "episodes"})
    EXPECT_FALSE(j.contains(key));
  EXPECT_FALSE(j["agent"].contains("slip_probability"));
  EXPECT_FALSE(j["world"].contains("start"));
}

struct Refusal {
  const char* name;
  const char* config;
  const char* field;
};

class worlds_refusals : public ::testing::TestWithParam<Refusal> {};

TEST_P(worlds_refusals, name_the_field) {
  const Refusal& r = GetParam();
  try {
    parse_job_config(json::parse(r.config));
    FAIL() << "accepted " << r.config;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), r.field) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    all, worlds_refusals,
    ::testing::Values(
        Refusal{"world_and_worlds", R"({"world": {}, "worlds": [{"layout": ["H"]}]})", "worlds"},
        Refusal{"empty_list", R"({"worlds": []})", "worlds"},
        Refusal{"not_a_list", R"({"test_worlds": {"layout": ["H"]}})", "test_worlds"},
        Refusal{"no_layout", R"({"worlds": [{"topology": "torus"}]})", "worlds[0].layout"},
        Refusal{"bad_cell", R"({"worlds": [{"layout": ["H"]}, {"layout": ["HX"]}]})",
                "worlds[1].layout[0]"},
        Refusal{"unknown_world_field", R"({"worlds": [{"layout": ["H"], "colour": 1}]})",
                "worlds[0].colour"},
        Refusal{"start_outside", R"({"worlds": [{"layout": ["H0"], "start": [1, 0]}]})",
                "worlds[0].start"},
        Refusal{"layout_with_generate", R"({"worlds": [{"generate": {}, "layout": ["H"]}]})",
                "worlds[0].layout"},
        Refusal{"start_with_generate", R"({"worlds": [{"generate": {}, "start": [0, 0]}]})",
                "worlds[0].start"},
        Refusal{"too_many_cells",
                R"({"worlds": [{"generate": {"rows": 2, "cols": 2, "homes": 2, "energy": 3}}]})",
                "worlds[0].generate.energy"},
        Refusal{"no_home", R"({"worlds": [{"generate": {"homes": 0}}]})",
                "worlds[0].generate.homes"},
        Refusal{"no_energy", R"({"test_worlds": [{"generate": {"energy": 0}}]})",
                "test_worlds[0].generate.energy"},
        Refusal{"too_large", R"({"worlds": [{"generate": {"rows": 65}}]})",
                "worlds[0].generate.rows"},
        Refusal{"too_many_worlds", R"({"worlds": [{"generate": {"count": 1001}}]})",
                "worlds[0].generate.count"},
        Refusal{"too_many_in_sum",
                R"({"worlds": [{"generate": {"count": 600}}, {"generate": {"count": 600}}]})",
                "worlds[1].generate.count"},
        Refusal{"unknown_generator_field", R"({"worlds": [{"generate": {"walls": 3}}]})",
                "worlds[0].generate.walls"},
        Refusal{"negative_seed", R"({"worlds": [{"generate": {"seed": -1}}]})",
                "worlds[0].generate.seed"},
        Refusal{"aggregate", R"({"fitness": {"aggregate": "max"}})", "fitness.aggregate"},
        Refusal{"fitness_field", R"({"fitness": {"kind": "mean"}})", "fitness.kind"},
        Refusal{"episodes_zero", R"({"episodes": 0})", "episodes"},
        Refusal{"score_overflows",
                R"({"episodes": 1000, "agent": {"max_age": 100000},
                    "worlds": [{"generate": {"count": 30}}]})",
                "episodes"},
        Refusal{"slip", R"({"agent": {"slip_probability": 1.5}})", "agent.slip_probability"},
        Refusal{"start_word", R"({"agent": {"start": "anywhere"}})", "agent.start"},
        Refusal{"random_without_empty_cell", R"({"agent": {"start": "random"},
                "worlds": [{"layout": ["H0"]}, {"layout": ["HE"]}]})",
                "agent.start"},
        Refusal{"random_in_full_world",
                R"({"agent": {"start": "random"}, "world": {"layout": ["HE"]}})", "agent.start"},
        Refusal{"agent_start_outside_a_list_world",
                R"({"agent": {"start": [3, 0]}, "worlds": [{"generate": {"rows": 3, "cols": 3}}]})",
                "agent.start"}),
    [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace ala

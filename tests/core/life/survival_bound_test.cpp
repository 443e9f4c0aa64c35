// The ceiling searches (survival_bound.hpp) on worlds whose answer is known by hand.
#include <algorithm>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/life/survival_bound.hpp"

namespace ala {
namespace {

WorldConfig world(std::vector<std::string> layout, Topology t = Topology::torus) {
  WorldConfig w;
  w.layout = std::move(layout);
  w.topology = t;
  w.start = std::pair{0, 0};
  return w;
}

// The paper's costs: both levels last 9 moves. From home, energy d cells away is reached, eaten
// (a stay) and left for home, which is reached on move 2d + 1 and stayed on: alive only if
// 2d + 1 <= 9, so d <= 4.
TEST(survival_bound, energy_four_cells_from_home_can_be_lived_with_for_ever_five_cannot) {
  const AgentConfig a;
  const SurvivalVerdict four = can_survive(world({"H000E0000"}), a);  // d = 4 on this torus
  EXPECT_TRUE(four.decided);
  EXPECT_TRUE(four.survivable);
  EXPECT_TRUE(four.for_ever);
  const SurvivalVerdict five = can_survive(world({"H0000E00000"}), a);  // d = 5
  EXPECT_TRUE(five.decided);
  EXPECT_FALSE(five.survivable);
  EXPECT_FALSE(five.for_ever);
  EXPECT_GT(five.states, 10u);
  // No energy at all: 10 steps, whatever the agent does.
  EXPECT_FALSE(can_survive(world({"H000"}), a).survivable);
}

TEST(survival_bound, the_papers_world_can_be_lived_in_for_ever) {
  const JobConfig c;
  WorldConfig w = c.world;
  w.start = std::pair{0, 0};
  EXPECT_TRUE(can_survive(w, c.agent).for_ever);
}

// A short max_age is survivable without food; the bound counts lives alive after max_age steps.
TEST(survival_bound, a_life_shorter_than_the_reserves_needs_no_food) {
  AgentConfig a;
  a.max_age = 9;
  const SurvivalVerdict v = can_survive(world({"H000"}), a);
  EXPECT_TRUE(v.survivable);
  EXPECT_FALSE(v.for_ever);
  a.max_age = 10;  // the tenth step empties both levels
  EXPECT_FALSE(can_survive(world({"H000"}), a).survivable);
}

// A bounded world: a wall does not shorten the way.
TEST(survival_bound, bounded_worlds_measure_straight_distances) {
  const AgentConfig a;
  EXPECT_TRUE(can_survive(world({"H000E0000"}, Topology::bounded), a).survivable);
  EXPECT_FALSE(can_survive(world({"H0000E"}, Topology::bounded), a).survivable);
  EXPECT_TRUE(can_survive(world({"H0000E"}, Topology::torus), a).survivable);  // 1 step round
}

// A 1x9 torus, home at 0 and one energy cell at 1..8: eight worlds. Known, each is survivable
// when the cell is at most 4 from home: all eight. Blind, the agent finds the cell only by
// stepping on it, and must still get home in time: going east it meets cells 1, 2, 3, 4 on moves
// 1-4, and from cell k (eaten on step k + 1) home is k moves back by step 2k + 1 <= 9. Cells
// west of home (5..8 are 4..1 to the west) could be found on a second leg only after coming home:
// home by step 2j + 1 after a leg of j, and then the second leg's cells die of energy. The
// search finds the best path; an agent with the paper's senses cannot do better.
TEST(survival_bound, the_blind_bound_follows_one_path_and_knows_what_it_found) {
  std::vector<WorldConfig> worlds;
  for (int k = 1; k <= 8; ++k) {
    std::string row = "H00000000";
    row[std::size_t(k)] = 'E';
    worlds.push_back(world({row}));
  }
  const AgentConfig a;
  int known = 0;
  for (const WorldConfig& w : worlds) known += can_survive(w, a).survivable;
  EXPECT_EQ(known, 8);
  const BlindBound b = blind_bound(worlds, a);
  EXPECT_TRUE(b.decided);
  EXPECT_EQ(b.worlds, 8);
  EXPECT_LT(b.survivable, 8);
  EXPECT_GE(b.survivable, 4);  // east four cells: found in time, home in time
  ASSERT_FALSE(b.path.empty());
  // Where the world lies on the torus does not matter: the agent cannot sense it. The same
  // worlds rolled so that home and start sit elsewhere give the same bound.
  std::vector<WorldConfig> rolled;
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    WorldConfig w = worlds[i];
    const int by = int(i % 9);
    std::string& row = w.layout[0];
    std::rotate(row.begin(), row.begin() + (9 - by) % 9, row.end());
    w.start = std::pair{0, by};
    ASSERT_EQ(row[std::size_t(by)], 'H');
    rolled.push_back(w);
  }
  EXPECT_EQ(blind_bound(rolled, a).survivable, b.survivable);
  // One world alone: the agent knows it from the start.
  const BlindBound one = blind_bound({worlds[4]}, a);
  EXPECT_EQ(one.survivable, 1);
}

}  // namespace
}  // namespace ala

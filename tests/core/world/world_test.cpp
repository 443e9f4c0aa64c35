#include <gtest/gtest.h>

#include "ala/world/world.hpp"

namespace ala {
namespace {

TEST(world_construction, reads_cells_and_numbers_energy_cells_in_row_order) {
  const World w(WorldConfig{});  // "H000", "0000", "000E", "0E00"
  EXPECT_EQ(w.rows(), 4);
  EXPECT_EQ(w.cols(), 4);
  EXPECT_EQ(w.cell(0, 0), Cell::home);
  EXPECT_EQ(w.cell(2, 3), Cell::energy);
  EXPECT_EQ(w.cell(1, 1), Cell::empty);
  EXPECT_EQ(w.energy_cells(), 2);
  EXPECT_EQ(w.energy_index(2, 3), 0);
  EXPECT_EQ(w.energy_index(3, 1), 1);
  EXPECT_EQ(w.energy_index(0, 0), -1);
}

TEST(world_construction, dot_is_an_empty_cell) {
  WorldConfig c;
  c.layout = {"H.", ".E"};
  const World w(c);
  EXPECT_EQ(w.cell(0, 1), Cell::empty);
  EXPECT_EQ(w.cell(1, 1), Cell::energy);
}

TEST(world_moves, torus_wraps_on_every_edge) {
  const World w(WorldConfig{});
  int r = 0, c = 0;
  w.move(Action::north, r, c);
  EXPECT_EQ(r, 3);
  w.move(Action::south, r, c);
  EXPECT_EQ(r, 0);
  w.move(Action::west, r, c);
  EXPECT_EQ(c, 3);
  w.move(Action::east, r, c);
  EXPECT_EQ(c, 0);
  w.move(Action::stay, r, c);
  EXPECT_EQ(r, 0);
  EXPECT_EQ(c, 0);
}

TEST(world_moves, bounded_edge_leaves_the_agent_in_place) {
  WorldConfig cfg;
  cfg.topology = Topology::bounded;
  const World w(cfg);
  int r = 0, c = 0;
  w.move(Action::north, r, c);
  w.move(Action::west, r, c);
  EXPECT_EQ(r, 0);
  EXPECT_EQ(c, 0);
  w.move(Action::south, r, c);
  w.move(Action::east, r, c);
  EXPECT_EQ(r, 1);
  EXPECT_EQ(c, 1);
  r = 3, c = 3;
  w.move(Action::south, r, c);
  w.move(Action::east, r, c);
  EXPECT_EQ(r, 3);
  EXPECT_EQ(c, 3);
}

}  // namespace
}  // namespace ala

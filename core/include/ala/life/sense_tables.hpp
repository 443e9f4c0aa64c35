// SenseTables hold what the further senses (senses.hpp) of one world read that never changes
// during a life: where each move leads, each cell's distance to every energy cell, the nearest
// energy cell, home and variable cell, and the scents those distances give. The fast evaluator
// reads them every step; an Environment builds them once per world (not once per chunk of
// genomes), and only with further senses. Plain values; thread-safe to share.
#pragma once

#include <vector>

#include "ala/world/world.hpp"

namespace ala {

struct SenseTables {
  SenseTables() = default;
  // `variables`: the agent's further variables (agent.variables), for the drive sense.
  SenseTables(const World& w, int variables);

  // probe[cell * 4 + d]: the cell a move north, east, south, west (d = 0..3) reaches.
  std::vector<int> probe;
  // The cell of each energy cell, in World::energy_indices() order.
  std::vector<int> energy_cell;
  // energy_cell_distance[cell * energy_cells + e]: World::distance from cell to energy cell e.
  std::vector<int> energy_cell_distance;
  // scent_of[d] = scent(d, rows, cols) for every distance d a world of this size can have.
  std::vector<double> scent_of;
  // Per cell the distance (-1: none) to the nearest energy cell, home, and cell of variable v
  // ([v * cells + cell]), found by a breadth-first search over the topology's moves from every
  // such cell at once; and the scents of all energy cells and of home on each cell.
  std::vector<int> energy_distance, home_distance, variable_distance;
  std::vector<double> energy_scent, home_scent;
  // The drive sense for each cell and driving level (0 energy, 1 maintenance, 2 + v variable
  // v): bit d set for each of the cell and its neighbours (d = 0 the cell, 1..4 north, east,
  // south, west) that is nearest among the five to a cell of that level's kind;
  // drive_flags[cell * (2 + variables) + level].
  std::vector<unsigned char> drive_flags;
  // With at most kMaskedEnergyCells energy cells: the scent of the nearest full energy cell on
  // the cell and each neighbour (as above), for each set of full energy cells (bit e set: energy
  // cell e is full); full_scent[(cell << energy_cells) + full) * 5 + d]. Empty with more.
  // Rows of 8 doubles (5 used), so that the fast evaluator loads them a block at a time.
  static constexpr int kMaskedEnergyCells = 4;
  std::vector<double> full_scent;
  // With full_scent only: the neighbours sense's 12 inputs as bits, in input order (bit 3d,
  // 3d + 1, 3d + 2 for neighbour d = 0..3: home, energy, full energy), for each cell and set of
  // full energy cells: neighbour_bits[(cell << energy_cells) + full].
  std::vector<unsigned short> neighbour_bits;
  // static_scent[cell * 16 + k]: the scent of all energy cells (k = 0..4) and of home (5..9)
  // on the cell and each neighbour (rows of 16, the rest 0).
  std::vector<double> static_scent;
};

}  // namespace ala

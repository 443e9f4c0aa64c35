// World is the grid the agent lives in (SPEC section 1), compiled from a WorldConfig into flat
// arrays the step loop can read cheaply: the kind of every cell, and for energy cells their
// index into the per-life table of regrowth timers. Immutable once built; thread-safe to share.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/config.hpp"

namespace ala {

enum class Cell : std::uint8_t { empty, home, energy };

enum class Action : int { stay = 0, north = 1, east = 2, south = 3, west = 4 };
const char* to_string(Action a);

class World {
 public:
  // REQUIRES: `w` passed parse_job_config's checks.
  explicit World(const WorldConfig& w);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Topology topology() const { return topology_; }
  Cell cell(int row, int col) const { return cells_[index(row, col)]; }
  // Index of the energy cell at (row, col) among all energy cells, or -1.
  int energy_index(int row, int col) const { return energy_index_[index(row, col)]; }
  int energy_cells() const { return energy_cells_; }
  // Row-major views of the grid, for the fast evaluator's step loop.
  const Cell* cells() const { return cells_.data(); }
  const int* energy_indices() const { return energy_index_.data(); }

  // Where a move from (row, col) lands under the topology. A stay returns the same cell; a move
  // into a bounded edge leaves the agent where it is.
  void move(Action a, int& row, int& col) const;

 private:
  int index(int row, int col) const { return row * cols_ + col; }

  int rows_;
  int cols_;
  Topology topology_;
  int energy_cells_ = 0;
  std::vector<Cell> cells_;
  std::vector<int> energy_index_;
};

}  // namespace ala

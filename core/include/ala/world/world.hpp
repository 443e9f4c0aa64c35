// World is the grid the agent lives in (SPEC section 1), compiled from a WorldConfig into flat
// arrays the step loop can read cheaply: the kind of every cell, and for energy cells their
// index into the per-life table of regrowth timers; the cells of further variables
// (agent.variables) likewise, with their variable and their index into a table of their own.
// Immutable once built; thread-safe to share.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ala/agent/variable_config.hpp"
#include "ala/world/world_config.hpp"

namespace ala {

enum class Cell : std::uint8_t { empty, home, energy, variable };

enum class Action : int { stay = 0, north = 1, east = 2, south = 3, west = 4 };
const char* to_string(Action a);

class World {
 public:
  // REQUIRES: `w` passed parse_job_config's checks with these further variables.
  explicit World(const WorldConfig& w, std::span<const VariableConfig> variables = {});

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
  // The further variable whose cell (row, col) is, or -1; and the cell's index among all cells
  // of further variables (its regrowth timer), or -1.
  int variable(int row, int col) const { return variable_[index(row, col)]; }
  int variable_slot(int row, int col) const { return variable_slot_[index(row, col)]; }
  int variable_cells() const { return variable_cells_; }
  const int* variables() const { return variable_.data(); }
  const int* variable_slots() const { return variable_slot_.data(); }

  // Where a move from (row, col) lands under the topology. A stay returns the same cell; a move
  // into a bounded edge leaves the agent where it is.
  void move(Action a, int& row, int& col) const;
  // The number of steps between two cells under the topology (moves only, no walls inside):
  // the Manhattan distance, on a torus the shorter way round in each direction.
  int distance(int row, int col, int to_row, int to_col) const;

 private:
  int index(int row, int col) const { return row * cols_ + col; }

  int rows_;
  int cols_;
  Topology topology_;
  int energy_cells_ = 0;
  int variable_cells_ = 0;
  std::vector<Cell> cells_;
  std::vector<int> energy_index_;
  std::vector<int> variable_;
  std::vector<int> variable_slot_;
};

}  // namespace ala

#include "ala/world/world.hpp"

namespace ala {

World::World(const WorldConfig& w, std::span<const VariableConfig> variables)
    : rows_(int(w.layout.size())), cols_(int(w.layout.front().size())), topology_(w.topology) {
  cells_.reserve(std::size_t(rows_) * cols_);
  energy_index_.reserve(cells_.capacity());
  for (const auto& row : w.layout) {
    for (char c : row) {
      int v = -1;
      for (std::size_t k = 0; k < variables.size() && v < 0; ++k)
        if (variables[k].cell == c) v = int(k);
      const Cell cell = c == 'H'   ? Cell::home
                        : c == 'E' ? Cell::energy
                        : v >= 0   ? Cell::variable
                                   : Cell::empty;
      cells_.push_back(cell);
      energy_index_.push_back(cell == Cell::energy ? energy_cells_++ : -1);
      variable_.push_back(v);
      variable_slot_.push_back(v >= 0 ? variable_cells_++ : -1);
    }
  }
}

void World::move(Action a, int& row, int& col) const {
  int r = row, c = col;
  switch (a) {
    case Action::stay:
      return;
    case Action::north:
      --r;
      break;
    case Action::east:
      ++c;
      break;
    case Action::south:
      ++r;
      break;
    case Action::west:
      --c;
      break;
  }
  if (topology_ == Topology::torus) {
    row = (r + rows_) % rows_;
    col = (c + cols_) % cols_;
  } else if (r >= 0 && r < rows_ && c >= 0 && c < cols_) {
    row = r;
    col = c;
  }
}

int World::distance(int row, int col, int to_row, int to_col) const {
  int dr = row > to_row ? row - to_row : to_row - row;
  int dc = col > to_col ? col - to_col : to_col - col;
  if (topology_ == Topology::torus) {
    dr = dr < rows_ - dr ? dr : rows_ - dr;
    dc = dc < cols_ - dc ? dc : cols_ - dc;
  }
  return dr + dc;
}

const char* to_string(Action a) {
  static constexpr const char* kNames[] = {"stay", "north", "east", "south", "west"};
  return kNames[int(a)];
}

}  // namespace ala

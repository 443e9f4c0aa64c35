// WorldGenerator describes a family of random grid worlds: `count` layouts of rows x cols cells
// with `homes` home cells and `energy` energy cells each (and cells of further variables), placed
// uniformly at random. Layout i is a pure function of (rows, cols, homes, energy, seed, i), so a
// job that names a generator can be repeated exactly, and layout i does not depend on count. Plain
// values; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ala {

struct WorldGenerator {
  int rows = 6;
  int cols = 6;
  int homes = 1;
  int energy = 2;
  int count = 1;
  std::uint64_t seed = 1;
};

// Cells of further variables (agent.variables) in a generated world: a letter and how many.
using VariableCells = std::vector<std::pair<char, int>>;

// Layout `index` of the family, as rows of '0', 'H', 'E' and the variables' letters. The
// variables' cells are drawn after the homes and energy cells, which therefore land where they
// would without them.
// REQUIRES: 1 <= rows, cols; homes + energy + the variables' cells <= rows * cols.
std::vector<std::string> generate_layout(const WorldGenerator& g, int index,
                                         const VariableCells& variables = {});

}  // namespace ala

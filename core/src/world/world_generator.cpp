#include "ala/world/world_generator.hpp"

#include <numeric>
#include <utility>

#include "ala/random/random.hpp"

namespace ala {

std::vector<std::string> generate_layout(const WorldGenerator& g, int index,
                                         const VariableCells& variables) {
  // Its own generator per layout (seed and index mixed), so layout i is the same in any count.
  Random rng(Random::mix(Random::mix(g.seed, std::uint64_t(index)),
                         std::uint64_t(g.rows) << 40 | std::uint64_t(g.cols) << 20 |
                             std::uint64_t(g.homes) << 10 | std::uint64_t(g.energy)));
  const int cells = g.rows * g.cols;
  std::vector<int> order(static_cast<std::size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::string> layout(std::size_t(g.rows), std::string(std::size_t(g.cols), '0'));
  // A partial Fisher-Yates shuffle draws the homes first, then the energy cells, then each
  // variable's cells in turn.
  std::vector<char> letters(std::size_t(g.homes), 'H');
  letters.insert(letters.end(), std::size_t(g.energy), 'E');
  for (const auto& [letter, n] : variables) letters.insert(letters.end(), std::size_t(n), letter);
  for (int k = 0; k < int(letters.size()); ++k) {
    const int j = k + int(rng.below(std::uint32_t(cells - k)));
    std::swap(order[std::size_t(k)], order[std::size_t(j)]);
    const int cell = order[std::size_t(k)];
    layout[std::size_t(cell / g.cols)][std::size_t(cell % g.cols)] = letters[std::size_t(k)];
  }
  return layout;
}

}  // namespace ala

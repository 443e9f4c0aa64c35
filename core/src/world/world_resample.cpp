#include "ala/world/world_resample.hpp"

#include "ala/random/random.hpp"
#include "ala/world/world_config.hpp"

namespace ala {
namespace {

// Draws a layout may skip before one is taken whatever it repeats (a family too small to hold
// a layout that is no held-out task).
constexpr int kMaxSkips = 1000;

std::pair<int, int> first_home(const std::vector<std::string>& layout) {
  for (std::size_t r = 0; r < layout.size(); ++r)
    for (std::size_t c = 0; c < layout[r].size(); ++c)
      if (layout[r][c] == 'H') return {int(r), int(c)};
  return {0, 0};
}

}  // namespace

std::string task_key(const WorldConfig& w) {
  const int rows = int(w.layout.size()), cols = int(w.layout.front().size());
  const auto [sr, sc] = w.start.value_or(std::pair{0, 0});
  std::string key = w.topology == Topology::torus
                        ? "torus"
                        : "bounded " + std::to_string(sr) + "," + std::to_string(sc);
  const bool shift = w.topology == Topology::torus;
  for (int r = 0; r < rows; ++r) {
    key += '/';
    for (int c = 0; c < cols; ++c) {
      const int rr = shift ? (r + sr) % rows : r, cc = shift ? (c + sc) % cols : c;
      const char ch = w.layout[std::size_t(rr)][std::size_t(cc)];
      key += ch == '.' ? '0' : ch;
    }
  }
  // The rules make the task too.
  key += ' ' + std::to_string(w.energy_per_cell) + ' ' + std::to_string(w.maintenance_per_home) +
         ' ' + std::to_string(w.energy_regrowth_delay);
  return key;
}

WorldConfig draw_world(const WorldConfig& w, const WorldResample& r, std::uint64_t run_seed,
                       int draw, const std::set<std::string>& held_out) {
  WorldGenerator g = r.generator;
  if (draw > 0) g.seed = Random::mix(Random::mix(r.generator.seed, run_seed), std::uint64_t(draw));
  WorldConfig out = w;
  for (int skip = 0;; ++skip) {
    // Skipped layouts are replaced by later layouts of the same draw's family.
    out.layout = generate_layout(g, r.index + skip * g.count, r.variables);
    out.start = r.start.value_or(first_home(out.layout));
    if (skip == kMaxSkips || held_out.empty() || !held_out.count(task_key(out))) return out;
  }
}

}  // namespace ala

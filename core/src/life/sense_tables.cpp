// SenseTables (sense_tables.hpp): built once per world.
#include "ala/life/sense_tables.hpp"

#include "ala/agent/senses.hpp"

namespace ala {
namespace {

// Breadth-first distances over the moves in `probe` from every cell where `is` holds.
template <class Is>
std::vector<int> distances(const World& w, const std::vector<int>& probe, Is is) {
  const int n = w.rows() * w.cols();
  std::vector<int> d(std::size_t(n), -1), queue;
  for (int c = 0; c < n; ++c)
    if (is(c)) {
      d[std::size_t(c)] = 0;
      queue.push_back(c);
    }
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      const int to = probe[std::size_t(queue[q]) * 4 + std::size_t(k)];
      if (d[std::size_t(to)] < 0) {
        d[std::size_t(to)] = d[std::size_t(queue[q])] + 1;
        queue.push_back(to);
      }
    }
  return d;
}

}  // namespace

SenseTables::SenseTables(const World& w, int variables) {
  const int n = w.rows() * w.cols();
  probe.resize(std::size_t(n) * 4);
  for (int c = 0; c < n; ++c)
    for (int d = 0; d < 4; ++d) {
      int r = c / w.cols(), col = c % w.cols();
      w.move(Action(d + 1), r, col);
      probe[std::size_t(c) * 4 + std::size_t(d)] = r * w.cols() + col;
    }
  energy_cell.resize(std::size_t(w.energy_cells()));
  for (int c = 0; c < n; ++c)
    if (w.cells()[c] == Cell::energy) energy_cell[std::size_t(w.energy_indices()[c])] = c;
  energy_cell_distance.reserve(std::size_t(n) * energy_cell.size());
  for (int c = 0; c < n; ++c)
    for (const int to : energy_cell)
      energy_cell_distance.push_back(
          w.distance(c / w.cols(), c % w.cols(), to / w.cols(), to % w.cols()));
  for (int d = 0; d <= w.rows() + w.cols(); ++d) scent_of.push_back(scent(d, w.rows(), w.cols()));
  energy_distance = distances(w, probe, [&](int c) { return w.cells()[c] == Cell::energy; });
  home_distance = distances(w, probe, [&](int c) { return w.cells()[c] == Cell::home; });
  for (int v = 0; v < variables; ++v) {
    const std::vector<int> one = distances(w, probe, [&](int c) { return w.variables()[c] == v; });
    variable_distance.insert(variable_distance.end(), one.begin(), one.end());
  }
  for (int d : energy_distance) energy_scent.push_back(scent(d, w.rows(), w.cols()));
  for (int d : home_distance) home_scent.push_back(scent(d, w.rows(), w.cols()));

  // The five cells a sense reads on cell c: c itself, then its neighbours.
  auto probes = [&](int c, int d) {
    return d == 0 ? c : probe[std::size_t(c) * 4 + std::size_t(d - 1)];
  };
  const int levels = 2 + variables;
  drive_flags.resize(std::size_t(n) * std::size_t(levels));
  for (int c = 0; c < n; ++c)
    for (int level = 0; level < levels; ++level) {
      const int* table = level == 0   ? energy_distance.data()
                         : level == 1 ? home_distance.data()
                                      : variable_distance.data() + (level - 2) * n;
      int least = -1;
      for (int d = 0; d < 5; ++d) {
        const int at = table[probes(c, d)];
        if (at >= 0 && (least < 0 || at < least)) least = at;
      }
      unsigned char bits = 0;
      for (int d = 0; d < 5; ++d)
        if (least >= 0 && table[probes(c, d)] == least)
          bits = static_cast<unsigned char>(bits | 1u << d);
      drive_flags[std::size_t(c * levels + level)] = bits;
    }

  const int E = int(energy_cell.size());
  if (E <= kMaskedEnergyCells) {
    const int masks = 1 << E;
    full_scent.assign(std::size_t(n) * std::size_t(masks) * 8, 0.0);
    for (int c = 0; c < n; ++c)
      for (int full = 0; full < masks; ++full)
        for (int d = 0; d < 5; ++d) {
          const int at = probes(c, d);
          int best = -1;
          for (int e = 0; e < E; ++e) {
            if (!((full >> e) & 1)) continue;
            const int to = energy_cell_distance[std::size_t(at * E + e)];
            if (best < 0 || to < best) best = to;
          }
          full_scent[(std::size_t(c * masks + full)) * 8 + std::size_t(d)] =
              scent(best, w.rows(), w.cols());
        }
    neighbour_bits.resize(std::size_t(n) * std::size_t(masks));
    for (int c = 0; c < n; ++c)
      for (int full = 0; full < masks; ++full) {
        unsigned bits = 0;
        for (int d = 0; d < 4; ++d) {
          const int at = probes(c, d + 1);
          const int e = w.energy_indices()[at];
          if (w.cells()[at] == Cell::home) bits |= 1u << (3 * d);
          if (e >= 0) bits |= 1u << (3 * d + 1);
          if (e >= 0 && ((full >> e) & 1)) bits |= 1u << (3 * d + 2);
        }
        neighbour_bits[std::size_t(c * masks + full)] = static_cast<unsigned short>(bits);
      }
  }
  static_scent.assign(std::size_t(n) * 16, 0.0);
  for (int c = 0; c < n; ++c)
    for (int d = 0; d < 5; ++d) {
      static_scent[std::size_t(c) * 16 + std::size_t(d)] = energy_scent[std::size_t(probes(c, d))];
      static_scent[std::size_t(c) * 16 + 5 + std::size_t(d)] =
          home_scent[std::size_t(probes(c, d))];
    }
}

}  // namespace ala

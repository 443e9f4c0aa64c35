// WorldConfig is one world of a job's configuration (SPEC section 1): its layout, its topology and
// its rules; World (world.hpp) is its compiled form. parse_job_config (config.hpp) reads it from
// `world`, `worlds` and `test_worlds`. Plain values: safe to share between threads once built.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ala/input/names.hpp"
#include "ala/world/world_resample.hpp"

namespace ala {

enum class Topology { torus, bounded };
inline constexpr NameTable<Topology, 2> kTopologyNames = {{"torus", Topology::torus},
                                                          {"bounded", Topology::bounded}};
inline const char* to_string(Topology t) { return name_of(t, kTopologyNames); }

struct WorldConfig {
  std::vector<std::string> layout{"H000", "0000", "000E", "0E00"};
  Topology topology = Topology::torus;
  double energy_per_cell = 1.0;
  double maintenance_per_home = 1.0;
  int energy_regrowth_delay = 7;
  // Where the agent starts in this world. Set for every world of a list (`worlds`,
  // `test_worlds`): its own "start", else agent.start when given, else the first home cell of a
  // generated world, else [0, 0]. Unset for the single `world`: agent.start applies.
  std::optional<std::pair<int, int>> start;
  // Set for a world of a generator entry with "resample_every" (world_resample.hpp): redrawn
  // during training. The layout above is its draw 0.
  std::optional<WorldResample> resample;
};

}  // namespace ala

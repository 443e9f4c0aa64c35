// GenerationStats is what a run reports after evaluating one generation (SPEC section 7).
// Plain value type.
#pragma once

#include <cstdint>
#include <span>

#include <nlohmann/json_fwd.hpp>

namespace ala {

struct GenerationStats {
  int run = 0;
  int generation = 0;  // 1-based
  int best = 0;
  double mean = 0;
  int min = 0;
  double median = 0;
  double std = 0;  // population standard deviation
  int solved = 0;  // genomes that reached max_age
  std::uint64_t agent_steps = 0;
  double elapsed_ms = 0;

  // Equal in everything but elapsed_ms, the one wall-clock figure.
  bool same_outcome(const GenerationStats& o) const;
};

// Statistics of a generation's fitness values. REQUIRES: !fitness.empty().
GenerationStats summarise(std::span<const int> fitness, int max_age);

nlohmann::json to_json(const GenerationStats& s);
GenerationStats generation_stats_from_json(const nlohmann::json& j);

}  // namespace ala

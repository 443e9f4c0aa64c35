// JSON form of a life record (SPEC section 11), and of a genome's lives in several trials.
#pragma once

#include <span>

#include <nlohmann/json_fwd.hpp>

#include "ala/life/life.hpp"

namespace ala {

nlohmann::json to_json(const LifeRecord& r);

// The genome's lives in `trials` (reference evaluator): with one trial, its life record as
// above; with more, {"lives": [record + "world", "episode", "start"], "mean_age", "survived"}
// (survived: the fraction of lives that reached max_age).
nlohmann::json evaluation_to_json(const Environment& env, std::span<const double> genes,
                                  std::span<const Trial> trials);

}  // namespace ala

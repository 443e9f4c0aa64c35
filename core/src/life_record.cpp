#include "ala/life_record.hpp"

#include <nlohmann/json.hpp>

namespace ala {

nlohmann::json to_json(const LifeRecord& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const LifeStep& s : r.steps) {
    steps.push_back({{"t", s.t},
                     {"action", to_string(s.action)},
                     {"row", s.row},
                     {"col", s.col},
                     {"energy", s.energy},
                     {"maintenance", s.maintenance}});
  }
  return {{"age", r.life.age}, {"cause", to_string(r.life.cause)}, {"steps", std::move(steps)}};
}

}  // namespace ala

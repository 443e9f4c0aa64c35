#include "ala/life/life_record.hpp"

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
    // Only an agent with further variables has this member: the paper's record is unchanged.
    if (!r.variable_names.empty()) {
      nlohmann::json levels = nlohmann::json::object();
      for (std::size_t v = 0; v < r.variable_names.size(); ++v)
        levels[r.variable_names[v]] = s.variables[v];
      steps.back()["variables"] = std::move(levels);
    }
    // Only an agent with further senses: what it sensed, named by the record's "inputs".
    if (!r.input_names.empty()) steps.back()["inputs"] = s.inputs;
  }
  nlohmann::json j = {{"age", r.life.age}, {"cause", r.cause}, {"steps", std::move(steps)}};
  if (!r.input_names.empty()) j["inputs"] = r.input_names;
  return j;
}

nlohmann::json evaluation_to_json(const Environment& env, std::span<const double> genes,
                                  std::span<const Trial> trials) {
  if (trials.size() == 1) return to_json(live_recorded(env, genes, trials[0]));
  nlohmann::json lives = nlohmann::json::array();
  double sum = 0;
  int survived = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const LifeRecord r = live_recorded(env, genes, trials[i]);
    nlohmann::json j = to_json(r);
    j["world"] = trials[i].world;
    j["episode"] = int(i) % env.episodes;
    j["start"] = {trials[i].start_row, trials[i].start_col};
    lives.push_back(std::move(j));
    sum += r.life.age;
    survived += r.life.cause == DeathCause::max_age;
  }
  return {{"lives", std::move(lives)},
          {"mean_age", sum / double(trials.size())},
          {"survived", double(survived) / double(trials.size())}};
}

}  // namespace ala

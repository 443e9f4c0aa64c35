// Parsing of agent.senses; the senses themselves are computed by the two evaluators.
#include "ala/agent/senses.hpp"

#include <nlohmann/json.hpp>

#include "ala/input/json_fields.hpp"

namespace ala {
namespace {

using input::shown;
using nlohmann::json;

constexpr std::pair<const char*, Sense> kSenses[] = {{"cell", Sense::cell},
                                                     {"neighbours", Sense::neighbours},
                                                     {"smell", Sense::smell},
                                                     {"drive", Sense::drive},
                                                     {"last_action", Sense::last_action}};

std::string names() { return input::quoted_names(kSenses); }

}  // namespace

int sense_inputs(const Senses& s) {
  return (s.neighbours ? kNeighbourInputs : 0) + (s.smell ? kSmellInputs : 0) +
         (s.drive ? kDriveInputs : 0) + (s.last_action ? kLastActionInputs : 0);
}

Senses parse_senses(const json* j) {
  Senses s;
  if (!j) return s;
  const std::string field = "agent.senses";
  if (!j->is_array() || j->empty())
    throw InputError(
        field, "must be a non-empty list of senses, of " + names() + " (got " + shown(*j) + ")");
  bool seen[std::size(kSenses)] = {};
  for (std::size_t i = 0; i < j->size(); ++i) {
    const json& v = (*j)[i];
    const std::string at = field + "[" + std::to_string(i) + "]";
    const int which = int(input::choice(v, at, kSenses));
    if (seen[which]) throw InputError(at, "names " + shown(v) + " twice");
    seen[which] = true;
  }
  if (!seen[int(Sense::cell)])
    throw InputError(
        field, "must hold \"cell\" (the paper's five inputs come first; got " + shown(*j) + ")");
  s.neighbours = seen[int(Sense::neighbours)];
  s.smell = seen[int(Sense::smell)];
  s.drive = seen[int(Sense::drive)];
  s.last_action = seen[int(Sense::last_action)];
  return s;
}

json senses_to_json(const Senses& s) {
  json list = json::array({"cell"});
  if (s.neighbours) list.push_back("neighbours");
  if (s.smell) list.push_back("smell");
  if (s.drive) list.push_back("drive");
  if (s.last_action) list.push_back("last_action");
  return list;
}

const char* to_string(Sense s) { return kSenses[int(s)].first; }

}  // namespace ala

// Parsing of agent.variables. It reads its few fields itself (as optimiser_config.cpp does) so
// that config.cpp stays the paper's fields; the messages follow the same form
// ("agent.variables[0].cost: must be between 0 and 1000000 (got -1)").
#include "ala/agent/variable_config.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ala/input/json_fields.hpp"

namespace ala {
namespace {

using input::shown;
using nlohmann::json;

constexpr double kMaxLevel = 1e6;
constexpr int kMaxDelay = 1000000;
constexpr std::size_t kMaxName = 32;

double number(const json& v, const std::string& field, double lo, bool open_low) {
  const bool ok = v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() <= kMaxLevel &&
                  (open_low ? v.get<double>() > lo : v.get<double>() >= lo);
  if (!ok) {
    std::ostringstream m;
    m << "must be a number " << (open_low ? "greater than " : "between ") << lo
      << (open_low ? " and at most " : " and ") << kMaxLevel << " (got " << shown(v) << ")";
    throw InputError(field, m.str());
  }
  return v.get<double>();
}

// Names become death causes and JSON keys: lower-case words that no other cause uses.
std::string name(const json& v, const std::string& field) {
  if (!v.is_string()) throw InputError(field, "must be a string (got " + shown(v) + ")");
  const auto s = v.get<std::string>();
  bool ok = !s.empty() && s.size() <= kMaxName && s[0] >= 'a' && s[0] <= 'z';
  for (char c : s) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
  if (!ok)
    throw InputError(field,
                     "must be 1 to 32 lower-case letters, digits or _, starting with a "
                     "letter (got " +
                         shown(v) + ")");
  for (const char* taken : {"energy", "maintenance", "brain", "max_age"})
    if (s == taken) throw InputError(field, "must not be \"" + s + "\" (a death cause of its own)");
  return s;
}

char cell(const json& v, const std::string& field) {
  const bool letter = v.is_string() && v.get<std::string>().size() == 1 &&
                      v.get<std::string>()[0] >= 'A' && v.get<std::string>()[0] <= 'Z';
  if (!letter)
    throw InputError(field, "must be one upper-case letter A to Z (got " + shown(v) + ")");
  const char c = v.get<std::string>()[0];
  if (c == 'H' || c == 'E')
    throw InputError(field, std::string("must not be \"") + c + "\" (" +
                                (c == 'H' ? "home" : "energy") + " cells have it)");
  return c;
}

VariableConfig parse_one(const json& j, const std::string& at) {
  if (!j.is_object()) throw InputError(at, "must be an object (got " + shown(j) + ")");
  VariableConfig v;
  if (!j.contains("name")) throw InputError(at + ".name", "is missing");
  if (!j.contains("cell")) throw InputError(at + ".cell", "is missing");
  for (const auto& [key, value] : j.items()) {
    const std::string field = at + "." + key;
    if (key == "name")
      v.name = name(value, field);
    else if (key == "cell")
      v.cell = cell(value, field);
    else if (key == "initial")
      v.initial = number(value, field, 0, false);
    else if (key == "max")
      v.max = number(value, field, 0, true);
    else if (key == "cost")
      v.cost = number(value, field, 0, false);
    else if (key == "refill")
      v.refill = number(value, field, 0, false);
    else if (key == "regrowth_delay") {
      const bool ok = value.is_number_integer() && value.get<long long>() >= 0 &&
                      value.get<long long>() <= kMaxDelay &&
                      !(value.is_number_unsigned() && value.get<unsigned long long>() > kMaxDelay);
      if (!ok)
        throw InputError(field, "must be an integer between 0 and " + std::to_string(kMaxDelay) +
                                    " (got " + shown(value) + ")");
      v.regrowth_delay = value.get<int>();
    } else {
      throw InputError(field, "unknown field");
    }
  }
  return v;
}

}  // namespace

int variable_inputs(const std::vector<VariableConfig>& vs) {
  int n = 0;
  for (const VariableConfig& v : vs) n += variable_inputs(v);
  return n;
}

int variable_with_cell(const std::vector<VariableConfig>& vs, char c) {
  for (std::size_t i = 0; i < vs.size(); ++i)
    if (vs[i].cell == c) return int(i);
  return -1;
}

std::vector<VariableConfig> parse_variables(const json* j) {
  std::vector<VariableConfig> out;
  if (!j) return out;
  const std::string field = "agent.variables";
  if (!j->is_array() || j->size() > std::size_t(kMaxVariables))
    throw InputError(field, "must be an array of at most " + std::to_string(kMaxVariables) +
                                " variables (got " + shown(*j) + ")");
  for (std::size_t i = 0; i < j->size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    VariableConfig v = parse_one((*j)[i], at);
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out[k].name == v.name)
        throw InputError(at + ".name", "\"" + v.name + "\" is already the name of " + field + "[" +
                                           std::to_string(k) + "]");
      if (out[k].cell == v.cell)
        throw InputError(at + ".cell", std::string("\"") + v.cell + "\" is already the cell of " +
                                           field + "[" + std::to_string(k) + "]");
    }
    out.push_back(std::move(v));
  }
  return out;
}

json variables_to_json(const std::vector<VariableConfig>& vs) {
  json list = json::array();
  for (const VariableConfig& v : vs)
    list.push_back({{"name", v.name},
                    {"cell", std::string(1, v.cell)},
                    {"initial", v.initial},
                    {"max", v.max},
                    {"cost", v.cost},
                    {"refill", v.refill},
                    {"regrowth_delay", v.regrowth_delay}});
  return list;
}

std::vector<std::string> input_names(const std::vector<VariableConfig>& vs, const Senses& s) {
  std::vector<std::string> n = {"home", "energy_cell", "full_energy_cell", "energy", "maintenance"};
  for (const VariableConfig& v : vs) {
    n.push_back(v.name + "_cell");
    if (v.regrowth_delay > 0) n.push_back("full_" + v.name + "_cell");
    n.push_back(v.name);
  }
  static const char* const kWays[] = {"here", "north", "east", "south", "west"};
  if (s.neighbours)
    for (int d = 1; d < 5; ++d)
      for (const char* what : {"_home", "_energy_cell", "_full_energy_cell"})
        n.push_back(kWays[d] + std::string(what));
  if (s.smell)
    for (const char* what : {"scent_full_energy_", "scent_energy_", "scent_home_"})
      for (const char* way : kWays) n.push_back(what + std::string(way));
  if (s.drive)
    for (const char* way : kWays) n.push_back("drive_" + std::string(way));
  if (s.last_action)
    for (const char* a : {"stay", "north", "east", "south", "west"})
      n.push_back("last_" + std::string(a));
  return n;
}

}  // namespace ala

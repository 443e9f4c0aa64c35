// A VariableConfig is one further internal variable of the agent (agent.variables), beyond the
// paper's energy and maintenance: a level that every action costs, that a stay on one of its
// cells (its own letter in the layout, e.g. `W` for water) refills, and that kills the agent
// when it runs out. Such a cell empties when used and is full again after `regrowth_delay`
// steps, as an energy cell does; with 0 it never runs out, as a home cell does.
//
// The network senses each variable in the paper's pattern, after the paper's five inputs: on
// its cell, its cell full here (only when the cell regrows: a cell that never runs out has no
// such input, as home has none), its level. variable_inputs() counts them.
// Plain values; thread-safe to share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ala/agent/senses.hpp"
#include "ala/network/network_shape.hpp"

namespace ala {

struct VariableConfig {
  std::string name;  // the death cause when it runs out, e.g. "water"
  char cell = 'W';   // its letter in layouts
  double initial = 1.0;
  double max = 1.0;
  double cost = 0.1;    // paid by every action, a stay too
  double refill = 1.0;  // gained by a stay on a full cell of it, up to max
  int regrowth_delay = 0;
  bool operator==(const VariableConfig&) const = default;
};

// Most further variables an agent may have.
inline constexpr int kMaxVariables = 8;
static_assert(kMaxInputs == kInputs + 3 * kMaxVariables + kMaxSenseInputs);

// The network inputs of one variable (2 or 3), and of all of them.
inline int variable_inputs(const VariableConfig& v) { return v.regrowth_delay > 0 ? 3 : 2; }
int variable_inputs(const std::vector<VariableConfig>& vs);

// The names of a network's inputs in order, for records and charts: "home", "energy_cell",
// "full_energy_cell", "energy", "maintenance"; per variable "<name>_cell", "full_<name>_cell"
// (if it regrows), "<name>"; then the senses': "north_home", "north_energy_cell",
// "north_full_energy_cell", ... ; "scent_full_energy_here", "scent_full_energy_north", ...,
// "scent_energy_*", "scent_home_*"; "drive_here", "drive_north", ...; "last_stay", ...
std::vector<std::string> input_names(const std::vector<VariableConfig>& vs, const Senses& s);

// Index of the variable whose cell letter is `c`, or -1.
int variable_with_cell(const std::vector<VariableConfig>& vs, char c);

// Reads agent.variables (an array of objects; `j` may be null: none). Throws InputError naming
// the field, e.g. "agent.variables[1].cell".
std::vector<VariableConfig> parse_variables(const nlohmann::json* j);
nlohmann::json variables_to_json(const std::vector<VariableConfig>& vs);

}  // namespace ala

// AgentConfig is the agent's body in a job's configuration (SPEC section 2, `agent`): where it
// starts, its levels and their costs, its age limit, and what it has beyond the paper's agent
// (slips, further variables, further senses). Plain values: safe to share between threads once
// built.
#pragma once

#include <vector>

#include "ala/agent/senses.hpp"
#include "ala/agent/variable_config.hpp"

namespace ala {

struct AgentConfig {
  int start_row = 0;
  int start_col = 0;
  double initial_energy = 1.0;
  double initial_maintenance = 1.0;
  double max_energy = 1.0;
  double max_maintenance = 1.0;
  double energy_cost = 0.1;
  double maintenance_cost = 0.1;
  int max_age = 500;
  // agent.start = "random": every life starts on a uniformly drawn empty cell.
  bool random_start = false;
  // agent.start was given (else each generated world of a list starts on its first home cell).
  bool start_given = false;
  // With this probability the chosen action is replaced by a uniformly random one (of 5).
  double slip_probability = 0.0;
  // Further internal variables (water, ...), in the order the network senses them and their
  // deaths are checked: after energy and maintenance. Empty for the paper's agent.
  std::vector<VariableConfig> variables;
  // What the agent senses beyond its own cell (senses.hpp); the paper's agent: only its cell.
  Senses senses;
};

// A life is stochastic when it draws random numbers (slips or a random start).
inline bool is_stochastic(const AgentConfig& a) {
  return a.random_start || a.slip_probability > 0.0;
}

}  // namespace ala

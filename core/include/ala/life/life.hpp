// A life is one genome living once in a world (SPEC section 2): its age (the fitness) and why it
// ended. The LifeRecord adds the state after every counted step (SPEC section 11). Which world,
// where the agent starts and which steps slip is the life's Trial (trial.hpp).
//
// Two evaluators compute lives and must agree exactly (same age, cause and actions):
// - live(): the plain reference, one genome, scalar loops written as the SPEC reads; it can
//   record every step. Used for single lives (`alad evaluate`, the API) and as the yardstick.
// - PopulationEvaluator (population_evaluator.hpp): the fast path for whole generations.
// Both sum each neuron's inputs in the same fixed order, bias first, then inputs, then context,
// so that they round identically.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "ala/agent/agent_config.hpp"
#include "ala/input/names.hpp"
#include "ala/life/sense_tables.hpp"
#include "ala/life/trial.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/world/world.hpp"
#include "ala/world/world_config.hpp"

namespace ala {

struct JobConfig;

// How a genome's lives (worlds x episodes) make its fitness: their mean age, or the lowest.
enum class Aggregate { mean, min };
inline constexpr NameTable<Aggregate, 2> kAggregateNames = {{"mean", Aggregate::mean},
                                                            {"min", Aggregate::min}};
inline const char* to_string(Aggregate a) { return name_of(a, kAggregateNames); }

// `variable`: one of the agent's further variables ran out (Life::variable says which).
enum class DeathCause { energy, maintenance, brain, max_age, variable };
const char* to_string(DeathCause c);

// Death thresholds: a level at or below this is empty.
inline constexpr double kEmptyLevel = 1e-9;

struct Life {
  int age = 0;
  DeathCause cause = DeathCause::energy;
  int variable = -1;  // with cause `variable`: its index in agent.variables
  bool operator==(const Life&) const = default;
};

// The cause as a life record names it: to_string(cause), or the variable's name.
std::string cause_name(const Life& life, const AgentConfig& agent);

struct LifeStep {
  int t;  // 1-based step number
  Action action;
  int row;
  int col;
  double energy;
  double maintenance;
  std::vector<double> variables;  // the further variables' levels, in agent.variables' order
  std::vector<double> inputs;     // what the network sensed at this step, before it acted
};

struct LifeRecord {
  Life life;
  std::vector<LifeStep> steps;              // steps[k] is the state after step k+1
  std::string cause;                        // cause_name(life, agent)
  std::vector<std::string> variable_names;  // of LifeStep::variables
  // With further senses (agent.senses), the names of LifeStep::inputs (input_names()); empty
  // for the paper's senses, whose record leaves the inputs out.
  std::vector<std::string> input_names;
};

// Everything a life depends on besides the genome and its trial: the worlds a genome lives in
// (a job's training worlds, or its test worlds), the agent and the network. Built once per job;
// thread-safe to share.
struct Environment {
  // The job's training worlds.
  explicit Environment(const JobConfig& c);
  // The given worlds (e.g. c.test_worlds) with the job's agent, network and episodes.
  // REQUIRES: !worlds.empty(), each world valid for c.agent.
  Environment(const JobConfig& c, std::vector<WorldConfig> worlds);

  // Where the agent starts in world w when the start is not random.
  std::pair<int, int> start(int w) const;

  std::vector<World> worlds;
  std::vector<WorldConfig> world_configs;
  // Per world, with further senses (agent.senses) only, else empty: what the fast evaluator's
  // senses read, built here once rather than for every chunk of genomes it lives.
  std::vector<SenseTables> sense_tables;
  AgentConfig agent;
  NetworkConfig network;
  Aggregate aggregate = Aggregate::mean;
  int episodes = 1;
};

// The reference evaluator. REQUIRES: genes.size() == genome_length(env.network), a trial of env.
Life live(const Environment& env, std::span<const double> genes, const Trial& trial);
LifeRecord live_recorded(const Environment& env, std::span<const double> genes, const Trial& trial);
// The life in the first world from its fixed start (with slips, those of slip key 0).
Life live(const Environment& env, std::span<const double> genes);
LifeRecord live_recorded(const Environment& env, std::span<const double> genes);

}  // namespace ala

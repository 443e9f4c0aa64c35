// A life is one genome living once in a world (SPEC section 2): its age (the fitness) and why it
// ended. The LifeRecord adds the state after every counted step (SPEC section 11).
//
// Two evaluators compute lives and must agree exactly (same age, cause and actions):
// - live(): the plain reference, one genome, scalar loops written as the SPEC reads; it can
//   record every step. Used for single lives (`alad evaluate`, the API) and as the yardstick.
// - PopulationEvaluator (population_evaluator.hpp): the fast path for whole generations.
// Both sum each neuron's inputs in the same fixed order, bias first, then inputs, then context,
// so that they round identically.
#pragma once

#include <span>
#include <vector>

#include "ala/config.hpp"
#include "ala/world.hpp"

namespace ala {

enum class DeathCause { energy, maintenance, brain, max_age };
const char* to_string(DeathCause c);

// Death thresholds: a level at or below this is empty.
inline constexpr double kEmptyLevel = 1e-9;

struct Life {
  int age = 0;
  DeathCause cause = DeathCause::energy;
  bool operator==(const Life&) const = default;
};

struct LifeStep {
  int t;  // 1-based step number
  Action action;
  int row;
  int col;
  double energy;
  double maintenance;
};

struct LifeRecord {
  Life life;
  std::vector<LifeStep> steps;  // steps[k] is the state after step k+1
};

// Everything a life depends on besides the genome. Built once per job; thread-safe to share.
struct Environment {
  explicit Environment(const JobConfig& c) : world(c.world), agent(c.agent), network(c.network),
      world_config(c.world) {}
  World world;
  AgentConfig agent;
  NetworkConfig network;
  WorldConfig world_config;
};

// The reference evaluator. REQUIRES: genes.size() == genome_length(env.network).
Life live(const Environment& env, std::span<const double> genes);
LifeRecord live_recorded(const Environment& env, std::span<const double> genes);

}  // namespace ala

// JobConfig is the whole description of a training job (SPEC sections 1-6 and 9): the world (or
// several training worlds, and held-out test worlds), the agent, the Elman network, the genetic
// algorithm, and how many runs. parse_job_config() is
// the one place where a job's JSON is checked: every field is optional and takes its default,
// and any unknown field, wrong type or out-of-range value throws an InputError naming the field.
// A JobConfig that came out of parse_job_config() is valid; the rest of the core relies on it.
// Plain values: safe to share between threads once built.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ala/network_shape.hpp"
#include "ala/optimiser_config.hpp"
#include "ala/senses.hpp"
#include "ala/world_resample.hpp"
#include "ala/variable_config.hpp"

namespace ala {

enum class Topology { torus, bounded };
enum class CrossoverKind { one_point, two_point, uniform };
// When a solved run stops: by itself ("run"), with every run of its job ("job"), or never: it
// lives its max_generations (for worlds redrawn each generation, where solving a draw is luck).
enum class StopWhenSolved { run, job, never };
// How the runs of a job are scheduled: each on its own ("run"; also for "never"), or in lockstep
// ("job"). What the stores keep in their stop_when_solved column.
inline const char* scheduling_unit(StopWhenSolved s) {
  return s == StopWhenSolved::job ? "job" : "run";
}
// How a genome's lives (worlds x episodes) make its fitness: their mean age, or the lowest.
enum class Aggregate { mean, min };

struct WorldConfig {
  std::vector<std::string> layout{"H000", "0000", "000E", "0E00"};
  Topology topology = Topology::torus;
  double energy_per_cell = 1.0;
  double maintenance_per_home = 1.0;
  int energy_regrowth_delay = 7;
  // Where the agent starts in this world. Set for every world of a list (`worlds`,
  // `test_worlds`): its own "start", else agent.start when given, else the first home cell of a
  // generated world, else [0, 0]. Unset for the single `world`: agent.start applies.
  std::optional<std::pair<int, int>> start;
  // Set for a world of a generator entry with "resample_every" (world_resample.hpp): redrawn
  // during training. The layout above is its draw 0.
  std::optional<WorldResample> resample;
};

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

struct GaConfig {
  int population = 500;
  int max_generations = 2000;
  double crossover_rate = 0.5;
  double mutation_rate = 0.4;
  double reproduction_rate = 0.1;
  int tournament_size = 5;
  CrossoverKind crossover = CrossoverKind::one_point;
  double gene_mutation_probability = 0.02;
  int elitism = 0;
};

struct JobConfig {
  std::string name = "table-1";
  std::uint64_t seed = 1;
  int runs = 10;
  StopWhenSolved stop_when_solved = StopWhenSolved::run;
  WorldConfig world;  // the training world when `worlds` is empty; else worlds[0]
  std::vector<WorldConfig> worlds;       // several training worlds (generators expanded)
  std::vector<WorldConfig> test_worlds;  // held-out worlds, never used for fitness
  Aggregate aggregate = Aggregate::mean;  // fitness.aggregate
  int episodes = 1;                       // lives per world per genome
  AgentConfig agent;
  NetworkConfig network;
  GaConfig ga;
  OptimiserConfig optimiser;  // optional section; the default is the paper's GA
};

// Most hidden layers a network may have.
inline constexpr int kMaxHiddenLayers = 8;
// Largest memory one job may need for its populations (current and next, all runs at once).
inline constexpr std::uint64_t kMaxJobPopulationBytes = std::uint64_t{2} << 30;
// Largest seed: 2^53 - 1, so that a seed survives a round trip through any JSON reader.
inline constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 53) - 1;

// Throws InputError. `j` must be a JSON object.
JobConfig parse_job_config(const nlohmann::json& j);
// Every field, defaults filled in; parse_job_config(job_config_to_json(c)) == c.
nlohmann::json job_config_to_json(const JobConfig& c);
// The seed of run `run` of a job: the job's seed plus the run number (so a one-run job with
// seed s + i repeats run i of a job with seed s).
std::uint64_t run_seed(const JobConfig& c, int run);

// The training worlds: `worlds`, or the one `world`.
std::vector<WorldConfig> training_worlds(const JobConfig& c);
// Lives per genome per generation: training worlds x episodes.
int lives_per_genome(const JobConfig& c);
// Population::fitness is an integer score: the sum of the ages of a genome's lives ("mean") or
// the lowest age ("min"). The fitness as an age is score / fitness_scale: lives, or 1.
int fitness_scale(const JobConfig& c);
// The score of a genome whose every life reached max_age.
int solved_score(const JobConfig& c);

// network.activation, in a job or a genome file: one name (every layer), or a list of one name
// per hidden layer and then the output layer (`layers` hidden layers, so layers + 1 names). Sets
// `every` and `per_layer`, which stays empty when every name is the same (so that "tanh" and
// ["tanh", "tanh"] are one network). Throws InputError naming `field` or `field[i]`.
void parse_activation(const nlohmann::json& v, const std::string& field, int layers,
                      Activation& every, std::vector<Activation>& per_layer);
// The inverse: one name when `per_layer` is empty (the paper's form), else the list.
nlohmann::json activation_to_json(Activation every, const std::vector<Activation>& per_layer);

const char* to_string(Topology t);
const char* to_string(Activation a);
const char* to_string(CrossoverKind k);
const char* to_string(StopWhenSolved s);
const char* to_string(Aggregate a);

}  // namespace ala

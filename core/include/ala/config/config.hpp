// JobConfig is the whole description of a training job (SPEC sections 1-6 and 9): the world (or
// several training worlds, and held-out test worlds), the agent, the Elman network, the genetic
// algorithm, and how many runs. parse_job_config() is
// the one place where a job's JSON is checked: every field is optional and takes its default,
// and any unknown field, wrong type or out-of-range value throws an InputError naming the field.
// A JobConfig that came out of parse_job_config() is valid; the rest of the core relies on it.
// Each section's type lives with what it describes (world_config.hpp, agent_config.hpp,
// network_shape.hpp, ga_config.hpp, optimiser_config.hpp), so that nothing below the job's
// configuration includes this header.
// Plain values: safe to share between threads once built.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ala/agent/agent_config.hpp"
#include "ala/config/labels.hpp"
#include "ala/evolve/ga_config.hpp"
#include "ala/evolve/optimiser_config.hpp"
#include "ala/input/names.hpp"
#include "ala/life/life.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/world/world_config.hpp"

namespace ala {

// When a solved run stops: by itself ("run"), with every run of its job ("job"), or never: it
// lives its max_generations (for worlds redrawn each generation, where solving a draw is luck).
enum class StopWhenSolved { run, job, never };
inline constexpr NameTable<StopWhenSolved, 3> kStopWhenSolvedNames = {
    {"run", StopWhenSolved::run}, {"job", StopWhenSolved::job}, {"never", StopWhenSolved::never}};
// How the runs of a job are scheduled: each on its own ("run"; also for "never"), or in lockstep
// ("job"). What the stores keep in their stop_when_solved column.
inline const char* scheduling_unit(StopWhenSolved s) {
  return s == StopWhenSolved::job ? "job" : "run";
}

struct JobConfig {
  std::string name = "table-1";
  // Labels for finding the job again (the list filters by tag), and a small JSON object of the
  // researcher's own (compact JSON; empty: none), by the rules of labels.hpp. Neither changes
  // what the job computes.
  std::vector<std::string> tags;
  std::string metadata;
  std::uint64_t seed = 1;
  int runs = 10;
  StopWhenSolved stop_when_solved = StopWhenSolved::run;
  WorldConfig world;                // the training world when `worlds` is empty; else worlds[0]
  std::vector<WorldConfig> worlds;  // several training worlds (generators expanded)
  std::vector<WorldConfig> test_worlds;   // held-out worlds, never used for fitness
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

// Genomes per generation: ga.population for the GAs, lambda for the evolution strategies.
std::size_t population_size(const JobConfig& c);
// A one-line description for people ("cma_es (lambda 22, sigma 0.5)").
std::string describe_optimiser(const JobConfig& c);

inline const char* to_string(StopWhenSolved s) { return name_of(s, kStopWhenSolvedNames); }

}  // namespace ala

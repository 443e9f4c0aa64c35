#include "cli/evaluate_command.hpp"

#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/genome_file.hpp"
#include "ala/input_error.hpp"
#include "ala/life.hpp"
#include "ala/life_record.hpp"
#include "ala/trial.hpp"
#include "cli/arguments.hpp"
#include "cli/input_files.hpp"

namespace ala::cli {
namespace {

using nlohmann::json;

constexpr const char* kUsage = R"(usage: alad evaluate --genome G.json [--config JOB.json] [--world W.json | --test]

Lives the genome in the configured world (default: Table 1 of the paper) and prints its life
record (SPEC.md section 11) as JSON on standard output. `--genome -` reads standard input.
The genome's own network (hidden, context, activation) is used; a configuration whose network
section says otherwise is refused.

  --world W.json  live in this world instead: a world object (like a job's "world") or a list of
                  worlds and generators (like a job's "worlds")
  --test          live in the job's test worlds (--config with "test_worlds")

With more than one life (several worlds, or "episodes" above 1) it prints
{"lives": [record + "world", "episode", "start"], "mean_age", "survived"} instead, survived being
the fraction of lives that reached max_age. Slips and random starts draw from the job's seed
(generation 0), so the output is repeatable.
)";

}  // namespace

int evaluate_main(const std::vector<std::string>& args) {
  const auto opts = Arguments::parse(
      args, {{"genome"}, {"config"}, {"world"}, {"test", false}, {"help", false}});
  if (opts.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  const auto genome_path = opts.value("genome");
  if (!genome_path) throw UsageError("--genome is required (a genome file, or - for stdin)");
  const GenomeFile genome = read_genome(*genome_path);
  if (opts.has("test") && opts.value("world"))
    throw UsageError("--test and --world cannot be given together");

  // The job's own JSON, so that a replaced world list is read with the job's other settings.
  json raw = json::object();
  const auto config_path = opts.value("config");
  if (config_path) {
    read_job_config(*config_path);  // checks it, naming the file
    raw = read_json(*config_path);
  }
  std::string source = config_path ? *config_path : "configuration";
  if (const auto world_path = opts.value("world")) {
    const json w = read_json(*world_path);
    raw.erase("world");
    raw.erase("worlds");
    raw.erase("test_worlds");
    raw[w.is_array() ? "worlds" : "world"] = w;
    source = *world_path;
  }
  if (opts.has("test")) {
    if (!raw.contains("test_worlds"))
      throw UsageError("--test needs --config with test_worlds");
    raw.erase("world");
    raw["worlds"] = raw["test_worlds"];
    raw.erase("test_worlds");
  }
  if (!config_path) raw["network"] = job_config_to_json(JobConfig{})["network"];
  JobConfig config;
  try {
    if (!config_path) {
      raw["network"]["hidden"] = to_json(genome)["network"]["hidden"];  // an integer or a list
      raw["network"]["context"] = genome.network.context;
      raw["network"]["activation"] = to_string(genome.network.activation);
    }
    config = parse_job_config(raw);
  } catch (const InputError& e) {
    throw UsageError(source + ": " + e.what());
  }
  const NetworkConfig& n = config.network;
  // One layer reads as its size, several as the list of sizes.
  auto sizes = [](int first, const std::vector<int>& further) {
    if (further.empty()) return std::to_string(first);
    std::string s = "[" + std::to_string(first);
    for (int h : further) s += ", " + std::to_string(h);
    return s + "]";
  };
  if (n.hidden != genome.network.hidden || n.further != genome.network.further ||
      n.context != genome.network.context || n.activation != genome.network.activation)
    throw UsageError(*config_path + ": network: the configuration's network (" +
                     sizes(n.hidden, n.further) + " hidden, " + std::to_string(n.context) +
                     " context, " + to_string(n.activation) + ") is not the genome's (" +
                     sizes(genome.network.hidden, genome.network.further) + " hidden, " +
                     std::to_string(genome.network.context) + " context, " +
                     to_string(genome.network.activation) + ")");

  const Environment env(config);
  const std::vector<Trial> trials = draw_trials(env, config.seed, 0, TrialStream::evaluation);
  std::cout << evaluation_to_json(env, genome.genes, trials).dump() << '\n';
  return 0;
}

}  // namespace ala::cli

#include "cli/evaluate_command.hpp"

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/life/life.hpp"
#include "ala/life/life_record.hpp"
#include "ala/life/trial.hpp"
#include "ala/run/genome_file.hpp"
#include "cli/input_files.hpp"
#include "cli/usage_error.hpp"

namespace ala::cli {

using nlohmann::json;

void add_evaluate_options(CLI::App& evaluate, EvaluateOptions& o) {
  const std::string about =
      "Lives the genome in the configured world (default: Table 1 of the paper) and prints its\n"
      "life record (SPEC.md section 11) as JSON on standard output. The genome's own network\n"
      "(hidden, context, activation) is used; a configuration whose network section says\n"
      "otherwise is refused.\n\n"
      "With more than one life (several worlds, or \"episodes\" above 1) it prints\n"
      "{\"lives\": [record + \"world\", \"episode\", \"start\"], \"mean_age\", \"survived\"}\n"
      "instead (on one line), survived being the fraction of lives that reached max_age. Slips\n"
      "and random starts draw from the job's seed (generation 0), so the output is repeatable.";
  // As before CLI11: an option given twice takes its last value (a script can append one).
  evaluate.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  evaluate.add_option("--genome", o.genome, "the genome file (SPEC.md section 10); - reads stdin")
      ->type_name("G.json");
  evaluate
      .add_option("--config", o.config,
                  "the job configuration whose world and agent to use (default: those the\n"
                  "genome file names, else Table 1)")
      ->type_name("JOB.json");
  evaluate
      .add_option("--world", o.world,
                  "live in this world instead: a world object (like a job's \"world\") or a\n"
                  "list of worlds and generators (like a job's \"worlds\")")
      ->type_name("W.json");
  evaluate.add_flag("--test", o.test, "live in the job's test worlds (--config with test_worlds)");
  evaluate.add_flag("--json", o.json, "the record on one line (default: one step a line)");
  evaluate.footer(about);
}

int evaluate_main(const EvaluateOptions& o) {
  if (o.genome.empty()) throw UsageError("--genome is required (a genome file, or - for stdin)");
  // Standard input can be read once: only one of the files may be "-".
  if (int(o.genome == "-") + int(o.config == "-") + int(o.world == "-") > 1)
    throw UsageError("only one of --genome, --config and --world can be - (standard input)");
  const GenomeFile genome = read_genome(o.genome);
  if (o.test && !o.world.empty()) throw UsageError("--test and --world cannot be given together");

  // The job's own JSON, so that a replaced world list is read with the job's other settings.
  json raw = json::object();
  const std::optional<std::string> config_path =
      o.config.empty() ? std::nullopt : std::optional<std::string>(o.config);
  if (config_path) {
    raw = read_json(*config_path);            // once: "-" is standard input
    job_config_from_json(raw, *config_path);  // checks it, naming the file
  }
  // Without a configuration, the genome lives where it was found (its agent and worlds), when
  // its file says.
  if (!config_path && genome.origin) {
    const json found = to_json(genome);
    for (const char* key : {"agent", "worlds", "test_worlds"})
      if (found.contains(key)) raw[key] = found[key];
  }
  std::string source = config_path ? *config_path : "configuration";
  if (!o.world.empty()) {
    const std::string* world_path = &o.world;
    const json w = read_json(*world_path);
    raw.erase("world");
    raw.erase("worlds");
    raw.erase("test_worlds");
    raw[w.is_array() ? "worlds" : "world"] = w;
    source = *world_path;
  }
  if (o.test) {
    if (!raw.contains("test_worlds")) throw UsageError("--test needs --config with test_worlds");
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
      raw["network"]["activation"] =
          activation_to_json(genome.network.activation, genome.network.activations);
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
  // One activation reads as its name, one per layer as the list of names.
  auto activations = [](Activation every, const std::vector<Activation>& per_layer) {
    if (per_layer.empty()) return std::string(to_string(every));
    std::string s = "[";
    for (Activation a : per_layer) s += std::string(s.size() > 1 ? ", " : "") + to_string(a);
    return s + "]";
  };
  if (n.hidden != genome.network.hidden || n.further != genome.network.further ||
      n.context != genome.network.context || n.activation != genome.network.activation ||
      n.activations != genome.network.activations)
    throw UsageError(config_path.value_or(source) + ": network: the configuration's network (" +
                     sizes(n.hidden, n.further) + " hidden, " + std::to_string(n.context) +
                     " context, " + activations(n.activation, n.activations) +
                     ") is not the genome's (" +
                     sizes(genome.network.hidden, genome.network.further) + " hidden, " +
                     std::to_string(genome.network.context) + " context, " +
                     activations(genome.network.activation, genome.network.activations) + ")");

  if (genome.origin && !(config.agent.senses == genome.origin->agent.senses))
    throw UsageError(config_path.value_or(source) +
                     ": agent.senses: the configuration's agent "
                     "senses " +
                     senses_to_json(config.agent.senses).dump() +
                     ", but the genome was found by an agent that senses " +
                     senses_to_json(genome.origin->agent.senses).dump());
  if (n.inputs != genome.network.inputs)
    throw UsageError(config_path.value_or(source) + ": agent.variables: the agent senses " +
                     std::to_string(n.inputs) +
                     " inputs (5 and those of agent.variables), but "
                     "the genome has " +
                     std::to_string(genome.network.inputs) +
                     (config_path ? "" : "; give --config with the job's agent.variables"));

  const Environment env(config);
  const std::vector<Trial> trials = draw_trials(env, config.seed, 0, TrialStream::evaluation);
  const json record = evaluation_to_json(env, genome.genes, trials);
  if (o.json || trials.size() != 1) {
    std::cout << record.dump() << '\n';
    return 0;
  }
  // For reading: still JSON, one step a line.
  std::cout << "{";
  if (record.contains("inputs")) std::cout << "\"inputs\": " << record["inputs"].dump() << ",\n ";
  std::cout << "\"age\": " << record["age"] << ", \"cause\": " << record["cause"]
            << ", \"steps\": [";
  const auto& steps = record["steps"];
  for (std::size_t i = 0; i < steps.size(); ++i)
    std::cout << (i ? ",\n  " : "\n  ") << steps[i].dump();
  std::cout << (steps.empty() ? "]}\n" : "\n]}\n");
  return 0;
}

}  // namespace ala::cli

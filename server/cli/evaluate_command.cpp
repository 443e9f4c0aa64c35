#include "cli/evaluate_command.hpp"

#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ala/life.hpp"
#include "ala/life_record.hpp"
#include "cli/input_files.hpp"
#include "cli/usage_error.hpp"

namespace ala::cli {

void add_evaluate_options(CLI::App& evaluate, EvaluateOptions& o) {
  const std::string about =
      "Lives the genome once in the configured world (default: Table 1 of the paper) and prints\n"
      "its life record (SPEC.md section 11) as JSON on standard output. The genome's own\n"
      "network (hidden, context, activation) is used; a configuration whose network section\n"
      "says otherwise is refused.";
  // As before CLI11: an option given twice takes its last value (a script can append one).
  evaluate.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  evaluate.add_option("--genome", o.genome, "the genome file (SPEC.md section 10); - reads stdin")
      ->type_name("G.json");
  evaluate.add_option("--config", o.config, "the job configuration whose world and agent to use")
      ->type_name("JOB.json");
  evaluate.add_flag("--json", o.json, "the record on one line (default: one step a line)");
  evaluate.footer(about);
}

int evaluate_main(const EvaluateOptions& o) {
  if (o.genome.empty()) throw UsageError("--genome is required (a genome file, or - for stdin)");
  const GenomeFile genome = read_genome(o.genome);

  JobConfig config;
  if (!o.config.empty()) {
    config = read_job_config(o.config);
    const NetworkConfig& n = config.network;
    if (n.hidden != genome.network.hidden || n.context != genome.network.context ||
        n.activation != genome.network.activation)
      throw UsageError(o.config + ": network: the configuration's network (" +
                       std::to_string(n.hidden) + " hidden, " + std::to_string(n.context) +
                       " context, " + to_string(n.activation) + ") is not the genome's (" +
                       std::to_string(genome.network.hidden) + " hidden, " +
                       std::to_string(genome.network.context) + " context, " +
                       to_string(genome.network.activation) + ")");
  } else {
    config.network = network_config(genome.network);
  }
  const Environment env(config);
  const nlohmann::json record = to_json(live_recorded(env, genome.genes));
  if (o.json) {
    std::cout << record.dump() << '\n';
    return 0;
  }
  // For reading: still JSON, one step a line.
  std::cout << "{\"age\": " << record["age"] << ", \"cause\": " << record["cause"]
            << ", \"steps\": [";
  const auto& steps = record["steps"];
  for (std::size_t i = 0; i < steps.size(); ++i)
    std::cout << (i ? ",\n  " : "\n  ") << steps[i].dump();
  std::cout << (steps.empty() ? "]}\n" : "\n]}\n");
  return 0;
}

}  // namespace ala::cli

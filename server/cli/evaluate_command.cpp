#include "cli/evaluate_command.hpp"

#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/life.hpp"
#include "ala/life_record.hpp"
#include "cli/arguments.hpp"
#include "cli/input_files.hpp"

namespace ala::cli {
namespace {

constexpr const char* kUsage = R"(usage: alad evaluate --genome G.json [--config JOB.json]

Lives the genome once in the configured world (default: Table 1 of the paper) and prints its life
record (SPEC.md section 11) as JSON on standard output. `--genome -` reads standard input.
The genome's own network (hidden, context, activation) is used; a configuration whose network
section says otherwise is refused.
)";

}  // namespace

int evaluate_main(const std::vector<std::string>& args) {
  const auto opts = Arguments::parse(args, {{"genome"}, {"config"}, {"help", false}});
  if (opts.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  const auto genome_path = opts.value("genome");
  if (!genome_path) throw UsageError("--genome is required (a genome file, or - for stdin)");
  const GenomeFile genome = read_genome(*genome_path);

  JobConfig config;
  if (const auto path = opts.value("config")) {
    config = read_job_config(*path);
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
      throw UsageError(*path + ": network: the configuration's network (" +
                       sizes(n.hidden, n.further) + " hidden, " + std::to_string(n.context) +
                       " context, " + to_string(n.activation) + ") is not the genome's (" +
                       sizes(genome.network.hidden, genome.network.further) + " hidden, " +
                       std::to_string(genome.network.context) + " context, " +
                       to_string(genome.network.activation) + ")");
  } else {
    config.network = network_config(genome.network);
  }
  const Environment env(config);
  std::cout << to_json(live_recorded(env, genome.genes)).dump() << '\n';
  return 0;
}

}  // namespace ala::cli

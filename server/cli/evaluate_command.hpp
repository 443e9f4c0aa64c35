// `alad evaluate`: lives one genome once and prints its life record (SPEC section 11).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ala::cli {

struct EvaluateOptions {
  std::string genome;  // a genome file, "-" for standard input; required
  std::string config;  // a job configuration file; empty: Table 1
  std::string world;   // a world file (one world, or a list) to live in instead; empty: none
  bool test = false;   // live in the configuration's test worlds
  bool json = false;   // the record on one line (the default: one step a line, for reading)
};

// Declares evaluate's options on its subcommand; parsing fills `options`.
void add_evaluate_options(CLI::App& evaluate, EvaluateOptions& options);

// Returns the exit code: 0 done; throws UsageError for bad input.
int evaluate_main(const EvaluateOptions& options);

}  // namespace ala::cli

// `alad train`: runs a job on this machine, without a server, and writes its results (SPEC
// section 12) into a folder.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ala::cli {

struct TrainOptions {
  std::string config;           // a job configuration file; empty: Table 1
  std::string out = "ala-out";  // the results folder: new or empty, unless `force`
  std::string threads;          // empty: one per core
  bool json = false;            // stdout: one JSON document instead of the table
  bool quiet = false;           // no progress, no table
  bool force = false;           // replace the results of an earlier job in `out`
  bool csv = false;             // also write stats.csv
  std::string resume;           // a finished job's folder, taken on to `max_generations`
  std::string max_generations;  // with `resume`: the new ga.max_generations
};

// Declares train's options on its subcommand; parsing fills `options`.
void add_train_options(CLI::App& train, TrainOptions& options);

// Returns the exit code: 0 done, 128 + the signal when interrupted (130 for Ctrl-C), 1 failed;
// throws UsageError for bad input.
int train_main(const TrainOptions& options);

}  // namespace ala::cli

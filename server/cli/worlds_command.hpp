// `alad worlds`: the worlds of a job (its training worlds, its test worlds, or a world file) and,
// with --bound, the ceiling of generalisation in them (survival_bound.hpp): how many an agent
// that knew each world could live to max_age in, and how many an agent with the paper's senses
// could at best (the blind bound).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ala::cli {

struct WorldsOptions {
  std::string config;  // a job configuration file; empty: Table 1
  std::string world;   // a world file (one world, or a list) instead of the job's worlds
  bool test = false;   // the job's test worlds
  bool bound = false;  // search the bounds
  bool json = false;   // one JSON document instead of the table
};

void add_worlds_options(CLI::App& worlds, WorldsOptions& options);

// Returns the exit code: 0 done; throws UsageError for bad input.
int worlds_main(const WorldsOptions& options);

}  // namespace ala::cli

// alad: the ALA command line and daemon. Subcommands: train, evaluate, study, serve.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "ala/input_error.hpp"
#include "cli/arguments.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/study_command.hpp"
#include "cli/train_command.hpp"
#include "daemon/serve_command.hpp"

namespace {

constexpr const char* kUsage = R"(usage: alad COMMAND [OPTIONS]

Evolves Elman recurrent networks that keep an artificial agent alive (the "Autonomous Life
Agent"), by a genetic algorithm.

commands:
  serve      run the daemon: HTTP/JSON API, job queue in SQLite, web dashboard
  train      run a training job here and write its results to a folder
  evaluate   live one genome once and print its life record
  study      run a study (variants x seeds) here and write its result to a folder
`alad COMMAND --help` describes each. Exit codes: 0 success, 2 bad input, 1 other failure.
)";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    std::fputs(kUsage, all.empty() ? stderr : stdout);
    return all.empty() ? 2 : 0;
  }
  const std::string command = all[0];
  const std::vector<std::string> args(all.begin() + 1, all.end());
  try {
    if (command == "train") return ala::cli::train_main(args);
    if (command == "evaluate") return ala::cli::evaluate_main(args);
    if (command == "study") return ala::cli::study_main(args);
    if (command == "serve") return ala::serve_main(args);
    std::fprintf(stderr, "alad: unknown command '%s' (try alad --help)\n", command.c_str());
    return 2;
  } catch (const ala::cli::UsageError& e) {
    std::fprintf(stderr, "alad %s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const ala::InputError& e) {
    std::fprintf(stderr, "alad %s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "alad %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}

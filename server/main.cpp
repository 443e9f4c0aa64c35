// alad: the ALA command line and daemon. Subcommands: train, evaluate, worlds, study, serve. One
// CLI11 parser: the subcommands declare their own options (add_train_options, add_evaluate_options,
// add_serve_flags); serve's and study's arguments are handed on to their own parsers
// (parse_serve_options, which reads them with the same declarations and adds the environment;
// study_main).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ala/input/input_error.hpp"
#include "ala_version.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/study_command.hpp"
#include "cli/train_command.hpp"
#include "cli/usage_error.hpp"
#include "cli/worlds_command.hpp"
#include "daemon/serve_command.hpp"

namespace {

std::string version_text() {
  return std::string("alad ") + ala::kVersion + " (commit " + ala::kGitCommit + ")";
}

// The help of every subcommand starts "usage: alad COMMAND", as the rest of alad's messages do.
void lower_case_usage(CLI::App& app) {
  app.get_formatter()->label("Usage", "usage");
  app.get_formatter()->column_width(24);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Evolves Elman recurrent networks that keep an artificial agent alive (the \"Autonomous\n"
      "Life Agent\"), by a genetic algorithm.",
      "alad");
  lower_case_usage(app);
  app.set_version_flag("--version", version_text(), "print the version and the git commit");
  app.require_subcommand(0, 1);

  ala::cli::TrainOptions train;
  CLI::App* train_cmd =
      app.add_subcommand("train", "run a training job here and write its results to a folder");
  ala::cli::add_train_options(*train_cmd, train);

  ala::cli::EvaluateOptions evaluate;
  CLI::App* evaluate_cmd =
      app.add_subcommand("evaluate", "live one genome once and print its life record");
  ala::cli::add_evaluate_options(*evaluate_cmd, evaluate);

  ala::cli::WorldsOptions worlds;
  CLI::App* worlds_cmd = app.add_subcommand(
      "worlds", "list a job's worlds; with --bound, how many any agent could live in");
  ala::cli::add_worlds_options(*worlds_cmd, worlds);

  // serve's own parser (daemon/serve_options) reads its arguments, so that its flags, help and
  // environment are checked in one place: here they are only passed on, unparsed.
  CLI::App* serve_cmd = app.add_subcommand(
      "serve", "run the daemon: HTTP/JSON API, job queue in SQLite, web dashboard");
  serve_cmd->set_help_flag();
  serve_cmd->prefix_command();

  // study, like serve, parses its own arguments (cli/study_command).
  CLI::App* study_cmd = app.add_subcommand(
      "study", "run a study (variants x seeds) here and write its result to a folder");
  study_cmd->set_help_flag();
  study_cmd->prefix_command();

  // Set after the subcommands, which would inherit it.
  app.footer(
      "`alad COMMAND --help` describes each. Exit codes: 0 success, 2 bad input (one\n"
      "line on stderr names it), 1 other failure.");

  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  std::string command = "alad";
  try {
    if (std::string(argv[1]) == "help") throw CLI::CallForHelp();
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << version_text() << "\n";
    return 0;
  } catch (const CLI::ExtrasError&) {
    // CLI11 lists what it did not expect backwards ("red --colour"): name the first one.
    CLI::App* where = &app;
    for (CLI::App* sub : app.get_subcommands()) where = sub;
    const std::vector<std::string> extra = where->remaining();
    command = where == &app ? "alad" : "alad " + where->get_name();
    const std::string first = extra.empty() ? std::string("?") : extra.front();
    std::fprintf(stderr, "%s: unexpected %s '%s' (see %s --help)\n", command.c_str(),
                 first.starts_with("-") ? "option" : "argument", first.c_str(), command.c_str());
    return 2;
  } catch (const CLI::ParseError& e) {
    for (CLI::App* sub : app.get_subcommands()) command = "alad " + sub->get_name();
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return 2;
  }
  try {
    if (serve_cmd->parsed()) return ala::serve_main(serve_cmd->remaining());
    if (study_cmd->parsed()) {
      command = "alad study";
      return ala::cli::study_main(study_cmd->remaining());
    }
    if (train_cmd->parsed()) {
      command = "alad train";
      return ala::cli::train_main(train);
    }
    if (worlds_cmd->parsed()) {
      command = "alad worlds";
      return ala::cli::worlds_main(worlds);
    }
    if (evaluate_cmd->parsed()) {
      command = "alad evaluate";
      return ala::cli::evaluate_main(evaluate);
    }
    std::cerr << app.help();
    return 2;
  } catch (const ala::cli::UsageError& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const ala::InputError& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return 1;
  }
}

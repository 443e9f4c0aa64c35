#include "cli/worlds_command.hpp"

#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/life/survival_bound.hpp"
#include "ala/world/world.hpp"
#include "cli/input_files.hpp"
#include "cli/usage_error.hpp"

namespace ala::cli {

using nlohmann::json;

void add_worlds_options(CLI::App& worlds, WorldsOptions& o) {
  worlds.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  worlds.add_option("--config", o.config, "the job configuration (default: Table 1)")
      ->type_name("JOB.json");
  worlds.add_option("--world", o.world, "these worlds instead: a world object or a list")
      ->type_name("W.json");
  worlds.add_flag("--test", o.test, "the job's test worlds");
  worlds.add_flag("--bound", o.bound,
                  "search, for each world, whether an agent that knows it could live to\n"
                  "max_age (exact, over position, levels and timers), and the blind bound: the\n"
                  "most of the worlds an agent with the paper's senses could live in");
  worlds.add_flag("--json", o.json, "one JSON document instead of the table");
  worlds.footer(
      "Without --bound it lists the worlds. The blind bound follows the worlds where nothing was\n"
      "sensed yet through every fixed path and grants the rest full knowledge once they differ\n"
      "(docs/generalisation.md).");
}

int worlds_main(const WorldsOptions& o) {
  if (o.test && !o.world.empty()) throw UsageError("--test and --world cannot be given together");
  json raw = o.config.empty() ? json::object() : read_json(o.config);
  if (!o.config.empty()) read_job_config(o.config);  // checks it, naming the file
  std::string source = o.config.empty() ? "configuration" : o.config;
  if (!o.world.empty()) {
    const json w = read_json(o.world);
    raw.erase("world");
    raw.erase("worlds");
    raw.erase("test_worlds");
    raw[w.is_array() ? "worlds" : "world"] = w;
    source = o.world;
  }
  JobConfig c;
  try {
    c = parse_job_config(raw);
  } catch (const InputError& e) {
    throw UsageError(source + ": " + e.what());
  }
  if (o.test && c.test_worlds.empty()) throw UsageError("--test needs --config with test_worlds");
  std::vector<WorldConfig> worlds = o.test ? c.test_worlds : training_worlds(c);
  for (WorldConfig& w : worlds)
    if (!w.start) w.start = std::pair{c.agent.start_row, c.agent.start_col};

  json out = {{"worlds", worlds.size()}, {"max_age", c.agent.max_age}};
  if (!o.bound) {
    json list = json::array();
    for (const WorldConfig& w : worlds)
      list.push_back({{"layout", w.layout},
                      {"start", {w.start->first, w.start->second}},
                      {"topology", to_string(w.topology)}});
    out["list"] = std::move(list);
    if (o.json) {
      std::cout << out.dump() << '\n';
      return 0;
    }
    for (std::size_t i = 0; i < worlds.size(); ++i) {
      std::printf("world %zu (%s, start [%d, %d])\n", i, to_string(worlds[i].topology),
                  worlds[i].start->first, worlds[i].start->second);
      for (const std::string& row : worlds[i].layout) std::printf("  %s\n", row.c_str());
    }
    return 0;
  }

  int survivable = 0, for_ever = 0, undecided = 0;
  std::uint64_t states = 0;
  json each = json::array();
  for (const WorldConfig& w : worlds) {
    const SurvivalVerdict v = can_survive(w, c.agent);
    survivable += v.survivable;
    for_ever += v.for_ever;
    undecided += !v.decided;
    states += v.states;
    each.push_back(v.decided ? json(v.survivable) : json(nullptr));
  }
  out["survivable"] = survivable;
  out["for_ever"] = for_ever;
  out["undecided"] = undecided;
  out["survivable_fraction"] = double(survivable) / double(worlds.size());
  out["states"] = states;
  out["each"] = std::move(each);
  {
    const BlindBound b = blind_bound(worlds, c.agent);
    out["blind"] = {{"survivable", b.survivable},
                    {"fraction", double(b.survivable) / double(worlds.size())},
                    {"decided", b.decided},
                    {"paths", b.nodes}};
    json path = json::array();
    for (int a : b.path) path.push_back(to_string(Action(a)));
    out["blind"]["path"] = std::move(path);
  }
  if (o.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  const double n = double(worlds.size());
  std::printf("%zu worlds, max_age %d\n", worlds.size(), c.agent.max_age);
  std::printf("known world (full knowledge): %d survivable (%.1f%%), %d for ever%s\n", survivable,
              100.0 * survivable / n, for_ever,
              undecided ? (", " + std::to_string(undecided) + " undecided").c_str() : "");
  {
    std::printf("paper's senses (blind bound): at most %d (%.1f%%)%s\n",
                out["blind"]["survivable"].get<int>(),
                100.0 * out["blind"]["fraction"].get<double>(),
                out["blind"]["decided"].get<bool>() ? "" : " (search cut short: an upper bound)");
    std::string path;
    const auto& actions = out["blind"]["path"];
    for (std::size_t i = 0; i < actions.size() && i < 30; ++i)
      path += (path.empty() ? "" : " ") + actions[i].get<std::string>();
    if (actions.size() > 30) path += " ... (" + std::to_string(actions.size()) + " actions)";
    std::printf("  best path until found: %s\n", path.c_str());
  }
  return 0;
}

}  // namespace ala::cli

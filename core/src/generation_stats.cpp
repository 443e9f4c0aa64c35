#include "ala/generation_stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

namespace ala {

bool GenerationStats::same_outcome(const GenerationStats& o) const {
  return run == o.run && generation == o.generation && best == o.best && mean == o.mean &&
         min == o.min && median == o.median && std == o.std && solved == o.solved &&
         agent_steps == o.agent_steps;
}

GenerationStats summarise(std::span<const int> fitness, int max_age) {
  GenerationStats s;
  std::vector<int> sorted(fitness.begin(), fitness.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  s.min = sorted.front();
  s.best = sorted.back();
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (double(sorted[n / 2 - 1]) + sorted[n / 2]);
  double sum = 0;
  for (int f : sorted) sum += f;
  s.mean = sum / double(n);
  double squares = 0;
  for (int f : sorted) squares += (f - s.mean) * (f - s.mean);
  s.std = std::sqrt(squares / double(n));
  s.solved = int(std::count(sorted.begin(), sorted.end(), max_age));
  return s;
}

nlohmann::json to_json(const GenerationStats& s) {
  return {{"run", s.run},       {"generation", s.generation},   {"best", s.best},
          {"mean", s.mean},     {"min", s.min},                 {"median", s.median},
          {"std", s.std},       {"solved", s.solved},           {"agent_steps", s.agent_steps},
          {"elapsed_ms", s.elapsed_ms}};
}

GenerationStats generation_stats_from_json(const nlohmann::json& j) {
  GenerationStats s;
  s.run = j.at("run").get<int>();
  s.generation = j.at("generation").get<int>();
  s.best = j.at("best").get<int>();
  s.mean = j.at("mean").get<double>();
  s.min = j.at("min").get<int>();
  s.median = j.at("median").get<double>();
  s.std = j.at("std").get<double>();
  s.solved = j.at("solved").get<int>();
  s.agent_steps = j.at("agent_steps").get<std::uint64_t>();
  s.elapsed_ms = j.at("elapsed_ms").get<double>();
  return s;
}

}  // namespace ala

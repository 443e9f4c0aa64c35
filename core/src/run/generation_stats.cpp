#include "ala/run/generation_stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

namespace ala {

bool GenerationStats::same_outcome(const GenerationStats& o) const {
  return run == o.run && generation == o.generation && best == o.best && mean == o.mean &&
         min == o.min && median == o.median && std == o.std && solved == o.solved &&
         agent_steps == o.agent_steps && test_mean == o.test_mean &&
         test_survived == o.test_survived;
}

GenerationStats summarise(std::span<const int> fitness, int max_age) {
  return summarise(fitness, max_age, 1);
}

GenerationStats summarise(std::span<const int> fitness, int max_age, int scale) {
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
  if (scale != 1) {
    // Dividing the statistics of the scores by the number of lives gives those of the mean ages.
    const double k = scale;
    s.best /= k;
    s.min /= k;
    s.median /= k;
    s.mean /= k;
    s.std /= k;
  }
  return s;
}

nlohmann::json age_to_json(double age) {
  if (age == std::floor(age) && std::abs(age) < 0x1p53) return std::int64_t(age);
  return age;
}

nlohmann::json to_json(const GenerationStats& s) {
  nlohmann::json j = {{"run", s.run},
                      {"generation", s.generation},
                      {"best", age_to_json(s.best)},
                      {"mean", s.mean},
                      {"min", age_to_json(s.min)},
                      {"median", age_to_json(s.median)},
                      {"std", s.std},
                      {"solved", s.solved},
                      {"agent_steps", s.agent_steps},
                      {"elapsed_ms", s.elapsed_ms}};
  if (s.test_mean) j["test_mean"] = *s.test_mean;
  if (s.test_survived) j["test_survived"] = *s.test_survived;
  return j;
}

GenerationStats generation_stats_from_json(const nlohmann::json& j) {
  GenerationStats s;
  s.run = j.at("run").get<int>();
  s.generation = j.at("generation").get<int>();
  s.best = j.at("best").get<double>();
  s.mean = j.at("mean").get<double>();
  s.min = j.at("min").get<double>();
  s.median = j.at("median").get<double>();
  s.std = j.at("std").get<double>();
  s.solved = j.at("solved").get<int>();
  s.agent_steps = j.at("agent_steps").get<std::uint64_t>();
  s.elapsed_ms = j.at("elapsed_ms").get<double>();
  if (auto it = j.find("test_mean"); it != j.end()) s.test_mean = it->get<double>();
  if (auto it = j.find("test_survived"); it != j.end()) s.test_survived = it->get<double>();
  return s;
}

}  // namespace ala

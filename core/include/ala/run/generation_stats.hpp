// GenerationStats is what a run reports after evaluating one generation (SPEC section 7).
// The ages are a genome's fitness as an age: its mean age over its lives (or its lowest, with
// fitness.aggregate "min"); with one life each they are whole numbers, printed as integers.
// test_mean and test_survived are the run's best genome in the held-out test worlds, present
// only when the job has test worlds. Plain value type.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <nlohmann/json_fwd.hpp>

namespace ala {

struct GenerationStats {
  int run = 0;
  int generation = 0;  // 1-based
  double best = 0;
  double mean = 0;
  double min = 0;
  double median = 0;
  double std = 0;  // population standard deviation
  int solved = 0;  // genomes that reached max_age
  std::uint64_t agent_steps = 0;
  double elapsed_ms = 0;
  std::optional<double> test_mean;      // mean age of the best genome's test lives
  std::optional<double> test_survived;  // the fraction of them that reached max_age

  // Equal in everything but elapsed_ms, the one wall-clock figure.
  bool same_outcome(const GenerationStats& o) const;
};

// Statistics of a generation's fitness values. REQUIRES: !fitness.empty().
GenerationStats summarise(std::span<const int> fitness, int max_age);
// The same for scores (population.hpp): the ages are score / scale, `solved` counts the scores
// equal to solved_score.
GenerationStats summarise(std::span<const int> scores, int solved_score, int scale);

// A JSON number for an age: an integer when it is whole (500, not 500.0).
nlohmann::json age_to_json(double age);

nlohmann::json to_json(const GenerationStats& s);
GenerationStats generation_stats_from_json(const nlohmann::json& j);

}  // namespace ala

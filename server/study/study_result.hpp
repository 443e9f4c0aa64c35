// The result of a study, computed from its runs' own outcomes: per arm the solved count and
// rate with a Wilson 95% interval, generations and wall time to solution, the best age of the
// runs that did not solve, agent-steps, and (for an arm whose jobs have test worlds) its best
// genomes' figures in the held-out test worlds; Fisher's exact test between every pair of arms;
// and a plain-words verdict for one pair. study_result() is a pure function of the study and
// whatever outcomes exist so far, so the same code gives the final result and a live one (while
// a study runs, only finished runs count, and early finishers lean towards the solved ones: the
// verdict says when the result is partial). Plain values; safe to share once built.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/proportions.hpp"
#include "study/study.hpp"

namespace ala::study {

// What one finished run of a study's job reports (summary.json's runs in `alad train`, the
// runs table in the daemon).
struct RunOutcome {
  int job = 0;  // index in Study::jobs
  int run = 0;  // run index within that job
  std::uint64_t seed = 0;
  bool solved = false;
  int generations = 0;  // generations completed
  // The run's best fitness score (Population::fitness): the sum of its lives' ages, or the
  // lowest ("min"); the result reports it as an age, score / fitness_scale of the job.
  int best_score = 0;
  double mean = 0;  // mean age of the last generation
  std::uint64_t agent_steps = 0;
  double wall_ms = 0;  // the run's wall time as its runner measured it
  // The run's best genome in the job's held-out test worlds at its last generation (issue 13;
  // GenerationStats::test_mean, test_survived); empty when the job has no test worlds.
  std::optional<double> test_mean;      // mean age of its test lives
  std::optional<double> test_survived;  // the fraction of them that reached max_age
};

struct Spread {
  double min = 0;
  double median = 0;
  double max = 0;
};

// An arm's best genomes in its held-out test worlds, one per finished run that reports them.
struct TestFigures {
  int lives = 0;                   // test lives of each run's best genome: test worlds x episodes
  int runs = 0;                    // finished runs with test figures
  std::optional<Spread> mean_age;  // test_mean over those runs
  std::optional<Spread> survived;  // test_survived (a fraction) over those runs
  int all_survived = 0;            // runs whose best genome reached max_age in every test life
};

struct ArmResult {
  std::string label;
  int planned = 0;   // runs the study gives this arm
  int finished = 0;  // runs with an outcome
  int solved = 0;
  double rate = 0;                                // solved / finished (0 with none finished)
  Interval wilson;                                // 95%, of solved out of finished
  std::optional<Spread> generations_to_solution;  // over solved runs
  std::optional<Spread> wall_ms_to_solution;      // over solved runs
  std::optional<Spread> failed_best_age;          // over finished runs that did not solve
  std::uint64_t agent_steps = 0;                  // over finished runs
  std::optional<TestFigures> test;                // only for an arm whose jobs have test worlds
};

struct Comparison {
  int a = 0;  // arm indices, a < b
  int b = 0;
  double p_value = 1;  // Fisher's exact test, two-sided
};

struct StudyResult {
  std::vector<ArmResult> arms;
  std::vector<Comparison> comparisons;  // every pair, (0,1), (0,2), ..., (1,2), ...
  std::pair<int, int> verdict_pair{-1, -1};
  std::string verdict;  // plain words for verdict_pair; empty with a single arm
  int runs_planned = 0;
  int runs_finished = 0;
  bool complete() const { return runs_finished == runs_planned; }
};

// Throws std::invalid_argument for an outcome that is not one of the study's runs, a run
// reported twice, or test figures from a run whose job has no test worlds. `pair` (arm indices)
// defaults to the study's `compare`.
StudyResult study_result(const Study& study, std::span<const RunOutcome> outcomes,
                         std::optional<std::pair<int, int>> pair = std::nullopt);

// Fisher's p-value for arms a and b, whatever their order. REQUIRES: a != b, both valid.
double p_value(const StudyResult& r, int a, int b);

// {"runs_planned", "runs_finished", "complete", "arms": [...], "comparisons": [...],
//  "verdict": {"arms": [A, B], "p_value", "text"}}; absent figures are null. An arm's "test" is
// {"lives", "runs", "mean_age", "survived", "all_survived"}, or null without test worlds.
nlohmann::ordered_json to_json(const StudyResult& r);
// One row per arm: arm,variant,<one column per grid field>,planned,finished,solved,rate,
// wilson_low,wilson_high,generations_min,..._median,..._max,wall_ms_min,..., failed_best_min,
// ..., agent_steps; when some arm has test worlds, then test_lives,test_runs,test_mean_min,
// ..._median,..._max,test_survived_min,...,test_all_survived. Empty cells where a figure is
// absent (every test cell of an arm without test worlds).
std::string arms_csv(const Study& study, const StudyResult& r);
// One row per pair: arm_a,arm_b,solved_a,finished_a,solved_b,finished_b,p_value.
std::string comparisons_csv(const StudyResult& r);
// One row per outcome, in job and run order: arm,job,run,seed,solved,generations,best,mean,
// agent_steps,wall_ms; when some arm has test worlds, then test_mean,test_survived (empty for a
// run without them).
std::string runs_csv(const Study& study, std::span<const RunOutcome> outcomes);

}  // namespace ala::study

// A Run is one independent evolution (SPEC section 5): a population, its random generator and
// the best genome found so far. It advances one generation at a time, in two phases, so that a
// caller can spread the first over threads and several runs:
//   1. evaluate(): lives the genomes of a range (disjoint ranges may run on different threads);
//   2. complete_generation(): statistics, best genome, stop test, and breeding of the next
//      population by the configured optimiser (optimiser.hpp; single-threaded; the only user
//      of the random generator).
// step() does both on a ThreadPool. After complete_generation() the run's whole state can be
// saved with checkpoint() and restored with Run::restore(); a restored run continues exactly as
// the original would have.
//
// A genome's fitness is its score over the generation's trials (trial.hpp): every training world,
// `episodes` times. Without slips or a random start the trials never change, and a child that is
// an exact copy of its parent keeps the parent's fitness. With them, every generation draws new
// trials (the same for all its genomes), so every genome lives again; copies of one genome
// within a generation share one set of lives. With test worlds, the run's best genome also lives
// in every test world each generation (GenerationStats::test_mean, best_test()).
// Not thread-safe beyond the evaluate() rule above.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "ala/config/config.hpp"
#include "ala/evolve/population.hpp"
#include "ala/life/life.hpp"
#include "ala/random/random.hpp"
#include "ala/run/generation_stats.hpp"

namespace ala {

class Optimiser;
class PopulationEvaluator;
class ThreadPool;

// A monotonic clock in milliseconds, supplied by the caller (the core reads no clock). An empty
// Clock reports every elapsed_ms as 0.
using Clock = std::function<double()>;

struct BestGenome {
  std::vector<double> genes;
  int fitness = kUnknownFitness;
  int generation = 0;  // the generation it was found in (1-based)
};

// The best genome's lives in the test worlds.
struct TestResult {
  double mean = 0;      // mean age
  double survived = 0;  // fraction that reached max_age
  bool operator==(const TestResult&) const = default;
};

class Run {
 public:
  // A fresh run: generation 0, the first population drawn, nothing evaluated yet.
  // REQUIRES: `config` came from parse_job_config.
  Run(std::shared_ptr<const JobConfig> config, int index);

  // Throws InputError if the bytes are not a checkpoint of this configuration's run `index`.
  static Run restore(std::shared_ptr<const JobConfig> config, int index,
                     std::span<const std::uint8_t> checkpoint);
  std::vector<std::uint8_t> checkpoint() const;
  // For extending a job: the checkpoint of this run as it would stand had its generation limit
  // been higher, the next population bred. Restored under a configuration that differs only in
  // a higher ga.max_generations, the run equals, bit for bit, the run that had that limit from
  // the start. Costs a restore and a breeding.
  // REQUIRES: at_limit().
  std::vector<std::uint8_t> continuation() const;
  // Finished at its generation limit: neither solved (where solving stops it) nor stopped early.
  bool at_limit() const;
  // The exact size in bytes of checkpoint() for any run of `config`, known before the run
  // exists, so that a store can refuse a job whose checkpoints it could not hold.
  // REQUIRES: `config` came from parse_job_config.
  static std::uint64_t checkpoint_size(const JobConfig& config);

  Run(Run&&) noexcept;
  Run& operator=(Run&&) noexcept;
  ~Run();

  int index() const { return index_; }
  std::uint64_t seed() const { return seed_; }
  const JobConfig& config() const { return *config_; }
  int generation() const { return generation_; }  // generations completed
  bool finished() const { return finished_; }
  bool solved() const { return solved_; }
  const BestGenome& best() const { return best_; }
  const Population& population() const { return population_; }
  const Environment& environment() const { return *env_; }
  // The trials of the generation to evaluate next.
  const std::vector<Trial>& trials() const { return trials_; }
  // The best genome's test result of the last completed generation; empty without test worlds.
  const std::optional<TestResult>& best_test() const { return best_test_; }
  // The best genome's fitness as an age: its score / fitness_scale.
  double best_age() const;

  // Phase 1. REQUIRES: !finished().
  void evaluate(PopulationEvaluator& evaluator, std::size_t begin, std::size_t end);
  // Phase 2. REQUIRES: every genome evaluated.
  GenerationStats complete_generation();  // elapsed_ms is left 0 for the caller to set
  // Both phases on `pool`.
  GenerationStats step(ThreadPool& pool, const Clock& clock = {});

  // Ends the run after the generation it completed last (a stop request, or a solved sibling).
  void stop() { finished_ = true; }

 private:
  // Marks every genome that repeats an earlier one of the population (copy_of_), so that it
  // takes that genome's fitness instead of living again. Stochastic lives only.
  void mark_copies();
  TestResult test(int generation) const;
  // What a checkpoint does not hold, derived again after restoring one.
  void restored();
  // After the last generation: the next population, bred from this one.
  void breed();

  std::shared_ptr<const JobConfig> config_;
  std::shared_ptr<const Environment> env_;
  std::shared_ptr<const Environment> test_env_;  // null without test worlds
  bool stochastic_ = false;
  std::vector<Trial> trials_;
  std::vector<std::int32_t> copy_of_;  // -1, or the earlier genome this one repeats
  std::optional<TestResult> best_test_;
  int index_ = 0;
  std::uint64_t seed_ = 0;
  int generation_ = 0;
  bool finished_ = false;
  bool solved_ = false;
  Random rng_{0};
  std::unique_ptr<Optimiser> optimiser_;
  Population population_;
  Population next_;
  BestGenome best_;
  std::atomic<std::uint64_t> pending_steps_{0};

  friend struct CheckpointCodec;
};

// Genome ranges of this size are the unit of parallel evaluation: a multiple of every kernel's
// lanes (2, 4, 8), so that a chunk of short lives (ten steps each) keeps every lane busy to its
// end (with 25, the last ten steps of a chunk lived one genome in eight lanes).
inline constexpr std::size_t kEvaluationChunk = 32;

// Phase 1 of several runs at once: every genome of every run in `runs`, in chunks of
// kEvaluationChunk spread over `pool` (Run::step and Job::step both evaluate this way).
// REQUIRES: no run in `runs` is finished; all have the same population size.
void evaluate_generation(ThreadPool& pool, std::span<Run* const> runs);

}  // namespace ala

// A Run is one independent evolution (SPEC section 5): a population, its random generator and
// the best genome found so far. It advances one generation at a time, in two phases, so that a
// caller can spread the first over threads and several runs:
//   1. evaluate(): lives the genomes of a range (disjoint ranges may run on different threads);
//   2. complete_generation(): statistics, best genome, stop test, and breeding of the next
//      population (single-threaded; the only user of the random generator).
// step() does both on a ThreadPool. After complete_generation() the run's whole state can be
// saved with checkpoint() and restored with Run::restore(); a restored run continues exactly as
// the original would have.
// Not thread-safe beyond the evaluate() rule above.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "ala/config.hpp"
#include "ala/generation_stats.hpp"
#include "ala/life.hpp"
#include "ala/population.hpp"
#include "ala/random.hpp"

namespace ala {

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

class Run {
 public:
  // A fresh run: generation 0, the first population drawn, nothing evaluated yet.
  // REQUIRES: `config` came from parse_job_config.
  Run(std::shared_ptr<const JobConfig> config, int index);

  // Throws InputError if the bytes are not a checkpoint of this configuration's run `index`.
  static Run restore(std::shared_ptr<const JobConfig> config, int index,
                     std::span<const std::uint8_t> checkpoint);
  std::vector<std::uint8_t> checkpoint() const;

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

  // Phase 1. REQUIRES: !finished().
  void evaluate(PopulationEvaluator& evaluator, std::size_t begin, std::size_t end);
  // Phase 2. REQUIRES: every genome evaluated.
  GenerationStats complete_generation();  // elapsed_ms is left 0 for the caller to set
  // Both phases on `pool`.
  GenerationStats step(ThreadPool& pool, const Clock& clock = {});

  // Ends the run after the generation it completed last (a stop request, or a solved sibling).
  void stop() { finished_ = true; }

 private:
  std::shared_ptr<const JobConfig> config_;
  std::shared_ptr<const Environment> env_;
  int index_ = 0;
  std::uint64_t seed_ = 0;
  int generation_ = 0;
  bool finished_ = false;
  bool solved_ = false;
  Random rng_{0};
  Population population_;
  Population next_;
  BestGenome best_;
  std::atomic<std::uint64_t> pending_steps_{0};

  friend struct CheckpointCodec;
};

// Genome ranges of this size are the unit of parallel evaluation.
inline constexpr std::size_t kEvaluationChunk = 25;

// Phase 1 of several runs at once: every genome of every run in `runs`, in chunks of
// kEvaluationChunk spread over `pool` (Run::step and Job::step both evaluate this way).
// REQUIRES: no run in `runs` is finished; all have the same population size.
void evaluate_generation(ThreadPool& pool, std::span<Run* const> runs);

}  // namespace ala

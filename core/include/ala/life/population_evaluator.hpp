// PopulationEvaluator lives many genomes of one Environment fast. It steps several agents at
// once, one per lane of a vector register (2 with SSE2, 4 with AVX2, 8 with AVX-512, the widest
// this processor has, chosen at run time so that one binary runs on any x86-64): the weights of
// the genomes are interleaved gene by gene, so every multiply and add serves every lane, and a
// lane whose agent dies takes the next genome at once. Per lane the arithmetic is exactly the
// reference evaluator's (life.hpp), in the same order, so lives agree bit for bit whatever the
// instruction set.
//
// An evaluator owns scratch buffers: one per thread. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ala/evolve/population.hpp"
#include "ala/life/life.hpp"

namespace ala {

class PopulationEvaluator {
 public:
  // `reference` lives every genome with the plain reference evaluator instead, and lives it
  // even when its fitness is known: the yardstick the benchmarks measure the fast path against.
  enum class Path { fast, reference };
  enum class InstructionSet { baseline, avx2, avx512 };  // in order of width
  // The widest this processor supports.
  static InstructionSet best_instruction_set();

  explicit PopulationEvaluator(const Environment& env, Path path = Path::fast);
  // At most `set` (narrower when the processor lacks it): for tests and benchmarks.
  PopulationEvaluator(const Environment& env, Path path, InstructionSet set);
  ~PopulationEvaluator();
  PopulationEvaluator(const PopulationEvaluator&) = delete;
  PopulationEvaluator& operator=(const PopulationEvaluator&) = delete;

  // Lives genomes [begin, end) of `p` whose fitness is unknown (any genome, on the reference
  // path) in every trial and stores their scores in p.fitness: the sum of the ages, or the
  // lowest age (env.aggregate). Returns the number of agent-steps simulated.
  std::uint64_t evaluate(Population& p, std::size_t begin, std::size_t end,
                         std::span<const Trial> trials);
  // The same in the trials of seed 0, generation 0 (without slips or a random start: every
  // world of the environment, from its start).
  std::uint64_t evaluate(Population& p, std::size_t begin, std::size_t end);

  // Lives the given genomes (each of the environment's genome length) in every trial and writes
  // their lives: lives[g * trials.size() + t].
  void evaluate(std::span<const double* const> genomes, std::span<const Trial> trials,
                std::span<Life> lives);
  // One life each, in the first world from its fixed start.
  void evaluate(std::span<const double* const> genomes, std::span<Life> lives);
  // The same, also recording every life's actions (for checking against the reference).
  void evaluate_traced(std::span<const double* const> genomes, std::span<const Trial> trials,
                       std::span<Life> lives, std::span<std::vector<Action>> actions);
  void evaluate_traced(std::span<const double* const> genomes, std::span<Life> lives,
                       std::span<std::vector<Action>> actions);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Path path_;
};

const char* to_string(PopulationEvaluator::InstructionSet s);

}  // namespace ala

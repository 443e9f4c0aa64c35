// PopulationEvaluator lives many genomes of one Environment fast. It steps four agents at once,
// one per lane of a four-double vector: the weights of the four genomes are interleaved gene by
// gene so that every multiply and add serves four agents, and a lane whose agent dies takes the
// next genome at once, so lanes stay busy. Per lane the arithmetic is exactly the reference
// evaluator's (life.hpp), in the same order, so lives agree bit for bit.
//
// An evaluator owns scratch buffers: one per thread. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ala/life.hpp"
#include "ala/population.hpp"

namespace ala {

class PopulationEvaluator {
 public:
  explicit PopulationEvaluator(const Environment& env);
  ~PopulationEvaluator();
  PopulationEvaluator(const PopulationEvaluator&) = delete;
  PopulationEvaluator& operator=(const PopulationEvaluator&) = delete;

  // Lives genomes [begin, end) of `p` whose fitness is unknown and stores their ages in
  // p.fitness. Returns the number of agent-steps simulated.
  std::uint64_t evaluate(Population& p, std::size_t begin, std::size_t end);

  // Lives the given genomes (each of the environment's genome length) and writes their lives.
  void evaluate(std::span<const double* const> genomes, std::span<Life> lives);
  // The same, also recording every genome's actions (for checking against the reference).
  void evaluate_traced(std::span<const double* const> genomes, std::span<Life> lives,
                       std::span<std::vector<Action>> actions);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ala

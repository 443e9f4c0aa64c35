// An EvolutionStrategy samples `lambda` genomes from a search distribution and moves the
// distribution towards the better ones. Only the ranking of the samples matters (the
// strategies here are rank-based), so the same object optimises an agent's age (an integer)
// or any real function: tests drive it on sphere and Rosenbrock functions directly.
//
// The update recomputes every sample's step from the genomes it is given (never from values
// kept since sampling), so a strategy restored from its saved state next to the saved genomes
// updates exactly as the original.
// Not thread-safe.
#pragma once

#include <cstddef>
#include <span>

#include "ala/evolve/optimiser_state.hpp"
#include "ala/random/random.hpp"

namespace ala {

class EvolutionStrategy {
 public:
  virtual ~EvolutionStrategy() = default;
  virtual std::size_t dimension() const = 0;
  virtual std::size_t lambda() const = 0;
  // Writes lambda() genomes, genome k at genomes[k * dimension()].
  virtual void sample(Random& rng, std::span<double> genomes) const = 0;
  // `ranking` lists the genomes of the last sample() from best to worst (a permutation of
  // 0 .. lambda() - 1).
  virtual void update(std::span<const double> genomes, std::span<const std::size_t> ranking) = 0;
  virtual std::span<const double> mean() const = 0;
  virtual void save(StateWriter&) const = 0;
  virtual void load(StateReader&) = 0;
};

}  // namespace ala

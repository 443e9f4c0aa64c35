// Breeding builds the next generation from an evaluated one (SPEC section 5, step 4):
//
//   copy the `elitism` fittest genomes unchanged
//   while the new population is not full:
//     draw u in [0, 1)
//     u < crossover_rate                  -> two tournament parents, cross them, keep two
//                                            children (one if only one slot is left)
//     u < crossover_rate + mutation_rate  -> one tournament parent, each gene replaced by a
//                                            fresh uniform value with gene_mutation_probability
//                                            (the gaps between mutated genes are drawn from
//                                            their geometric distribution: same law, fewer draws)
//     otherwise                           -> one tournament parent, copied
//
// A tournament draws tournament_size genomes uniformly with replacement; the fittest wins, ties
// to the first drawn. Crossover cut points are uniform in [1, L-1]. A child that is bit-for-bit a
// copy of a parent inherits the parent's fitness, so it is not lived again.
// Not thread-safe; draws only from the Random it is given.
#pragma once

#include <cmath>
#include <cstddef>

#include "ala/evolve/ga_config.hpp"
#include "ala/evolve/population.hpp"
#include "ala/random/random.hpp"

namespace ala {

// Index of a tournament winner. REQUIRES: every fitness in `p` is known.
std::size_t tournament(const Population& p, int size, Random& rng);

// Writes the children of parents a and b of `cur` into slots `first` and, if keep_second,
// `first + 1` of `next`; a child identical to a parent keeps the parent's fitness, any other
// child's is unknown. REQUIRES: genome length >= 2.
void cross(const Population& cur, std::size_t a, std::size_t b, CrossoverKind kind, Random& rng,
           Population& next, std::size_t first, bool keep_second);
// cross() without the fitness: only the children's genes are written, from the same draws.
void cross_genes(const Population& cur, std::size_t a, std::size_t b, CrossoverKind kind,
                 Random& rng, Population& next, std::size_t first, bool keep_second);
// The fitness a child inherits: that of parent a or b of `cur` if it is bit-for-bit that parent,
// else kUnknownFitness.
int inherited_fitness(const Population& cur, std::size_t a, std::size_t b, const double* child);

// Each gene mutates independently with probability p, so the number of genes skipped before the
// next mutation is geometric: floor(log(u) / log(1 - p)) for u uniform in (0, 1]. Drawing the
// gaps costs one random number per mutated gene instead of one per gene.
class MutationGaps {
 public:
  MutationGaps(double p, std::size_t length)
      : length_(length),
        log_keep_(p < 1.0 ? std::log1p(-p) : 0.0),
        never_(p <= 0.0),
        always_(p >= 1.0) {}

  std::size_t skip(Random& rng) const {
    if (never_) return length_;
    if (always_) return 0;
    const double gap = std::floor(std::log1p(-rng.uniform01()) / log_keep_);
    return gap < double(length_) ? std::size_t(gap) : length_;
  }

 private:
  std::size_t length_;
  double log_keep_;
  bool never_;
  bool always_;
};

// Fills `next` (same size and genome length as `current`) from `current`.
// REQUIRES: every fitness in `current` is known; `ga` is valid.
void breed(const Population& current, const GaConfig& ga, Random& rng, Population& next);

}  // namespace ala

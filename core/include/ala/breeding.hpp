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

#include "ala/config.hpp"
#include "ala/population.hpp"
#include "ala/random.hpp"

namespace ala {

// Index of a tournament winner. REQUIRES: every fitness in `p` is known.
std::size_t tournament(const Population& p, int size, Random& rng);

// Fills `next` (same size and genome length as `current`) from `current`.
// REQUIRES: every fitness in `current` is known; `ga` is valid.
void breed(const Population& current, const GaConfig& ga, Random& rng, Population& next);

}  // namespace ala

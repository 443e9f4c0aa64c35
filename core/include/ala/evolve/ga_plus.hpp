// GaPlus is the (mu + lambda) genetic algorithm, mu = lambda = ga.population: parents and
// children compete and the best mu survive, so the best genome found is never lost (the
// reinsertion pagmo2's sga calls "pure elitism"). One generation:
//
//   survivors = the best mu of (children, parents), children first among equals, so that a
//               population on a plateau keeps drifting to new genomes (a surviving child takes
//               the slot of a parent that did not survive: only new genomes are copied)
//   while the children are not lambda:
//     a, b = two tournament winners among the survivors (ga.tournament_size)
//     with ga.crossover_rate: cross a and b (ga.crossover) into two children, else copy them
//     mutate each child: each gene with ga.gene_mutation_probability, either replaced by a
//     fresh uniform value in [-1, 1] ("replace") or moved by sigma * N(0, 1) ("gaussian")
//
// Breeding is kept cheap beside the fast evaluator: the mutated genes are found by geometric
// gaps looked up in a table (MutationGapTable), the normal numbers come from a ziggurat
// (NormalZiggurat), and a child is compared with its parents (to inherit a known fitness) only
// in the rare case that no gene of it mutated.
//
// ga.mutation_rate, ga.reproduction_rate and ga.elitism have no role here (every child is
// mutated; survival is elitist). The first generation is drawn as the paper's GA draws it.
// Not thread-safe; draws only from the Random it is given.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/evolve/ga_config.hpp"
#include "ala/evolve/mutation_gap_table.hpp"
#include "ala/evolve/optimiser.hpp"
#include "ala/evolve/optimiser_config.hpp"

namespace ala {

class GaPlus final : public Optimiser {
 public:
  // REQUIRES: `c` came from parse_job_config with optimiser.kind == ga_plus.
  explicit GaPlus(const JobConfig& c);

  void first_generation(Random& rng, Population& p) override;
  void next_generation(const Population& evaluated, Random& rng, Population& next) override;
  void save(StateWriter& w) const override;
  void load(StateReader& r) override;

  // The mu survivors the next children are bred from, in no particular order (empty before
  // the first generation is evaluated).
  const Population& parents() const { return parents_; }

 private:
  void select_survivors(const Population& children);
  // Mutates the child in `slot`; whether any gene changed.
  bool mutate(Random& rng, Population& next, std::size_t slot) const;

  GaConfig ga_;
  OptimiserConfig opt_;
  MutationGapTable gaps_;
  Population parents_;
  // select_survivors()'s scratch, kept to spare an allocation a generation.
  std::vector<std::uint64_t> ranked_;
  std::vector<char> parent_survives_;
};

}  // namespace ala

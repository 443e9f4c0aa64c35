#include "ala/evolve/ga_plus.hpp"

#include <algorithm>
#include <climits>

#include "ala/config/config.hpp"
#include "ala/evolve/breeding.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/random/normal_ziggurat.hpp"

namespace ala {

GaPlus::GaPlus(const JobConfig& c)
    : ga_(c.ga),
      opt_(c.optimiser),
      gaps_(c.ga.gene_mutation_probability, genome_length(c.network)) {}

void GaPlus::first_generation(Random& rng, Population& p) {
  for (double& g : p.genes) g = rng.gene();
  parents_ = Population(0, p.length);
}

void GaPlus::select_survivors(const Population& children) {
  if (parents_.size() == 0) {
    parents_ = children;
    return;
  }
  const std::size_t L = children.length, mu = parents_.size();
  // Candidates 0 .. lambda-1 are the children, lambda .. the parents, ranked by age, then by
  // candidate number (children ahead of parents of the same age). Both go into one key, higher
  // age first, so a plain sort of distinct keys gives that order.
  const std::size_t lambda = children.size();
  ranked_.resize(lambda + mu);
  for (std::size_t k = 0; k < lambda + mu; ++k) {
    const int fitness = k < lambda ? children.fitness[k] : parents_.fitness[k - lambda];
    ranked_[k] = (std::uint64_t(unsigned(INT_MAX - fitness)) << 32) | std::uint64_t(k);
  }
  std::sort(ranked_.begin(), ranked_.end());
  auto candidate = [&](std::size_t s) { return std::size_t(ranked_[s] & 0xffffffffu); };
  // Surviving parents stay where they are; surviving children take, in rank order, the slots
  // of the parents that did not survive (in slot order). Only the new genomes are copied.
  parent_survives_.assign(mu, 0);
  for (std::size_t s = 0; s < mu; ++s)
    if (candidate(s) >= lambda) parent_survives_[candidate(s) - lambda] = 1;
  std::size_t free_slot = 0;
  for (std::size_t s = 0; s < mu; ++s) {
    const std::size_t k = candidate(s);
    if (k >= lambda) continue;
    while (parent_survives_[free_slot]) ++free_slot;
    std::copy_n(children.genome(k).data(), L, parents_.genome(free_slot).data());
    parents_.fitness[free_slot] = children.fitness[k];
    ++free_slot;
  }
}

bool GaPlus::mutate(Random& shared_rng, Population& next, std::size_t slot) const {
  const std::size_t L = next.length;
  double* child = next.genome(slot).data();
  bool changed = false;
  // A local copy of the generator, so that its four words can stay in registers while the
  // child's genes are written (the compiler cannot tell they do not alias).
  Random rng = shared_rng;
  if (opt_.mutation == MutationKind::replace) {
    for (std::size_t g = gaps_.skip(rng); g < L; g += 1 + gaps_.skip(rng)) {
      const double before = child[g];
      child[g] = rng.gene();
      changed = changed || child[g] != before;
    }
  } else {
    const NormalZiggurat& normal = NormalZiggurat::instance();
    for (std::size_t g = gaps_.skip(rng); g < L; g += 1 + gaps_.skip(rng)) {
      const double before = child[g];
      child[g] = before + opt_.sigma * normal.draw(rng);
      changed = changed || child[g] != before;
    }
  }
  shared_rng = rng;
  return changed;
}

void GaPlus::next_generation(const Population& evaluated, Random& rng, Population& next) {
  select_survivors(evaluated);
  const std::size_t P = next.size(), L = next.length;
  for (std::size_t slot = 0; slot < P; slot += 2) {
    const std::size_t a = tournament(parents_, ga_.tournament_size, rng);
    const std::size_t b = tournament(parents_, ga_.tournament_size, rng);
    const bool both = slot + 1 < P;
    const bool crossed = rng.chance(ga_.crossover_rate);
    if (crossed) {
      cross_genes(parents_, a, b, ga_.crossover, rng, next, slot, both);
    } else {
      std::copy_n(parents_.genome(a).data(), L, next.genome(slot).data());
      if (both) std::copy_n(parents_.genome(b).data(), L, next.genome(slot + 1).data());
    }
    // A mutated child is new (almost always: p = 0.02 leaves all 540 genes alone once in
    // 55 000 children); one left alone keeps a parent's fitness if it is a copy of one.
    auto settle = [&](std::size_t s, std::size_t parent) {
      if (mutate(rng, next, s))
        next.fitness[s] = kUnknownFitness;
      else if (crossed)
        next.fitness[s] = inherited_fitness(parents_, a, b, next.genome(s).data());
      else
        next.fitness[s] = parents_.fitness[parent];
    };
    settle(slot, a);
    if (both) settle(slot + 1, b);
  }
}

void GaPlus::save(StateWriter& w) const {
  w.u64(parents_.size());
  w.doubles(parents_.genes);
  w.ints(parents_.fitness);
}

void GaPlus::load(StateReader& r) {
  const std::uint64_t mu = r.u64();
  if (mu != 0) r.expect(mu, std::uint64_t(ga_.population));
  parents_ = Population(std::size_t(mu), parents_.length);
  r.doubles(parents_.genes);
  r.ints(parents_.fitness);
}

}  // namespace ala

#include "ala/ga_plus.hpp"

#include <algorithm>
#include <numeric>

#include "ala/breeding.hpp"

namespace ala {

GaPlus::GaPlus(const JobConfig& c) : ga_(c.ga), opt_(c.optimiser) {}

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
  // Candidates 0 .. lambda-1 are the children, lambda .. the parents: the stable sort keeps
  // children ahead of parents of the same age.
  const std::size_t lambda = children.size();
  auto fitness = [&](std::size_t k) {
    return k < lambda ? children.fitness[k] : parents_.fitness[k - lambda];
  };
  std::vector<std::size_t> order(lambda + mu);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return fitness(x) > fitness(y); });
  // Surviving parents stay where they are; surviving children take, in rank order, the slots
  // of the parents that did not survive (in slot order). Only the new genomes are copied.
  std::vector<char> parent_survives(mu, 0);
  for (std::size_t s = 0; s < mu; ++s)
    if (order[s] >= lambda) parent_survives[order[s] - lambda] = 1;
  std::size_t free_slot = 0;
  for (std::size_t s = 0; s < mu; ++s) {
    const std::size_t k = order[s];
    if (k >= lambda) continue;
    while (parent_survives[free_slot]) ++free_slot;
    std::copy_n(children.genome(k).data(), L, parents_.genome(free_slot).data());
    parents_.fitness[free_slot] = children.fitness[k];
    ++free_slot;
  }
}

void GaPlus::mutate(Random& rng, Population& next, std::size_t slot) const {
  const std::size_t L = next.length;
  const MutationGaps gaps(ga_.gene_mutation_probability, L);
  double* child = next.genome(slot).data();
  bool changed = false;
  for (std::size_t g = gaps.skip(rng); g < L; g += 1 + gaps.skip(rng)) {
    const double before = child[g];
    child[g] = opt_.mutation == MutationKind::replace ? rng.gene()
                                                      : before + opt_.sigma * rng.normal();
    changed = changed || child[g] != before;
  }
  if (changed) next.fitness[slot] = kUnknownFitness;
}

void GaPlus::next_generation(const Population& evaluated, Random& rng, Population& next) {
  select_survivors(evaluated);
  const std::size_t P = next.size(), L = next.length;
  for (std::size_t slot = 0; slot < P; slot += 2) {
    const std::size_t a = tournament(parents_, ga_.tournament_size, rng);
    const std::size_t b = tournament(parents_, ga_.tournament_size, rng);
    const bool both = slot + 1 < P;
    if (rng.chance(ga_.crossover_rate)) {
      cross(parents_, a, b, ga_.crossover, rng, next, slot, both);
    } else {
      std::copy_n(parents_.genome(a).data(), L, next.genome(slot).data());
      next.fitness[slot] = parents_.fitness[a];
      if (both) {
        std::copy_n(parents_.genome(b).data(), L, next.genome(slot + 1).data());
        next.fitness[slot + 1] = parents_.fitness[b];
      }
    }
    mutate(rng, next, slot);
    if (both) mutate(rng, next, slot + 1);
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

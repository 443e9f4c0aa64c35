#include "ala/evolve/breeding.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace ala {
namespace {

bool same_genes(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

}  // namespace

int inherited_fitness(const Population& cur, std::size_t a, std::size_t b, const double* child) {
  if (same_genes(child, cur.genome(a).data(), cur.length)) return cur.fitness[a];
  if (same_genes(child, cur.genome(b).data(), cur.length)) return cur.fitness[b];
  return kUnknownFitness;
}

void cross(const Population& cur, std::size_t a, std::size_t b, CrossoverKind kind, Random& rng,
           Population& next, std::size_t first, bool keep_second) {
  cross_genes(cur, a, b, kind, rng, next, first, keep_second);
  // A child identical to a parent keeps that parent's known fitness.
  next.fitness[first] = inherited_fitness(cur, a, b, next.genome(first).data());
  if (keep_second)
    next.fitness[first + 1] = inherited_fitness(cur, a, b, next.genome(first + 1).data());
}

void cross_genes(const Population& cur, std::size_t a, std::size_t b, CrossoverKind kind,
                 Random& rng, Population& next, std::size_t first, bool keep_second) {
  const std::size_t L = cur.length;
  const double* pa = cur.genome(a).data();
  const double* pb = cur.genome(b).data();
  double* c1 = next.genome(first).data();
  double* c2 = keep_second ? next.genome(first + 1).data() : nullptr;

  // Child 1 takes a's genes outside the swapped part [lo, hi) and b's inside it; child 2 the
  // reverse.
  auto swap_range = [&](std::size_t lo, std::size_t hi) {
    std::copy(pa, pa + lo, c1);
    std::copy(pb + lo, pb + hi, c1 + lo);
    std::copy(pa + hi, pa + L, c1 + hi);
    if (!c2) return;
    std::copy(pb, pb + lo, c2);
    std::copy(pa + lo, pa + hi, c2 + lo);
    std::copy(pb + hi, pb + L, c2 + hi);
  };
  switch (kind) {
    case CrossoverKind::one_point: {
      const std::size_t cut = 1 + rng.below(std::uint32_t(L - 1));
      swap_range(cut, L);
      break;
    }
    case CrossoverKind::two_point: {
      std::size_t lo = 1 + rng.below(std::uint32_t(L - 1));
      std::size_t hi = 1 + rng.below(std::uint32_t(L - 1));
      if (lo > hi) std::swap(lo, hi);
      swap_range(lo, hi);
      break;
    }
    case CrossoverKind::uniform:
      for (std::size_t g = 0; g < L; ++g) {
        const bool swapped = rng.chance(0.5);
        c1[g] = swapped ? pb[g] : pa[g];
        if (c2) c2[g] = swapped ? pa[g] : pb[g];
      }
      break;
  }
}

std::size_t tournament(const Population& p, int size, Random& rng) {
  const auto n = std::uint32_t(p.size());
  std::size_t winner = rng.below(n);
  for (int k = 1; k < size; ++k) {
    const std::size_t rival = rng.below(n);
    if (p.fitness[rival] > p.fitness[winner]) winner = rival;
  }
  return winner;
}

void breed(const Population& cur, const GaConfig& ga, Random& rng, Population& next) {
  const std::size_t P = cur.size(), L = cur.length;
  const MutationGaps mutations(ga.gene_mutation_probability, L);
  std::size_t slot = 0;

  if (ga.elitism > 0) {
    std::vector<std::size_t> order(P);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return cur.fitness[x] > cur.fitness[y]; });
    for (; slot < std::size_t(ga.elitism); ++slot) {
      std::copy_n(cur.genome(order[slot]).data(), L, next.genome(slot).data());
      next.fitness[slot] = cur.fitness[order[slot]];
    }
  }

  while (slot < P) {
    const double u = rng.uniform01();
    if (u < ga.crossover_rate) {
      const std::size_t a = tournament(cur, ga.tournament_size, rng);
      const std::size_t b = tournament(cur, ga.tournament_size, rng);
      const bool both = slot + 1 < P;
      cross(cur, a, b, ga.crossover, rng, next, slot, both);
      slot += both ? 2 : 1;
    } else if (u < ga.crossover_rate + ga.mutation_rate) {
      const std::size_t a = tournament(cur, ga.tournament_size, rng);
      const double* parent = cur.genome(a).data();
      double* child = next.genome(slot).data();
      std::copy_n(parent, L, child);
      bool changed = false;
      for (std::size_t g = mutations.skip(rng); g < L; g += 1 + mutations.skip(rng)) {
        child[g] = rng.gene();
        changed = changed || child[g] != parent[g];
      }
      next.fitness[slot] = changed ? kUnknownFitness : cur.fitness[a];
      ++slot;
    } else {
      const std::size_t a = tournament(cur, ga.tournament_size, rng);
      std::copy_n(cur.genome(a).data(), L, next.genome(slot).data());
      next.fitness[slot] = cur.fitness[a];
      ++slot;
    }
  }
}

}  // namespace ala

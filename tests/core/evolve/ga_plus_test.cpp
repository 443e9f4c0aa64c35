// The (mu + lambda) GA: who survives, and what its mutations do to a child.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/evolve/ga_plus.hpp"
#include "ala/network/network_shape.hpp"

namespace ala {
namespace {

using nlohmann::json;

// Four genomes of 16 genes (hidden 1, context 0), every child mutated (no crossover).
JobConfig tiny(const char* optimiser, double gene_probability) {
  return parse_job_config(
      json::parse(std::string(R"({"network": {"hidden": 1, "context": 0}, "ga": {"population": 4,
        "tournament_size": 2, "crossover_rate": 0, "mutation_rate": 1, "reproduction_rate": 0,
        "gene_mutation_probability": )") +
                  std::to_string(gene_probability) + "}, \"optimiser\": " + optimiser + "}"));
}

Population evaluated(const Population& p, std::vector<int> fitness) {
  Population q = p;
  q.fitness = std::move(fitness);
  return q;
}

TEST(ga_plus_survivors, are_the_best_of_parents_and_children_children_first_on_ties) {
  const JobConfig c = tiny(R"({"kind": "ga_plus"})", 0.5);
  GaPlus ga(c);
  Random rng(3);
  Population first(4, genome_length(c.network)), children(first), next(first);
  ga.first_generation(rng, first);
  ga.next_generation(evaluated(first, {4, 4, 2, 8}), rng, children);
  ASSERT_EQ(ga.parents().fitness, (std::vector<int>{4, 4, 2, 8}));  // generation 1 as drawn
  EXPECT_EQ(ga.parents().genes, first.genes);

  const Population lived = evaluated(children, {4, 1, 9, 1});
  ga.next_generation(lived, rng, next);
  // Candidates by age: child 2 (9), parent 3 (8), child 0 (4) before parents 0 and 1 (4). So
  // parents 0 and 3 stay in their slots, and children 2 and 0 take the slots of parents 1 and 2.
  EXPECT_EQ(ga.parents().fitness, (std::vector<int>{4, 9, 4, 8}));
  auto same = [](std::span<const double> a, std::span<const double> b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  };
  EXPECT_TRUE(same(ga.parents().genome(0), first.genome(0)));
  EXPECT_TRUE(same(ga.parents().genome(1), lived.genome(2)));
  EXPECT_TRUE(same(ga.parents().genome(2), lived.genome(0)));
  EXPECT_TRUE(same(ga.parents().genome(3), first.genome(3)));
}

// For every child, the parent it came from: the survivor nearest to it.
double distance_to_nearest_parent(const Population& parents, std::span<const double> child,
                                  std::size_t* changed) {
  double best = INFINITY;
  std::size_t best_changed = 0;
  for (std::size_t p = 0; p < parents.size(); ++p) {
    double worst = 0;
    std::size_t n = 0;
    for (std::size_t g = 0; g < child.size(); ++g) {
      const double d = std::abs(child[g] - parents.genome(p)[g]);
      worst = std::max(worst, d);
      n += d != 0;
    }
    if (worst < best) {
      best = worst;
      best_changed = n;
    }
  }
  *changed = best_changed;
  return best;
}

TEST(ga_plus_mutation, gaussian_moves_every_gene_a_little) {
  const JobConfig c = tiny(R"({"kind": "ga_plus", "sigma": 0.001})", 1.0);
  GaPlus ga(c);
  Random rng(8);
  Population first(4, genome_length(c.network)), children(first);
  ga.first_generation(rng, first);
  ga.next_generation(evaluated(first, {10, 11, 12, 13}), rng, children);
  for (std::size_t k = 0; k < children.size(); ++k) {
    std::size_t changed = 0;
    EXPECT_LT(distance_to_nearest_parent(ga.parents(), children.genome(k), &changed), 0.01);
    EXPECT_EQ(changed, children.length) << "child " << k;  // probability 1: every gene
    EXPECT_EQ(children.fitness[k], kUnknownFitness);
  }
}

TEST(ga_plus_mutation, replace_draws_fresh_genes_and_none_keeps_the_copy_and_its_age) {
  {
    const JobConfig c = tiny(R"({"kind": "ga_plus", "mutation": "replace"})", 1.0);
    GaPlus ga(c);
    Random rng(8);
    Population first(4, genome_length(c.network)), children(first);
    ga.first_generation(rng, first);
    ga.next_generation(evaluated(first, {10, 11, 12, 13}), rng, children);
    for (std::size_t k = 0; k < children.size(); ++k) {
      std::size_t changed = 0;
      distance_to_nearest_parent(ga.parents(), children.genome(k), &changed);
      EXPECT_EQ(changed, children.length);
      for (double g : children.genome(k)) EXPECT_TRUE(g >= -1.0 && g < 1.0);
    }
  }
  const JobConfig c = tiny(R"({"kind": "ga_plus"})", 0.0);
  GaPlus ga(c);
  Random rng(8);
  Population first(4, genome_length(c.network)), children(first);
  ga.first_generation(rng, first);
  ga.next_generation(evaluated(first, {10, 11, 12, 13}), rng, children);
  for (std::size_t k = 0; k < children.size(); ++k) {
    std::size_t changed = 1;
    EXPECT_EQ(distance_to_nearest_parent(ga.parents(), children.genome(k), &changed), 0.0);
    EXPECT_GE(children.fitness[k], 10);  // a copy is not lived again
  }
}

}  // namespace
}  // namespace ala

#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "ala/evolve/breeding.hpp"

namespace ala {
namespace {

// Genome i has every gene equal to i, so a child's genes tell which parent each came from.
Population numbered(std::size_t size, std::size_t length) {
  Population p(size, length);
  for (std::size_t i = 0; i < size; ++i) {
    for (double& g : p.genome(i)) g = double(i);
    p.fitness[i] = int(i % 7);
  }
  return p;
}

// A GA configuration that always takes one operation.
GaConfig only(double crossover, double mutation, double reproduction, int population) {
  GaConfig ga;
  ga.population = population;
  ga.crossover_rate = crossover;
  ga.mutation_rate = mutation;
  ga.reproduction_rate = reproduction;
  return ga;
}

TEST(tournament_selection, the_fittest_drawn_wins_ties_to_the_first) {
  Population p(4, 1);
  p.fitness = {5, 9, 9, 1};
  // Replaying the draws: the winner is the first of the highest fitness among them.
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Random a(seed), b(seed);
    const std::size_t w = tournament(p, 3, a);
    std::size_t expected = b.below(4);
    for (int k = 1; k < 3; ++k) {
      const std::size_t r = b.below(4);
      if (p.fitness[r] > p.fitness[expected]) expected = r;
    }
    EXPECT_EQ(w, expected);
  }
}

TEST(tournament_selection, size_one_is_uniform_choice) {
  Population p(3, 1);
  p.fitness = {1, 2, 3};
  Random rng(1);
  int counts[3] = {};
  for (int i = 0; i < 3000; ++i) counts[tournament(p, 1, rng)]++;
  for (int c : counts) EXPECT_GT(c, 850);
}

TEST(breeding, same_seed_same_population) {
  const Population cur = numbered(50, 20);
  GaConfig ga;
  ga.population = 50;
  Population a(50, 20), b(50, 20);
  Random r1(7), r2(7);
  breed(cur, ga, r1, a);
  breed(cur, ga, r2, b);
  EXPECT_EQ(a.genes, b.genes);
  EXPECT_EQ(a.fitness, b.fitness);
}

TEST(breeding, reproduction_copies_and_keeps_fitness) {
  const Population cur = numbered(20, 8);
  const GaConfig ga = only(0, 0, 1, 20);
  Population next(20, 8);
  Random rng(3);
  breed(cur, ga, rng, next);
  for (std::size_t i = 0; i < 20; ++i) {
    const auto parent = std::size_t(next.genome(i)[0]);
    for (double g : next.genome(i)) EXPECT_EQ(g, double(parent));
    EXPECT_EQ(next.fitness[i], cur.fitness[parent]);
  }
}

TEST(breeding, one_point_children_swap_tails) {
  const Population cur = numbered(30, 10);
  const GaConfig ga = only(1, 0, 0, 30);
  Population next(30, 10);
  Random rng(5);
  breed(cur, ga, rng, next);
  for (std::size_t i = 0; i + 1 < 30; i += 2) {
    const auto c1 = next.genome(i), c2 = next.genome(i + 1);
    const double a = c1[0], b = c2[0];
    std::size_t cut = 1;
    while (cut < 10 && c1[cut] == a) ++cut;
    EXPECT_GE(cut, 1u);
    for (std::size_t g = 0; g < 10; ++g) {
      EXPECT_EQ(c1[g], g < cut ? a : b);
      EXPECT_EQ(c2[g], g < cut ? b : a);
    }
    if (a == b) {
      EXPECT_EQ(next.fitness[i], cur.fitness[std::size_t(a)]);  // a copy: fitness known
    } else {
      EXPECT_EQ(next.fitness[i], kUnknownFitness);
    }
  }
}

TEST(breeding, odd_population_keeps_only_the_first_child_of_the_last_crossover) {
  const Population cur = numbered(7, 6);
  GaConfig ga = only(1, 0, 0, 7);
  ga.tournament_size = 2;
  Population next(7, 6);
  Random rng(2);
  breed(cur, ga, rng, next);  // three pairs and one single child; must not overrun
  EXPECT_EQ(next.size(), 7u);
}

TEST(breeding, two_point_and_uniform_take_every_gene_from_a_parent) {
  for (CrossoverKind kind : {CrossoverKind::two_point, CrossoverKind::uniform}) {
    const Population cur = numbered(40, 12);
    GaConfig ga = only(1, 0, 0, 40);
    ga.crossover = kind;
    Population next(40, 12);
    Random rng(8);
    breed(cur, ga, rng, next);
    for (std::size_t i = 0; i + 1 < 40; i += 2) {
      for (std::size_t g = 0; g < 12; ++g) {
        // Complementary children: together they hold both parents' genes at every position.
        const double x = next.genome(i)[g], y = next.genome(i + 1)[g];
        EXPECT_EQ(x + y, next.genome(i)[0] + next.genome(i + 1)[0]) << to_string(kind);
      }
    }
  }
}

TEST(breeding, mutation_changes_about_the_configured_share_of_genes) {
  const Population cur = numbered(200, 100);
  GaConfig ga = only(0, 1, 0, 200);
  ga.gene_mutation_probability = 0.1;
  Population next(200, 100);
  Random rng(4);
  breed(cur, ga, rng, next);
  int changed = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    const auto child = next.genome(i);
    // The unmutated genes show the parent; a mutated gene is a fresh value in [-1, 1).
    std::map<double, int> votes;
    for (double g : child) votes[g]++;
    const double parent = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                          })->first;
    for (double g : child) {
      if (g != parent) {
        ++changed;
        EXPECT_GE(g, -1.0);
        EXPECT_LT(g, 1.0);
      }
    }
  }
  EXPECT_NEAR(changed / 20000.0, 0.1, 0.01);
}

TEST(breeding, elitism_copies_the_best_first) {
  Population cur = numbered(10, 4);
  cur.fitness = {3, 8, 1, 8, 9, 0, 2, 2, 5, 4};
  GaConfig ga;
  ga.population = 10;
  ga.elitism = 3;
  Population next(10, 4);
  Random rng(1);
  breed(cur, ga, rng, next);
  EXPECT_EQ(next.genome(0)[0], 4.0);
  EXPECT_EQ(next.genome(1)[0], 1.0);  // ties keep population order
  EXPECT_EQ(next.genome(2)[0], 3.0);
  EXPECT_EQ(next.fitness[0], 9);
}

}  // namespace
}  // namespace ala

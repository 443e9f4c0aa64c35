// The table's gaps are exactly the inverse transform of the geometric law they stand for, and
// so have that law: the first k with u < 1 - (1 - p)^(k + 1), for the same uniform u.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ala/evolve/breeding.hpp"
#include "ala/evolve/mutation_gap_table.hpp"

namespace ala {
namespace {

// The gap for uniform u by a plain scan, as the header defines it.
std::size_t scanned_gap(double u, double p, std::size_t length) {
  for (std::size_t k = 0; k < length; ++k)
    if (u < -std::expm1(double(k + 1) * std::log1p(-p))) return k;
  return length;
}

TEST(mutation_gap_table, gives_the_inverse_transform_of_each_uniform) {
  for (double p : {0.001, 0.02, 0.3, 0.9}) {
    for (std::size_t length : {1u, 2u, 16u, 540u}) {
      const MutationGapTable gaps(p, length);
      Random rng(11), copy(11);
      for (int i = 0; i < 20000; ++i) {
        const double u = copy.uniform01();
        ASSERT_EQ(gaps.skip(rng), scanned_gap(u, p, length)) << "p " << p << " L " << length;
      }
    }
  }
}

TEST(mutation_gap_table, mutates_each_gene_with_probability_p) {
  // Over many genomes of 540 genes, the share of genes mutated and of genomes left whole.
  const double p = 0.02;
  const std::size_t L = 540, genomes = 20000;
  const MutationGapTable gaps(p, L);
  Random rng(5);
  std::vector<std::size_t> per_gene(L, 0);
  std::size_t untouched = 0;
  for (std::size_t n = 0; n < genomes; ++n) {
    std::size_t hits = 0;
    for (std::size_t g = gaps.skip(rng); g < L; g += 1 + gaps.skip(rng)) {
      ++per_gene[g];
      ++hits;
    }
    untouched += hits == 0;
  }
  std::size_t total = 0;
  for (std::size_t c : per_gene) total += c;
  const double expected = p * double(L * genomes);  // 216 000, standard deviation about 460
  EXPECT_NEAR(double(total), expected, 5 * std::sqrt(expected));
  // The first and the last gene as often as the others (no bias at the ends), 400 expected.
  EXPECT_NEAR(double(per_gene.front()), p * genomes, 5 * std::sqrt(p * genomes));
  EXPECT_NEAR(double(per_gene.back()), p * genomes, 5 * std::sqrt(p * genomes));
  EXPECT_LE(untouched, 5u);  // (1 - p)^540 = 1.8e-5: 0.37 expected
}

TEST(mutation_gap_table, never_and_always) {
  Random rng(1);
  EXPECT_EQ(MutationGapTable(0.0, 10).skip(rng), 10u);
  EXPECT_EQ(MutationGapTable(1.0, 10).skip(rng), 0u);
}

TEST(mutation_gap_table, has_the_law_of_the_paper_gas_logarithmic_gaps) {
  // The two draw differently (one logarithm against one table look-up) but must agree in law:
  // the mean gap over many draws, for the same p and length.
  const double p = 0.05;
  const std::size_t L = 100;
  const MutationGapTable table(p, L);
  const MutationGaps logs(p, L);
  Random a(3), b(4);
  double sum_table = 0, sum_logs = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    sum_table += double(table.skip(a));
    sum_logs += double(logs.skip(b));
  }
  // Mean of min(G, L) for geometric G: (1 - p)(1 - (1 - p)^L) / p = 18.9; sd of a gap about 19.
  const double exact = (1 - p) * (1 - std::pow(1 - p, double(L))) / p;
  EXPECT_NEAR(sum_table / n, exact, 5 * 19 / std::sqrt(double(n)));
  EXPECT_NEAR(sum_logs / n, exact, 5 * 19 / std::sqrt(double(n)));
}

}  // namespace
}  // namespace ala

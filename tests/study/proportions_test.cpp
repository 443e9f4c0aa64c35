// Wilson intervals and Fisher's exact test against values computed by hand (the small tables)
// and by SciPy 1.10 (scipy.stats.fisher_exact, which gives R's fisher.test two-sided p).
#include "study/proportions.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ala::study {
namespace {

TEST(WilsonInterval, NoSuccessesOfFiveByHand) {
  // p = 0: centre = half = (z^2/10) / (1 + z^2/5) = 0.21724..., so [0, 0.43448...].
  const Interval i = wilson_interval(0, 5);
  EXPECT_DOUBLE_EQ(i.low, 0.0);
  EXPECT_NEAR(i.high, 0.43448246478317476, 1e-12);
}

TEST(WilsonInterval, NoneOrAllSucceededAreExactlyZeroAndOne) {
  // centre - half is 0 only up to rounding: 5.55e-17 for 0 of 3 before this was pinned.
  for (int n = 1; n <= 200; ++n) {
    EXPECT_EQ(wilson_interval(0, n).low, 0.0) << "0 of " << n;
    EXPECT_EQ(wilson_interval(n, n).high, 1.0) << n << " of " << n;
    EXPECT_GT(wilson_interval(0, n).high, 0.0);
    EXPECT_LT(wilson_interval(n, n).low, 1.0);
  }
}

TEST(WilsonInterval, KnownValues) {
  EXPECT_NEAR(wilson_interval(4, 5).low, 0.37553462976252533, 1e-12);
  EXPECT_NEAR(wilson_interval(4, 5).high, 0.9637758913675698, 1e-12);
  EXPECT_NEAR(wilson_interval(24, 40).low, 0.44595893660346186, 1e-12);
  EXPECT_NEAR(wilson_interval(24, 40).high, 0.7365167431570808, 1e-12);
  EXPECT_NEAR(wilson_interval(5, 20).low, 0.11186170140766569, 1e-12);
  EXPECT_NEAR(wilson_interval(5, 20).high, 0.468700877618744, 1e-12);
  EXPECT_NEAR(wilson_interval(20, 20).low, 0.8388748419471806, 1e-12);
  EXPECT_DOUBLE_EQ(wilson_interval(20, 20).high, 1.0);
}

TEST(WilsonInterval, NoTrialsIsTheWholeRangeAndBadCountsThrow) {
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).low, 0.0);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).high, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 2), std::invalid_argument);
}

TEST(FisherExact, LadyTastingTeaByHand) {
  // Margins 4 and 4 of 8: P(x) = C(4,x) C(4,4-x) / 70 = 1, 16, 36, 16, 1 (/70). Observed x = 3
  // (16/70); the tables no more likely: 1 + 16 + 16 + 1 = 34/70.
  EXPECT_NEAR(fisher_exact_two_sided(3, 1, 1, 3), 34.0 / 70.0, 1e-12);
}

TEST(FisherExact, FourOfFiveAgainstNoneOfFiveByHand) {
  // Row 5, column 4 of 10: C(5,x) C(5,4-x) = 5, 50, 100, 50, 5 (/210); x = 4 and x = 0.
  EXPECT_NEAR(fisher_exact_two_sided(4, 1, 0, 5), 10.0 / 210.0, 1e-12);
}

TEST(FisherExact, AgreesWithScipy) {
  EXPECT_NEAR(fisher_exact_two_sided(5, 15, 12, 8), 0.05355099259437413, 1e-10);
  EXPECT_NEAR(fisher_exact_two_sided(24, 16, 5, 5), 0.723236203989986, 1e-10);
  EXPECT_NEAR(fisher_exact_two_sided(7, 3, 2, 8), 0.06977851869492736, 1e-10);
  EXPECT_NEAR(fisher_exact_two_sided(1, 9, 11, 3), 0.0027594561852200836, 1e-12);
  EXPECT_NEAR(fisher_exact_two_sided(10, 0, 0, 10), 1.082508822446903e-05, 1e-15);
  EXPECT_NEAR(fisher_exact_two_sided(0, 20, 20, 0) / 1.4508889103849688e-11, 1.0, 1e-8);
  EXPECT_NEAR(fisher_exact_two_sided(500, 500, 450, 550), 0.02820356890423392, 1e-9);
}

TEST(FisherExact, SymmetricTablesAndSingleTableMarginsGiveOne) {
  EXPECT_DOUBLE_EQ(fisher_exact_two_sided(2, 3, 3, 2), 1.0);  // ties with the observed table
  EXPECT_DOUBLE_EQ(fisher_exact_two_sided(0, 10, 0, 10), 1.0);
  EXPECT_DOUBLE_EQ(fisher_exact_two_sided(0, 0, 0, 0), 1.0);
  EXPECT_THROW(fisher_exact_two_sided(-1, 0, 0, 0), std::invalid_argument);
}

TEST(FisherExact, RowOrderDoesNotMatter) {
  EXPECT_DOUBLE_EQ(fisher_exact_two_sided(5, 15, 12, 8), fisher_exact_two_sided(12, 8, 5, 15));
}

TEST(Median, OddAndEvenCounts) {
  const std::vector<double> odd{30, 10, 20}, even{40, 10, 30, 20};
  EXPECT_DOUBLE_EQ(median(odd), 20);
  EXPECT_DOUBLE_EQ(median(even), 25);
  EXPECT_THROW(median(std::vector<double>{}), std::invalid_argument);
}

}  // namespace
}  // namespace ala::study

// The ziggurat's draws are standard normal: moments, the distribution function at many points
// (Kolmogorov-Smirnov), the tail beyond the base layer, and the same seed giving the same draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ala/random/normal_ziggurat.hpp"

namespace ala {
namespace {

std::vector<double> draws(std::uint64_t seed, std::size_t n) {
  Random rng(seed);
  const NormalZiggurat& normal = NormalZiggurat::instance();
  std::vector<double> x(n);
  for (double& v : x) v = normal.draw(rng);
  return x;
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

constexpr std::size_t kDraws = 1'000'000;

TEST(normal_ziggurat, has_the_moments_of_a_standard_normal) {
  const std::vector<double> x = draws(1, kDraws);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    m1 += v;
    m2 += v * v;
    m3 += v * v * v;
    m4 += v * v * v * v;
  }
  const double n = double(kDraws);
  // Standard errors over 10^6 draws: 0.001 (mean), 0.0014 (second), 0.0039 (third), 0.0098
  // (fourth moment); the bounds are about five of them.
  EXPECT_NEAR(m1 / n, 0.0, 0.005);
  EXPECT_NEAR(m2 / n, 1.0, 0.007);
  EXPECT_NEAR(m3 / n, 0.0, 0.02);
  EXPECT_NEAR(m4 / n, 3.0, 0.05);
}

TEST(normal_ziggurat, follows_the_normal_distribution_function) {
  std::vector<double> x = draws(2, kDraws);
  std::sort(x.begin(), x.end());
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = normal_cdf(x[i]);
    worst =
        std::max({worst, f - double(i) / double(x.size()), double(i + 1) / double(x.size()) - f});
  }
  // Kolmogorov-Smirnov: sqrt(n) * D exceeds 1.95 with probability 0.001. A wrong layer table
  // or a lost sign moves D by far more.
  EXPECT_LT(std::sqrt(double(x.size())) * worst, 1.95);
}

TEST(normal_ziggurat, draws_the_tail_beyond_the_base_layer_as_often_as_the_normal) {
  const std::vector<double> x = draws(3, 4 * kDraws);
  const double r = 3.6541528853610088;  // where the tail of the 256-layer ziggurat begins
  std::size_t beyond = 0, far = 0;
  for (double v : x) {
    beyond += std::abs(v) > r;
    far += std::abs(v) > 4.5;
  }
  const double p = 2 * (1 - normal_cdf(r)), q = 2 * (1 - normal_cdf(4.5));
  const double n = double(x.size());
  // About 1030 and 27 expected; five standard deviations.
  EXPECT_NEAR(double(beyond), n * p, 5 * std::sqrt(n * p));
  EXPECT_NEAR(double(far), n * q, 5 * std::sqrt(n * q));
}

TEST(normal_ziggurat, same_seed_same_draws) {
  EXPECT_EQ(draws(7, 1000), draws(7, 1000));
  EXPECT_NE(draws(7, 1000), draws(8, 1000));
}

}  // namespace
}  // namespace ala

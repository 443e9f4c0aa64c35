#include "study/proportions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ala::study {

Interval wilson_interval(int successes, int trials, double z) {
  if (successes < 0 || trials < 0 || successes > trials)
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= trials");
  if (trials == 0) return {0, 1};
  const double n = trials, p = successes / n, z2 = z * z;
  const double scale = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / scale;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / scale;
  // At the ends the bounds are exactly 0 and 1 (centre - half is 0 only up to rounding there:
  // 5.55e-17 for 0 of 3).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

namespace {

// log of C(n, k), through lgamma: exact enough for tables of many thousand runs.
double log_choose(int n, int k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

}  // namespace

double fisher_exact_two_sided(int a, int b, int c, int d) {
  if (a < 0 || b < 0 || c < 0 || d < 0)
    throw std::invalid_argument("fisher_exact_two_sided: negative count");
  const int row1 = a + b, col1 = a + c, n = a + b + c + d;
  const int lo = std::max(0, col1 - (n - row1)), hi = std::min(row1, col1);
  if (lo == hi) return 1.0;  // the margins allow one table only
  // P(X = x) for X hypergeometric: the first row's solved count given both margins.
  std::vector<double> log_p;
  for (int x = lo; x <= hi; ++x)
    log_p.push_back(log_choose(row1, x) + log_choose(n - row1, col1 - x) - log_choose(n, col1));
  const double top = *std::max_element(log_p.begin(), log_p.end());
  double total = 0, tail = 0;
  const double observed = std::exp(log_p[std::size_t(a - lo)] - top);
  for (double lp : log_p) {
    const double p = std::exp(lp - top);  // scaled by the largest, then normalised by total
    total += p;
    if (p <= observed * (1 + 1e-7)) tail += p;
  }
  return std::min(1.0, tail / total);
}

double median(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("median: no values");
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

}  // namespace ala::study

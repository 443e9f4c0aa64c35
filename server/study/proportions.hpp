// Statistics of solve rates: a run either solves (reaches max_age) or not, so the figures of a
// study arm are binomial proportions. The Wilson score interval bounds one rate; Fisher's exact
// test compares two. Pure functions, safe from any thread.
#pragma once

#include <span>

namespace ala::study {

// 1.959963984540054: the standard normal quantile of 0.975, for 95% two-sided intervals.
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double low = 0;
  double high = 1;
};

// Wilson score interval for `successes` of `trials`:
//   centre = (p + z^2/2n) / (1 + z^2/n),  half = z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n).
// With no trials, [0, 1]. REQUIRES: 0 <= successes <= trials.
Interval wilson_interval(int successes, int trials, double z = kZ95);

// Fisher's exact test of the 2x2 table [[a, b], [c, d]] (rows: two variants; columns: solved,
// not solved), two-sided as R's fisher.test does it: the sum of the hypergeometric
// probabilities of every table with the same margins that is no more likely than the observed
// one (within a relative 1e-7, so that ties computed with rounding count). REQUIRES: all >= 0.
double fisher_exact_two_sided(int a, int b, int c, int d);

// The median of `values` (the mean of the middle two for an even count).
// REQUIRES: !values.empty(). Takes a copy to sort.
double median(std::span<const double> values);

}  // namespace ala::study

#include "ala/random/normal_ziggurat.hpp"

#include <cmath>
#include <numbers>

namespace ala {
namespace {

// The start of the tail for 256 layers: the r at which the layers' recurrence (below) ends at
// the top of the density, found by bisection (Marsaglia and Tsang give 3.6541528853610088).
constexpr double kTailStart = 3.6541528853610088;

}  // namespace

double NormalZiggurat::density(double x) { return std::exp(-0.5 * x * x); }

NormalZiggurat::NormalZiggurat() {
  const double r = kTailStart;
  // Each layer's area: the base rectangle plus the tail, integral of f from r to infinity.
  const double v =
      r * density(r) + std::sqrt(std::numbers::pi / 2.0) * std::erfc(r / std::sqrt(2.0));
  x_[0] = v / density(r);
  f_[0] = density(r);
  x_[1] = r;
  f_[1] = density(r);
  // Layer i has width x[i] and area v, so f(x[i+1]) = f(x[i]) + v / x[i].
  for (int i = 1; i < kLayers - 1; ++i) {
    f_[i + 1] = f_[i] + v / x_[i];
    x_[i + 1] = std::sqrt(-2.0 * std::log(f_[i + 1]));
  }
  x_[kLayers] = 0.0;
  f_[kLayers] = 1.0;
}

const NormalZiggurat& NormalZiggurat::instance() {
  static const NormalZiggurat tables;
  return tables;
}

double NormalZiggurat::tail(Random& rng) const {
  // Marsaglia (1964): for a = -ln(u1) / r, b = -ln(u2), r + a has the normal's tail law given
  // 2b > a^2. 1 - u is in (0, 1], so the logarithms are finite.
  const double r = x_[1];
  for (;;) {
    const double a = -std::log1p(-rng.uniform01()) / r;
    const double b = -std::log1p(-rng.uniform01());
    if (2.0 * b > a * a) return r + a;
  }
}

}  // namespace ala

// NormalZiggurat draws standard normal numbers by Marsaglia and Tsang's ziggurat method ("The
// Ziggurat Method for Generating Random Variables", 2000), cheaper than Random::normal()'s
// Box-Muller (no logarithm, square root or cosine on the usual path). The area under the
// half-density f(x) = exp(-x^2 / 2) is cut into 256 horizontal layers of equal area v: layer 0 is
// the rectangle [0, r] x [0, f(r)] with the tail beyond r, layer i > 0 the rectangle of width
// x[i] between heights f(x[i]) and f(x[i+1]) (x[1] = r > x[2] > ... > x[256] = 0). One draw:
//
//   w = one 64-bit word: layer i (8 bits), sign (1 bit), u in [0, 1) (53 bits)
//   x = u * x[i]            (x[0] = v / f(r), so that layer 0 has area v too)
//   x < x[i+1]              -> +-x: inside the density for sure (98.5% of draws)
//   i = 0                   -> +-(a sample of the tail beyond r, by Marsaglia's method)
//   f(x) > a uniform height in [f(x[i]), f(x[i+1])]  -> +-x
//   otherwise               -> start again with a new word
//
// Exact in law; it draws a variable number of words from the Random, and keeps no state of its
// own between draws (so a run's checkpoint needs only the Random's four words). The tables are
// computed once, from r and the density alone. Thread-safe: draw() is const.
#pragma once

#include <array>

#include "ala/random/random.hpp"

namespace ala {

class NormalZiggurat {
 public:
  static constexpr int kLayers = 256;

  // The tables, built on first use and shared.
  static const NormalZiggurat& instance();

  double draw(Random& rng) const {
    for (;;) {
      const std::uint64_t w = rng.next();
      const unsigned i = unsigned(w & 0xff);
      const double sign = (w & 0x100) ? -1.0 : 1.0;
      const double x = double(w >> 11) * 0x1.0p-53 * x_[i];
      if (x < x_[i + 1]) return sign * x;
      if (i == 0) return sign * tail(rng);
      const double height = f_[i] + rng.uniform01() * (f_[i + 1] - f_[i]);
      if (height < density(x)) return sign * x;
    }
  }

 private:
  NormalZiggurat();
  static double density(double x);
  double tail(Random& rng) const;

  std::array<double, kLayers + 1> x_{};  // layer widths, x_[kLayers] = 0
  std::array<double, kLayers + 1> f_{};  // density(x_[i]); f_[0] is f(r), f_[kLayers] = 1
};

}  // namespace ala

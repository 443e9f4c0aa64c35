// Snes is the separable natural evolution strategy (Schaul, Glasmachers and Schmidhuber, "High
// dimensions and heavy tails for natural evolution strategies", GECCO 2011): a Gaussian with
// one mean and one standard deviation per gene, moved along the natural gradient of the
// expected fitness, with rank-based utilities (fitness shaping).
//
//   sample:  s_k ~ N(0, I), x_k = mu + sigma * s_k                        (k = 1 .. lambda)
//   utility: u_k = max(0, ln(lambda/2 + 1) - ln k) / sum_j max(0, ...) - 1/lambda, k = rank
//   update:  mu    += eta_mu * sigma * sum_k u_k s_k
//            sigma *= exp(eta_sigma / 2 * sum_k u_k (s_k^2 - 1))
//   defaults: lambda = 4 + floor(3 ln n), eta_mu = 1, eta_sigma = (3 + ln n) / (5 sqrt n)
//
// Linear cost in n per sample, so it suits genomes of any length.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/evolve/evolution_strategy.hpp"

namespace ala {

class Snes final : public EvolutionStrategy {
 public:
  // REQUIRES: !mean0.empty(), lambda >= 2, sigma0 > 0.
  Snes(std::span<const double> mean0, std::size_t lambda, double sigma0);

  std::size_t dimension() const override { return mean_.size(); }
  std::size_t lambda() const override { return utilities_.size(); }
  void sample(Random& rng, std::span<double> genomes) const override;
  void update(std::span<const double> genomes, std::span<const std::size_t> ranking) override;
  std::span<const double> mean() const override { return mean_; }
  std::span<const double> sigma() const { return sigma_; }
  void save(StateWriter& w) const override;
  void load(StateReader& r) override;

 private:
  std::vector<double> utilities_;  // by rank, best first
  double eta_mu_, eta_sigma_;
  std::vector<double> mean_, sigma_;
};

}  // namespace ala

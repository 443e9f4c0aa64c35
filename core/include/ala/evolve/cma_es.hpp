// CmaEs is Hansen's (mu/mu_w, lambda)-CMA-ES ("The CMA Evolution Strategy: A Tutorial", 2016),
// with the full covariance matrix or, for genomes of thousands of genes, only its diagonal
// (sep-CMA-ES, Ros and Hansen 2008: the learning rates grow by (n + 2) / 3).
//
//   sample:  y_k = B D z_k, z_k ~ N(0, I);  x_k = m + sigma y_k            (k = 1 .. lambda)
//   update:  m'  = sum_{i<=mu} w_i x_{i:lambda}, y_w = (m' - m) / sigma
//            p_s = (1 - c_s) p_s + sqrt(c_s (2 - c_s) mu_eff) C^(-1/2) y_w
//            p_c = (1 - c_c) p_c + h_s sqrt(c_c (2 - c_c) mu_eff) y_w
//            C   = (1 - c_1 - c_mu) C + c_1 (p_c p_c' + (1 - h_s) c_c (2 - c_c) C)
//                  + c_mu sum_{i<=mu} w_i y_{i:lambda} y_{i:lambda}'
//            sigma = sigma exp(c_s / d_s (|p_s| / E|N(0, I)| - 1))
//            C = B D^2 B' again once lambda / (c_1 + c_mu) / n / 10 samples have passed since
//            the last decomposition (Eigen's SelfAdjointEigenSolver; the diagonal variant
//            takes D = sqrt(diag C) every generation)
//
// Default constants are the tutorial's (Table 1), with the positive weights only. Every sum is
// taken in a fixed order in plain loops (Eigen only decomposes), so one binary gives the same
// numbers on every run and at every thread count.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/evolve/evolution_strategy.hpp"

namespace ala {

class CmaEs final : public EvolutionStrategy {
 public:
  enum class Covariance { full, diagonal };
  // REQUIRES: !mean0.empty(), lambda >= 2, sigma0 > 0.
  CmaEs(std::span<const double> mean0, std::size_t lambda, double sigma0, Covariance covariance);

  std::size_t dimension() const override { return n_; }
  std::size_t lambda() const override { return lambda_; }
  void sample(Random& rng, std::span<double> genomes) const override;
  void update(std::span<const double> genomes, std::span<const std::size_t> ranking) override;
  std::span<const double> mean() const override { return mean_; }
  void save(StateWriter& w) const override;
  void load(StateReader& r) override;

  double sigma() const { return sigma_; }
  std::uint64_t generation() const { return generation_; }
  // The largest and smallest axis of the distribution (the condition is their squared ratio).
  double max_axis() const;
  double min_axis() const;

 private:
  void decompose();

  // Constants of the strategy.
  std::size_t n_, lambda_, mu_;
  Covariance covariance_;
  std::vector<double> weights_;
  double mueff_, cc_, cs_, c1_, cmu_, damps_, chi_n_;
  // State.
  std::vector<double> mean_, pc_, ps_;
  std::vector<double> c_;  // n x n row-major (full) or the n diagonal entries
  std::vector<double> b_;  // eigenvectors, n x n row-major, column j the j-th (full only)
  std::vector<double> d_;  // square roots of the eigenvalues (or of the diagonal)
  double sigma_;
  std::uint64_t generation_ = 0;
  std::uint64_t evaluations_ = 0;
  std::uint64_t decomposed_at_ = 0;  // evaluations_ at the last decomposition
};

}  // namespace ala

#include "ala/evolve/snes.hpp"

#include <algorithm>
#include <cmath>

namespace ala {

Snes::Snes(std::span<const double> mean0, std::size_t lambda, double sigma0)
    : eta_mu_(1.0),
      eta_sigma_((3.0 + std::log(double(mean0.size()))) / (5.0 * std::sqrt(double(mean0.size())))),
      mean_(mean0.begin(), mean0.end()),
      sigma_(mean0.size(), sigma0) {
  const double top = std::log(double(lambda) / 2.0 + 1.0);
  double sum = 0;
  for (std::size_t k = 0; k < lambda; ++k) {
    utilities_.push_back(std::max(0.0, top - std::log(double(k + 1))));
    sum += utilities_.back();
  }
  for (double& u : utilities_) u = u / sum - 1.0 / double(lambda);
}

void Snes::sample(Random& rng, std::span<double> genomes) const {
  const std::size_t n = mean_.size();
  for (std::size_t k = 0; k < utilities_.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) genomes[k * n + i] = mean_[i] + sigma_[i] * rng.normal();
}

void Snes::update(std::span<const double> genomes, std::span<const std::size_t> ranking) {
  const std::size_t n = mean_.size();
  std::vector<double> grad_mean(n, 0.0), grad_sigma(n, 0.0);
  for (std::size_t k = 0; k < utilities_.size(); ++k) {
    const double* x = genomes.data() + ranking[k] * n;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = (x[i] - mean_[i]) / sigma_[i];
      grad_mean[i] += utilities_[k] * s;
      grad_sigma[i] += utilities_[k] * (s * s - 1.0);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    mean_[i] += eta_mu_ * sigma_[i] * grad_mean[i];
    sigma_[i] *= std::exp(eta_sigma_ / 2.0 * grad_sigma[i]);
  }
}

void Snes::save(StateWriter& w) const {
  w.u64(mean_.size());
  w.u64(utilities_.size());
  w.doubles(mean_);
  w.doubles(sigma_);
}

void Snes::load(StateReader& r) {
  r.expect(r.u64(), mean_.size());
  r.expect(r.u64(), utilities_.size());
  r.doubles(mean_);
  r.doubles(sigma_);
}

}  // namespace ala

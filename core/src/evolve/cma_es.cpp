#include "ala/evolve/cma_es.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace ala {

CmaEs::CmaEs(std::span<const double> mean0, std::size_t lambda, double sigma0,
             Covariance covariance)
    : n_(mean0.size()),
      lambda_(lambda),
      mu_(lambda / 2),
      covariance_(covariance),
      mean_(mean0.begin(), mean0.end()),
      pc_(n_, 0.0),
      ps_(n_, 0.0),
      d_(n_, 1.0),
      sigma_(sigma0) {
  const double n = double(n_);
  // w_i proportional to ln((lambda + 1) / 2) - ln i, i = 1 .. mu, summing to one.
  double sum = 0;
  for (std::size_t i = 0; i < mu_; ++i) {
    weights_.push_back(std::log((double(lambda_) + 1.0) / 2.0) - std::log(double(i + 1)));
    sum += weights_.back();
  }
  double sum_sq = 0;
  for (double& w : weights_) {
    w /= sum;
    sum_sq += w * w;
  }
  mueff_ = 1.0 / sum_sq;
  cc_ = (4.0 + mueff_ / n) / (n + 4.0 + 2.0 * mueff_ / n);
  cs_ = (mueff_ + 2.0) / (n + mueff_ + 5.0);
  c1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ =
      std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((n + 2.0) * (n + 2.0) + mueff_));
  if (covariance_ == Covariance::diagonal) {
    c1_ *= (n + 2.0) / 3.0;
    cmu_ = std::min(1.0 - c1_, cmu_ * (n + 2.0) / 3.0);
  }
  damps_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (n + 1.0)) - 1.0) + cs_;
  chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  if (covariance_ == Covariance::full) {
    c_.assign(n_ * n_, 0.0);
    b_.assign(n_ * n_, 0.0);
    for (std::size_t i = 0; i < n_; ++i) c_[i * n_ + i] = b_[i * n_ + i] = 1.0;
  } else {
    c_.assign(n_, 1.0);
  }
}

void CmaEs::sample(Random& rng, std::span<double> genomes) const {
  std::vector<double> dz(n_);
  for (std::size_t k = 0; k < lambda_; ++k) {
    double* x = genomes.data() + k * n_;
    for (std::size_t j = 0; j < n_; ++j) dz[j] = d_[j] * rng.normal();
    if (covariance_ == Covariance::diagonal) {
      for (std::size_t i = 0; i < n_; ++i) x[i] = mean_[i] + sigma_ * dz[i];
      continue;
    }
    for (std::size_t i = 0; i < n_; ++i) {
      const double* row = b_.data() + i * n_;
      double y = 0;
      for (std::size_t j = 0; j < n_; ++j) y += row[j] * dz[j];
      x[i] = mean_[i] + sigma_ * y;
    }
  }
}

void CmaEs::update(std::span<const double> genomes, std::span<const std::size_t> ranking) {
  const std::vector<double> old = mean_;
  // The mu best steps, y_i = (x_i:lambda - m) / sigma.
  std::vector<double> y(mu_ * n_);
  for (std::size_t k = 0; k < mu_; ++k) {
    const double* x = genomes.data() + ranking[k] * n_;
    for (std::size_t i = 0; i < n_; ++i) y[k * n_ + i] = (x[i] - old[i]) / sigma_;
  }
  std::vector<double> yw(n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    double m = 0;
    for (std::size_t k = 0; k < mu_; ++k) m += weights_[k] * genomes[ranking[k] * n_ + i];
    mean_[i] = m;
    yw[i] = (m - old[i]) / sigma_;
  }

  // C^(-1/2) y_w = B D^-1 B' y_w.
  std::vector<double> z(n_);
  if (covariance_ == Covariance::diagonal) {
    for (std::size_t i = 0; i < n_; ++i) z[i] = yw[i] / d_[i];
  } else {
    std::vector<double> t(n_, 0.0);
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = 0; j < n_; ++j) t[j] += b_[i * n_ + j] * yw[i];
    for (std::size_t j = 0; j < n_; ++j) t[j] /= d_[j];
    for (std::size_t i = 0; i < n_; ++i) {
      double s = 0;
      for (std::size_t j = 0; j < n_; ++j) s += b_[i * n_ + j] * t[j];
      z[i] = s;
    }
  }
  const double ps_gain = std::sqrt(cs_ * (2.0 - cs_) * mueff_);
  double ps_sq = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    ps_[i] = (1.0 - cs_) * ps_[i] + ps_gain * z[i];
    ps_sq += ps_[i] * ps_[i];
  }
  ++generation_;
  evaluations_ += lambda_;
  const double ps_norm = std::sqrt(ps_sq);
  const double n = double(n_);
  const bool hsig =
      ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * double(generation_))) / chi_n_ <
      1.4 + 2.0 / (n + 1.0);
  const double pc_gain = hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0;
  for (std::size_t i = 0; i < n_; ++i) pc_[i] = (1.0 - cc_) * pc_[i] + pc_gain * yw[i];

  const double keep = 1.0 - c1_ - cmu_;
  const double lost = hsig ? 0.0 : cc_ * (2.0 - cc_);
  if (covariance_ == Covariance::diagonal) {
    for (std::size_t i = 0; i < n_; ++i) {
      double rank_mu = 0;
      for (std::size_t k = 0; k < mu_; ++k) rank_mu += weights_[k] * y[k * n_ + i] * y[k * n_ + i];
      c_[i] = keep * c_[i] + c1_ * (pc_[i] * pc_[i] + lost * c_[i]) + cmu_ * rank_mu;
    }
  } else {
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = 0; j <= i; ++j) {
        double rank_mu = 0;
        for (std::size_t k = 0; k < mu_; ++k)
          rank_mu += weights_[k] * y[k * n_ + i] * y[k * n_ + j];
        const double cij = c_[i * n_ + j];
        const double v = keep * cij + c1_ * (pc_[i] * pc_[j] + lost * cij) + cmu_ * rank_mu;
        c_[i * n_ + j] = v;
        c_[j * n_ + i] = v;
      }
    }
  }
  sigma_ *= std::exp((cs_ / damps_) * (ps_norm / chi_n_ - 1.0));

  if (covariance_ == Covariance::diagonal) {
    for (std::size_t i = 0; i < n_; ++i) d_[i] = std::sqrt(std::max(c_[i], 1e-300));
  } else if (double(evaluations_ - decomposed_at_) > double(lambda_) / (c1_ + cmu_) / n / 10.0) {
    decompose();
  }
}

void CmaEs::decompose() {
  decomposed_at_ = evaluations_;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> c(
      c_.data(), Eigen::Index(n_), Eigen::Index(n_));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c);
  const Eigen::MatrixXd& b = solver.eigenvectors();
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = 0; j < n_; ++j) b_[i * n_ + j] = b(Eigen::Index(i), Eigen::Index(j));
  // Rounding can leave a tiny negative eigenvalue; an axis of zero length would divide by zero.
  for (std::size_t j = 0; j < n_; ++j)
    d_[j] = std::sqrt(std::max(solver.eigenvalues()(Eigen::Index(j)), 1e-300));
}

double CmaEs::max_axis() const { return sigma_ * *std::max_element(d_.begin(), d_.end()); }
double CmaEs::min_axis() const { return sigma_ * *std::min_element(d_.begin(), d_.end()); }

void CmaEs::save(StateWriter& w) const {
  w.u64(n_);
  w.u64(lambda_);
  w.u64(covariance_ == Covariance::full ? 1 : 0);
  w.doubles(mean_);
  w.doubles(pc_);
  w.doubles(ps_);
  w.doubles(c_);
  w.doubles(b_);
  w.doubles(d_);
  w.f64(sigma_);
  w.u64(generation_);
  w.u64(evaluations_);
  w.u64(decomposed_at_);
}

void CmaEs::load(StateReader& r) {
  r.expect(r.u64(), n_);
  r.expect(r.u64(), lambda_);
  r.expect(r.u64(), covariance_ == Covariance::full ? 1 : 0);
  r.doubles(mean_);
  r.doubles(pc_);
  r.doubles(ps_);
  r.doubles(c_);
  r.doubles(b_);
  r.doubles(d_);
  sigma_ = r.f64();
  generation_ = r.u64();
  evaluations_ = r.u64();
  decomposed_at_ = r.u64();
}

}  // namespace ala

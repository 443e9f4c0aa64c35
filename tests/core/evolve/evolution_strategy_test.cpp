// CMA-ES (full and diagonal) and SNES on functions whose optimum is known, driven through the
// pure EvolutionStrategy interface, so that a broken update rule shows here whatever the agent
// does; and each strategy's determinism and exact resume from its saved state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>

#include "ala/evolve/cma_es.hpp"
#include "ala/evolve/snes.hpp"

namespace ala {
namespace {

using Function = std::function<double(const double*, std::size_t)>;

double sphere(const double* x, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return s;
}

// Minimum 0 at (1, 1, ..., 1).
double rosenbrock(const double* x, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  return s;
}

enum class Kind { cma_es, sep_cma_es, snes };

std::unique_ptr<EvolutionStrategy> make(Kind k, std::size_t n, double start, double sigma) {
  const std::vector<double> mean0(n, start);
  const std::size_t lambda = 4 + std::size_t(std::floor(3.0 * std::log(double(n))));
  switch (k) {
    case Kind::cma_es:
      return std::make_unique<CmaEs>(mean0, lambda, sigma, CmaEs::Covariance::full);
    case Kind::sep_cma_es:
      return std::make_unique<CmaEs>(mean0, lambda, sigma, CmaEs::Covariance::diagonal);
    case Kind::snes:
      return std::make_unique<Snes>(mean0, lambda, sigma);
  }
  return nullptr;
}

// One generation: sample, rank by f (smaller is better, ties to the lower index), update.
// Returns the best value of the generation.
double generation(EvolutionStrategy& es, const Function& f, Random& rng) {
  const std::size_t n = es.dimension(), lambda = es.lambda();
  std::vector<double> x(lambda * n);
  es.sample(rng, x);
  std::vector<double> value(lambda);
  for (std::size_t k = 0; k < lambda; ++k) value[k] = f(x.data() + k * n, n);
  std::vector<std::size_t> ranking(lambda);
  std::iota(ranking.begin(), ranking.end(), 0);
  std::stable_sort(ranking.begin(), ranking.end(),
                   [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
  es.update(x, ranking);
  return value[ranking[0]];
}

// Generations until f at the mean is below `target`, or -1 within `budget`.
int generations_to(EvolutionStrategy& es, const Function& f, double target, int budget,
                   std::uint64_t seed) {
  Random rng(seed);
  for (int g = 1; g <= budget; ++g) {
    generation(es, f, rng);
    if (f(es.mean().data(), es.dimension()) < target) return g;
  }
  return -1;
}

struct Case {
  const char* name;
  Kind kind;
  bool rosen;
  std::size_t n;
  double target;
  int budget;
};

class strategy_optimum : public ::testing::TestWithParam<Case> {};

TEST_P(strategy_optimum, reaches_the_known_minimum) {
  const Case& c = GetParam();
  const Function f = c.rosen ? Function(rosenbrock) : Function(sphere);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto es = make(c.kind, c.n, c.rosen ? 0.0 : 1.0, 0.5);
    const int g = generations_to(*es, f, c.target, c.budget, seed);
    EXPECT_GT(g, 0) << "seed " << seed << ": f(mean) = " << f(es->mean().data(), c.n);
    if (c.rosen) {
      for (double xi : es->mean()) EXPECT_NEAR(xi, 1.0, 1e-3) << "seed " << seed;
    } else {
      for (double xi : es->mean()) EXPECT_NEAR(xi, 0.0, 1e-4) << "seed " << seed;
    }
  }
}

// Budgets are 2.5 to 6 times what the strategies needed on these seeds (CMA-ES: about 100
// generations on the sphere, 200 on Rosenbrock; the separable sep-CMA-ES and SNES follow
// Rosenbrock's curved valley slowly: about 7500 and 57000), so a slower but correct update
// still passes and a wrong one (sign, weights, step size) does not.
INSTANTIATE_TEST_SUITE_P(
    functions, strategy_optimum,
    ::testing::Values(Case{"cma_es_sphere_5", Kind::cma_es, false, 5, 1e-10, 600},
                      Case{"cma_es_rosenbrock_4", Kind::cma_es, true, 4, 1e-10, 2000},
                      Case{"sep_cma_es_sphere_5", Kind::sep_cma_es, false, 5, 1e-10, 600},
                      Case{"sep_cma_es_rosenbrock_3", Kind::sep_cma_es, true, 3, 1e-10, 20000},
                      Case{"snes_sphere_5", Kind::snes, false, 5, 1e-10, 2000},
                      Case{"snes_rosenbrock_3", Kind::snes, true, 3, 1e-10, 150000}),
    [](const auto& test) { return std::string(test.param.name); });

TEST(cma_es_step_size, grows_on_a_linear_slope_and_shrinks_near_the_optimum) {
  // On f(x) = x_0 every step is an improvement: cumulative step-size adaptation must grow sigma.
  CmaEs slope(std::vector<double>(4, 0.0), 8, 1.0, CmaEs::Covariance::full);
  Random rng(7);
  for (int g = 0; g < 30; ++g)
    generation(
        slope, [](const double* x, std::size_t) { return x[0]; }, rng);
  EXPECT_GT(slope.sigma(), 10.0);
  CmaEs bowl(std::vector<double>(4, 1.0), 8, 1.0, CmaEs::Covariance::full);
  for (int g = 0; g < 200; ++g) generation(bowl, sphere, rng);
  EXPECT_LT(bowl.sigma(), 1e-3);
}

TEST(cma_es_covariance, learns_the_scales_of_an_ill_conditioned_ellipsoid) {
  // f = sum 10^(6 i / (n-1)) x_i^2: the distribution's axes must come to differ by about 1000.
  auto ellipsoid = [](const double* x, std::size_t n) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += std::pow(1e6, double(i) / double(n - 1)) * x[i] * x[i];
    return s;
  };
  CmaEs es(std::vector<double>(5, 1.0), 9, 0.5, CmaEs::Covariance::full);
  ASSERT_GT(generations_to(es, ellipsoid, 1e-10, 3000, 11), 0);
  EXPECT_GT(es.max_axis() / es.min_axis(), 100.0);
}

class strategy_determinism : public ::testing::TestWithParam<Kind> {};

TEST_P(strategy_determinism, same_seed_same_path_and_resume_from_saved_state) {
  const Kind kind = GetParam();
  const std::size_t n = 6;
  auto a = make(kind, n, 1.0, 0.5);
  auto b = make(kind, n, 1.0, 0.5);
  Random ra(5), rb(5);
  std::vector<double> saved_mean;
  StateWriter saved;
  Random::State saved_rng{};
  for (int g = 0; g < 40; ++g) {
    EXPECT_EQ(generation(*a, rosenbrock, ra), generation(*b, rosenbrock, rb)) << g;
    if (g == 19) {
      a->save(saved);
      saved_rng = ra.state();
    }
  }
  const std::vector<double> end(a->mean().begin(), a->mean().end());
  EXPECT_EQ(end, std::vector<double>(b->mean().begin(), b->mean().end()));

  // A fresh strategy loaded from generation 20 and its generator goes on exactly as `a` did.
  auto c = make(kind, n, -3.0, 2.0);
  StateReader in(saved.out);
  c->load(in);
  in.finish();
  Random rc = Random::from_state(saved_rng);
  for (int g = 20; g < 40; ++g) generation(*c, rosenbrock, rc);
  EXPECT_EQ(std::vector<double>(c->mean().begin(), c->mean().end()), end);
}

TEST_P(strategy_determinism, refuses_the_state_of_another_shape) {
  auto a = make(GetParam(), 6, 1.0, 0.5);
  StateWriter w;
  a->save(w);
  auto other = make(GetParam(), 7, 1.0, 0.5);
  StateReader in(w.out);
  EXPECT_THROW(other->load(in), InputError);
  auto same = make(GetParam(), 6, 1.0, 0.5);
  StateReader truncated(std::span(w.out).first(w.out.size() - 1));
  EXPECT_THROW(same->load(truncated), InputError);
}

INSTANTIATE_TEST_SUITE_P(kinds, strategy_determinism,
                         ::testing::Values(Kind::cma_es, Kind::sep_cma_es, Kind::snes),
                         [](const auto& test) {
                           return test.param == Kind::cma_es       ? std::string("cma_es")
                                  : test.param == Kind::sep_cma_es ? std::string("sep_cma_es")
                                                                   : std::string("snes");
                         });

}  // namespace
}  // namespace ala

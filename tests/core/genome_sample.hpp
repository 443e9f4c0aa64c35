// A sample of genomes for the agreement tests of the fast evaluator against the reference: half
// random (every tenth with weights of 1e100, for brain deaths), the rest the longest-lived of a
// short evolving run of `config`, taken `per_take` at a time every `every` generations and then
// from its last population. Deterministic: the same config gives the same sample.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <numeric>
#include <vector>

#include "ala/config/config.hpp"
#include "ala/life/life.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/random/random.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

namespace ala::testing {

inline std::vector<std::vector<double>> sample_genomes(
    const std::shared_ptr<const JobConfig>& config, std::size_t count, int every,
    std::size_t per_take) {
  std::vector<std::vector<double>> out;
  Random rng(config->seed * 7919);
  const std::size_t L = genome_length(config->network);
  for (std::size_t i = 0; i < count / 2; ++i) {
    std::vector<double> g(L);
    const double scale = i % 10 == 0 ? 1e100 : 1.0;
    for (double& x : g) x = scale * rng.gene();
    out.push_back(std::move(g));
  }
  Run run(config, 0);
  ThreadPool pool(2);
  const Environment env(*config);
  auto take_fittest = [&](const Population& p, std::size_t n) {
    std::vector<int> ages(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) ages[i] = live(env, p.genome(i)).age;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return ages[x] > ages[y]; });
    for (std::size_t k = 0; k < n && out.size() < count; ++k) {
      const auto g = p.genome(order[k % p.size()]);
      out.emplace_back(g.begin(), g.end());
    }
  };
  while (out.size() < count && !run.finished()) {
    run.step(pool);
    if (run.generation() % every == 0) take_fittest(run.population(), per_take);
  }
  take_fittest(run.population(), count - out.size());
  return out;
}

}  // namespace ala::testing

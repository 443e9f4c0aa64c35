// CPU time of breeding one generation of the Table 1 job (500 genomes of 540 genes), the part
// of a generation that is not living: the paper's GA (breed) and ga_plus (next_generation:
// survivors, tournaments, crossover, mutation), each from the same evaluated population in the
// same run; and the draws ga_plus makes, against the ones they replace: a normal number by the
// ziggurat and by Box-Muller (Random::normal), a mutation gap by table and by logarithm
// (MutationGaps). Single thread, per CPU second.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "ala/evolve/breeding.hpp"
#include "ala/evolve/ga_plus.hpp"
#include "ala/evolve/mutation_gap_table.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/random/normal_ziggurat.hpp"

namespace ala {
namespace {

// A first generation with ages as in the Table 1 world's early generations: mostly short lives
// (10 to 30 steps), so tournaments and survival have real choices.
Population evaluated(const JobConfig& c) {
  Population p(std::size_t(c.ga.population), genome_length(c.network));
  Random rng(12345);
  for (double& g : p.genes) g = rng.gene();
  for (int& f : p.fitness) f = 10 + int(rng.below(21));
  return p;
}

void BM_breed_paper_ga(benchmark::State& state) {
  const JobConfig c;
  const Population cur = evaluated(c);
  Population next(cur.size(), cur.length);
  Random rng(1);
  for (auto _ : state) {
    breed(cur, c.ga, rng, next);
    benchmark::DoNotOptimize(next.genes.data());
  }
}

void ga_plus(benchmark::State& state, const char* optimiser) {
  const JobConfig c =
      parse_job_config(nlohmann::json{{"optimiser", nlohmann::json::parse(optimiser)}});
  GaPlus ga(c);
  Random rng(1);
  Population children = evaluated(c), next(children.size(), children.length);
  ga.next_generation(children, rng, next);  // the first survivors: generation 1 itself
  // Each round, the children get fresh ages and compete with the survivors, as in a run.
  Random ages(2);
  for (auto _ : state) {
    state.PauseTiming();
    for (int& f : next.fitness) f = 10 + int(ages.below(21));
    std::swap(children, next);
    state.ResumeTiming();
    ga.next_generation(children, rng, next);
    benchmark::DoNotOptimize(next.genes.data());
  }
}

void BM_breed_ga_plus_gaussian(benchmark::State& s) { ga_plus(s, R"({"kind": "ga_plus"})"); }
void BM_breed_ga_plus_replace(benchmark::State& s) {
  ga_plus(s, R"({"kind": "ga_plus", "mutation": "replace"})");
}

void BM_normal_box_muller(benchmark::State& state) {
  Random rng(1);
  double sum = 0;
  for (auto _ : state) sum += rng.normal();
  benchmark::DoNotOptimize(sum);
}

void BM_normal_ziggurat(benchmark::State& state) {
  Random rng(1);
  const NormalZiggurat& normal = NormalZiggurat::instance();
  double sum = 0;
  for (auto _ : state) sum += normal.draw(rng);
  benchmark::DoNotOptimize(sum);
}

void BM_gap_logarithm(benchmark::State& state) {
  Random rng(1);
  const MutationGaps gaps(0.02, 540);
  std::size_t sum = 0;
  for (auto _ : state) sum += gaps.skip(rng);
  benchmark::DoNotOptimize(sum);
}

void BM_gap_table(benchmark::State& state) {
  Random rng(1);
  const MutationGapTable gaps(0.02, 540);
  std::size_t sum = 0;
  for (auto _ : state) sum += gaps.skip(rng);
  benchmark::DoNotOptimize(sum);
}

}  // namespace

BENCHMARK(BM_breed_paper_ga)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_breed_ga_plus_gaussian)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_breed_ga_plus_replace)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_normal_box_muller);
BENCHMARK(BM_normal_ziggurat);
BENCHMARK(BM_gap_logarithm);
BENCHMARK(BM_gap_table);

}  // namespace ala

BENCHMARK_MAIN();

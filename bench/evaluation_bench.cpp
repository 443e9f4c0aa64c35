// Agent-steps per second of the fast evaluator against the plain reference, on the same
// populations in the same run (scripts/bench turns the pairs into ratios):
//   random      500 fresh random genomes (lives of about ten steps)
//   evolved     the stored evolved population (tests/data), which lives long
//   ga_300      the whole GA (agent-steps of all lives, lived or known): 300 generations of the
//   Table 1 job, run 2 of seed 1 (which does not
//               reach age 500 in them, so all 300 are run)
//   threads     the evolved population on a pool of 1 and of 2 threads (fast path, wall time)
//   isa         the evolved population on each instruction set's kernel
//   worlds16    the evolved population in 16 generated 10x10 torus worlds (1 home, 2 energy
//               cells), 16 lives a genome; worlds16_stochastic adds slips (0.05) and random
//               starts: against evolved_fast (the Table 1 world), the cost of several worlds.
//               The Table 1 population lives about 10 steps there; worlds16_trained is a
//               population evolved 100 generations on those 16 worlds (longer lives, as in
//               training)
//   hidden_1/H  500 random genomes with one hidden layer of H neurons (3H/4 context nodes, the
//               paper's ratio), H = 5 to 200, on the Table 1 world: how cost grows with size
//   hidden_2/H  the same with a second hidden layer of H/2 neurons ([H, H/2])
//   water       500 random genomes with water (agent.variables, docs/bodies.md) in the Table 1
//               world with a W cell at (1, 1): against random_fast, the cost of the kernel's
//               body path (7 inputs, a third level)
//   senses/K    the cost of agent.senses (docs/generalisation.md): 500 genomes in 16 generated
//               6x6 torus worlds (1 home, 2 energy cells), the paper's network (20 hidden, 15
//               context), K = 0 the paper's senses (["cell"]), 1 ["cell", "drive"], 2 ["cell",
//               "smell"], 3 ["cell", "neighbours"], 4 all four; random genomes, and
//               senses_trained/K: the population after 60 generations of the paper's GA there
//   peak_mul_add this core's own peak rate of independent 8-lane double multiplies and adds
//               issued together (AVX-512; 4 lanes on AVX2), with the bound it implies for the
//               paper network: agent_steps_per_s is then that bound (500 multiplies and 500 adds
//               an agent-step, as the kernel computes them without FMA), to print beside
//               evolved_fast. macs/K: the multiply-adds an agent-step of the sense set K does,
//               and the bound they set on senses/K against senses/0 (the arithmetic alone)
// Single-thread figures are per CPU second, so that other load on a shared machine disturbs
// them less; the thread figures are per wall-clock second, which is what threads buy.
#include <algorithm>
#include <cstring>

#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "ala/agent/senses.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"
#include "evolved_population.hpp"

namespace ala {
namespace {

using Path = PopulationEvaluator::Path;

Population random_population(std::size_t size) {
  Population p(size, genome_length(NetworkConfig{}));
  Random rng(12345);
  for (double& g : p.genes) g = rng.gene();
  return p;
}

// Lives every genome of `p` once per iteration (in every trial of generation 1) on `threads`
// threads.
void live_population(
    benchmark::State& state, const Population& source, Path path, int threads,
    PopulationEvaluator::InstructionSet set = PopulationEvaluator::best_instruction_set(),
    const JobConfig& config = JobConfig{}) {
  const Environment env(config);
  const std::vector<Trial> trials = draw_trials(env, config.seed, 1, TrialStream::training);
  ThreadPool pool(threads);
  state.SetLabel(path == Path::reference ? "reference" : to_string(set));
  Population p = source;
  const std::size_t chunks = (p.size() + kEvaluationChunk - 1) / kEvaluationChunk;
  std::uint64_t steps = 0;
  for (auto _ : state) {
    std::fill(p.fitness.begin(), p.fitness.end(), kUnknownFitness);
    std::atomic<std::uint64_t> round{0};
    pool.parallel_for(chunks, [&](std::size_t c) {
      PopulationEvaluator evaluator(env, path, set);
      round += evaluator.evaluate(p, c * kEvaluationChunk,
                                  std::min(p.size(), (c + 1) * kEvaluationChunk), trials);
    });
    steps += round;
    benchmark::DoNotOptimize(p.fitness.data());
  }
  state.counters["agent_steps_per_s"] =
      benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_genome"] = double(steps) / double(state.iterations() * p.size());
}

JobConfig sixteen_worlds(bool stochastic) {
  nlohmann::json j = {{"worlds",
                       {{{"generate",
                          {{"rows", 10},
                           {"cols", 10},
                           {"homes", 1},
                           {"energy", 2},
                           {"count", 16},
                           {"seed", 7}}}}}}};
  if (stochastic) j["agent"] = {{"slip_probability", 0.05}, {"start", "random"}};
  return parse_job_config(j);
}

// The population of generation 101 of a run on the 16 worlds (seed 1), built once.
const Population& trained_on_16_worlds() {
  static const Population p = [] {
    auto c = std::make_shared<JobConfig>(sixteen_worlds(false));
    c->ga.max_generations = 101;
    Run run(c, 0);
    ThreadPool pool(2);
    for (int g = 0; g < 100; ++g) run.step(pool);
    return run.population();
  }();
  return p;
}

void BM_worlds16_trained_fast(benchmark::State& s) {
  live_population(s, trained_on_16_worlds(), Path::fast, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(false));
}
void BM_worlds16_trained_reference(benchmark::State& s) {
  live_population(s, trained_on_16_worlds(), Path::reference, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(false));
}

void BM_worlds16_fast(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(false));
}
void BM_worlds16_reference(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::reference, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(false));
}
void BM_worlds16_stochastic_fast(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(true));
}
void BM_worlds16_stochastic_reference(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::reference, 1,
                  PopulationEvaluator::best_instruction_set(), sixteen_worlds(true));
}

void BM_random_fast(benchmark::State& s) {
  live_population(s, random_population(500), Path::fast, 1);
}
void BM_random_reference(benchmark::State& s) {
  live_population(s, random_population(500), Path::reference, 1);
}
void BM_evolved_fast(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1);
}
void BM_evolved_reference(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::reference, 1);
}
void BM_threads_1(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1);
}
void BM_threads_2(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 2);
}

// 300 generations of the Table 1 job's run 2, breeding included, on one thread. The reference
// path lives every genome again, copies included; the fast path skips unchanged copies.
void ga_300(benchmark::State& state, Path path) {
  auto config = std::make_shared<JobConfig>();
  config->ga.max_generations = 300;
  std::uint64_t simulated = 0, lived = 0;
  int best = 0;
  for (auto _ : state) {
    Run run(config, 2);
    PopulationEvaluator evaluator(run.environment(), path);
    while (!run.finished()) {
      run.evaluate(evaluator, 0, run.population().size());
      const GenerationStats s = run.complete_generation();
      simulated += s.agent_steps;
      lived += std::uint64_t(s.mean * config->ga.population + 0.5);
    }
    best = run.best().fitness;
  }
  // The same 300 generations either way; the fast path simulates fewer steps (it skips copies),
  // so the figure to compare is generations per second.
  state.counters["generations_per_s"] =
      benchmark::Counter(300.0 * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["agent_steps_per_s"] =
      benchmark::Counter(double(lived), benchmark::Counter::kIsRate);
  state.counters["simulated_share"] = double(simulated) / double(lived);
  state.counters["best_age"] = best;
}
using Set = PopulationEvaluator::InstructionSet;
void BM_isa_baseline(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1, Set::baseline);
}
void BM_isa_avx2(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1, Set::avx2);
}
void BM_isa_avx512(benchmark::State& s) {
  live_population(s, testing::evolved_population(), Path::fast, 1, Set::avx512);
}

// Random genomes of a network of the given layer sizes, on one thread.
void live_network(benchmark::State& state, int layers) {
  const int h = int(state.range(0));
  JobConfig c;
  c.network.hidden = h;
  c.network.context = h * 3 / 4;
  if (layers == 2) c.network.further = {std::max(1, h / 2)};
  Population p(500, genome_length(c.network));
  Random rng(12345);
  for (double& g : p.genes) g = rng.gene();
  live_population(state, p, Path::fast, 1, PopulationEvaluator::best_instruction_set(), c);
}
// The hidden sizes both BM_hidden_* benchmarks live.
void hidden_sizes(benchmark::internal::Benchmark* b) {
  for (int hidden : {5, 10, 20, 50, 100, 200}) b->Arg(hidden);
}
void BM_hidden_1(benchmark::State& state) { live_network(state, 1); }
void BM_hidden_2(benchmark::State& state) { live_network(state, 2); }
void live_water(benchmark::State& state, Path path) {
  const JobConfig c = parse_job_config(nlohmann::json::parse(R"({
      "world": {"layout": ["H000", "0W00", "000E", "0E00"]},
      "agent": {"variables": [{"name": "water", "cell": "W"}]}})"));
  Population p(500, genome_length(c.network));
  Random rng(12345);
  for (double& g : p.genes) g = rng.gene();
  live_population(state, p, path, 1, PopulationEvaluator::best_instruction_set(), c);
}
JobConfig sensing_job(int k) {
  static const char* const kSenses[][5] = {{"cell"},
                                           {"cell", "drive"},
                                           {"cell", "smell"},
                                           {"cell", "neighbours"},
                                           {"cell", "neighbours", "smell", "drive", "last_action"}};
  nlohmann::json senses = nlohmann::json::array();
  for (const char* s : kSenses[k])
    if (s) senses.push_back(s);
  return parse_job_config(
      {{"worlds", {{{"generate", {{"rows", 6}, {"cols", 6}, {"count", 16}, {"seed", 7}}}}}},
       {"agent", {{"senses", senses}}},
       {"ga", {{"population", 500}, {"max_generations", 61}}}});
}
void live_senses(benchmark::State& state, bool trained) {
  const int k = int(state.range(0));
  const JobConfig c = sensing_job(k);
  Population p(500, genome_length(c.network));
  if (trained) {
    Run run(std::make_shared<JobConfig>(c), 0);
    ThreadPool pool(2);
    for (int g = 0; g < 60; ++g) run.step(pool);
    p = run.population();
  } else {
    Random rng(12345);
    for (double& g : p.genes) g = rng.gene();
  }
  live_population(state, p, Path::fast, 1, PopulationEvaluator::best_instruction_set(), c);
}
void BM_senses(benchmark::State& s) { live_senses(s, false); }
void BM_senses_trained(benchmark::State& s) { live_senses(s, true); }
void BM_water_fast(benchmark::State& s) { live_water(s, Path::fast); }
void BM_water_reference(benchmark::State& s) { live_water(s, Path::reference); }
void BM_ga_300_fast(benchmark::State& s) { ga_300(s, Path::fast); }
void BM_ga_300_reference(benchmark::State& s) { ga_300(s, Path::reference); }

// Multiplies and adds per agent-step of the kernel's one-layer network: H(I + C) + OH of each
// (every sum starts from its bias, so there are as many adds as multiplies; c0 is read once a
// life).
double network_macs(const NetworkConfig& n, int inputs) {
  return double(n.hidden) * double(inputs + n.context) + double(kOutputs) * double(n.hidden);
}

// kChains independent chains of multiplies and of adds, so that neither waits on its latency:
// the issue rate of the two together is what the network's inner loop can reach at best.
using PeakVec8 = double __attribute__((vector_size(8 * sizeof(double))));
using PeakVec4 = double __attribute__((vector_size(4 * sizeof(double))));
constexpr int kChains = 12;
template <class V, int kLanesPeak>
[[gnu::always_inline]] inline double peak_loop(long rounds, double one_in, double zero_in) {
  V m[kChains], s[kChains];
  const V one = V{} + one_in, zero = V{} + zero_in;
  for (int i = 0; i < kChains; ++i) {
    // Different in every lane, so that the compiler keeps the vectors (with equal lanes GCC
    // computes one lane in scalar code).
    double a[kLanesPeak], b[kLanesPeak];
    for (int l = 0; l < kLanesPeak; ++l) {
      a[l] = 1.0 + i + 0.125 * l;
      b[l] = 2.0 + i + 0.25 * l;
    }
    std::memcpy(&m[i], a, sizeof a);
    std::memcpy(&s[i], b, sizeof b);
  }
  for (long r = 0; r < rounds; ++r) {
#pragma GCC unroll 12
    for (int i = 0; i < kChains; ++i) {
      m[i] = m[i] * one;   // times 1.0 and plus 0.0, read at run time: values stay put (no
      s[i] = s[i] + zero;  // denormals), and the compiler cannot fold them away
    }
  }
  double sum = 0;
  for (int i = 0; i < kChains; ++i) {
    double a[kLanesPeak], b[kLanesPeak];
    std::memcpy(a, &m[i], sizeof a);
    std::memcpy(b, &s[i], sizeof b);
    for (int l = 0; l < kLanesPeak; ++l) sum += a[l] + b[l];
  }
  return sum;
}
__attribute__((target("avx512f"))) double peak_avx512(long rounds, double one, double zero) {
  return peak_loop<PeakVec8, 8>(rounds, one, zero);
}
__attribute__((target("avx2"))) double peak_avx2(long rounds, double one, double zero) {
  return peak_loop<PeakVec4, 4>(rounds, one, zero);
}

void BM_peak_mul_add(benchmark::State& state) {
  const bool wide = __builtin_cpu_supports("avx512f");
  const int lanes = wide ? 8 : 4;
  volatile double one = 1.0, zero = 0.0;
  constexpr long kRounds = 1 << 20;
  double sink = 0;
  for (auto _ : state)
    sink += wide ? peak_avx512(kRounds, one, zero) : peak_avx2(kRounds, one, zero);
  benchmark::DoNotOptimize(sink);
  const double ops = double(state.iterations()) * double(kRounds) * kChains;  // of each kind
  state.counters["vector_mul_per_s"] = benchmark::Counter(ops, benchmark::Counter::kIsRate);
  state.counters["vector_add_per_s"] = benchmark::Counter(ops, benchmark::Counter::kIsRate);
  // The paper network's bound: an agent-step is 500 multiplies and 500 adds, `lanes` a vector.
  state.counters["agent_steps_per_s"] = benchmark::Counter(
      ops * lanes / network_macs(NetworkConfig{}, kInputs), benchmark::Counter::kIsRate);
  state.SetLabel(wide ? "AVX-512 (8 lanes)" : "AVX2 (4 lanes)");
}

// The arithmetic bound of a sense set against the paper's senses: the rate can at best fall as
// the multiply-adds of an agent-step grow (reported as `bound`; no time is measured).
void BM_macs(benchmark::State& state) {
  const JobConfig c = sensing_job(int(state.range(0)));
  const int inputs = kInputs + sense_inputs(c.agent.senses);
  for (auto _ : state) benchmark::DoNotOptimize(inputs);
  state.counters["inputs"] = inputs;
  state.counters["macs"] = network_macs(c.network, inputs);
  state.counters["bound"] = network_macs(c.network, kInputs) / network_macs(c.network, inputs);
}

BENCHMARK(BM_peak_mul_add)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_macs)->DenseRange(0, 4)->Iterations(1);
BENCHMARK(BM_random_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_random_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_evolved_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_evolved_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_isa_baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_isa_avx2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_isa_avx512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_trained_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_trained_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_stochastic_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_worlds16_stochastic_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_threads_1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_threads_2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ga_300_fast)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ga_300_reference)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_hidden_1)->Apply(hidden_sizes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_water_fast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_senses)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_senses_trained)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_water_reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hidden_2)->Apply(hidden_sizes)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ala

BENCHMARK_MAIN();

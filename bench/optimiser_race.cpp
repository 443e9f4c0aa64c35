// The optimiser race (docs/optimisers.md, scripts/race): each of our optimiser presets and
// pagmo2's sga and cmaes on the same problem, the Table 1 world, network and fitness, one
// thread each, seed after seed. pagmo lives each genome with our reference evaluator
// (ala::live) wrapped as a pagmo problem (fitness = -age, since pagmo minimises; genes bounded
// to [-1, 1], the range the paper's GA draws from); our presets use the fast evaluator, as a
// job does. For every (optimiser, seed) it prints one JSON line: solved, the generations, the
// agent-steps and the time (wall and CPU of this thread) until the first living agent (age
// max_age), or until the generation cap when none lived.
//
// With --worlds K, the unseen-worlds setting (docs/generalisation.md) instead of the Table 1
// world: each seed s trains on K generated worlds of its own (SIZE x SIZE torus, one home, two
// energy cells, generator seed 1000 x SIZE + s, as scripts/generalisation draws them), fitness
// the mean age over the K lives, solved when every one of them reaches max_age. pagmo's problem
// lives each genome in the same K worlds (the same trials) and returns minus the sum of ages.
// No contender solves that within 2000 generations (6x6, K = 2 or 4, seeds 1 to 4), so
// --target-age A makes "solved" a mean age of at least A over the K lives instead of max_age.
//
//   optimiser_race [--seeds N] [--first-seed S] [--only NAME[,NAME...]] [--cap G]
//                  [--cma-cap G] [--worlds K] [--world-size SIZE] [--target-age A]
//                  [--preset NAME=JSON ...] [--list]
//
// --preset adds a contender: one of our optimisers with that `optimiser` section (for example
// snes_sigma1='{"kind": "snes", "sigma": 1}'), raced under the generation cap.
//
// Not a test and not part of CI (it takes many minutes); CI only builds it.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "ala/config/config.hpp"
#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/run.hpp"

namespace {

using nlohmann::json;

double wall_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

struct Outcome {
  bool solved = false;
  int generations = 0;
  std::uint64_t agent_steps = 0;
  double wall_ms = 0;
  double cpu_ms = 0;
  double best_age = 0;  // the best mean age over the training lives, at the end
};

// The problem every contender of a seed faces: the Table 1 world, or `worlds` generated ones.
struct Setting {
  int worlds = 0;  // 0: the Table 1 world
  int world_size = 6;
  // The mean age over the training lives that counts as solved; 0: agent.max_age (500).
  int target_age = 0;

  // The job of seed `seed` (one run), without its optimiser and generation cap.
  json job(std::uint64_t seed) const {
    json j = {{"seed", seed}, {"runs", 1}};
    if (worlds > 0)
      j["worlds"] = {{{"generate",
                       {{"rows", world_size},
                        {"cols", world_size},
                        {"homes", 1},
                        {"energy", 2},
                        {"count", worlds},
                        {"seed", 1000 * std::uint64_t(world_size) + seed}}},
                      {"topology", "torus"}}};
    return j;
  }
};

// One of our presets: the setting's job for seed `seed` with this optimiser section.
Outcome run_ours(const Setting& setting, const json& optimiser, int max_generations,
                 std::uint64_t seed) {
  json j = setting.job(seed);
  j["ga"] = {{"max_generations", max_generations}};
  if (!optimiser.is_null()) j["optimiser"] = optimiser;
  const auto config = std::make_shared<const ala::JobConfig>(ala::parse_job_config(j));
  const double wall0 = wall_ms(), cpu0 = cpu_ms();
  ala::Run run(config, 0);
  ala::PopulationEvaluator evaluator(run.environment());
  const double target = setting.target_age > 0 ? setting.target_age : config->agent.max_age;
  Outcome o;
  while (!run.finished() && !o.solved) {
    run.evaluate(evaluator, 0, run.population().size());
    o.agent_steps += run.complete_generation().agent_steps;
    o.solved = run.best_age() >= target;
  }
  o.wall_ms = wall_ms() - wall0;
  o.cpu_ms = cpu_ms() - cpu0;
  o.generations = run.generation();
  o.best_age = run.best_age();
  return o;
}

// The job's problem for pagmo: each genome lives the job's training trials (one life per
// training world) with the reference evaluator, fitness minus the sum of the ages (the job's
// mean age times the number of worlds: the same ranking). Copies share the environment, the
// trials and the step counter.
struct AgeProblem {
  std::shared_ptr<const ala::Environment> env;
  std::shared_ptr<const std::vector<ala::Trial>> trials;
  std::shared_ptr<std::uint64_t> steps;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double sum = 0;
    for (const ala::Trial& t : *trials) {
      const ala::Life life = ala::live(*env, x, t);
      *steps += std::uint64_t(life.age);
      sum += double(life.age);
    }
    return {-sum};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const std::size_t n = ala::genome_length(env->network);
    return {pagmo::vector_double(n, -1.0), pagmo::vector_double(n, 1.0)};
  }
  std::string get_name() const { return "ALA training worlds (fitness = -sum of ages)"; }
};

// A pagmo algorithm advanced one generation per evolve() call, so that the first living agent
// is seen in the generation it appears. The first generation is the initial population.
Outcome run_pagmo(const Setting& setting, const std::function<pagmo::algorithm(unsigned)>& make,
                  unsigned population, int max_generations, std::uint64_t seed) {
  const ala::JobConfig config = ala::parse_job_config(setting.job(seed));
  const auto env = std::make_shared<const ala::Environment>(config);
  // Without random starts or slips the trials do not depend on the generation.
  AgeProblem udp{env,
                 std::make_shared<const std::vector<ala::Trial>>(
                     ala::draw_trials(*env, config.seed, 1, ala::TrialStream::training)),
                 std::make_shared<std::uint64_t>(0)};
  const auto steps = udp.steps;
  const double target =
      -double(setting.target_age > 0 ? setting.target_age : config.agent.max_age) *
      double(udp.trials->size());
  const double wall0 = wall_ms(), cpu0 = cpu_ms();
  pagmo::algorithm algo = make(unsigned(seed));
  pagmo::population pop(pagmo::problem(udp), population, unsigned(seed));
  Outcome o;
  o.generations = 1;
  double best = pop.champion_f()[0];
  o.solved = best <= target;
  while (!o.solved && o.generations < max_generations) {
    pop = algo.evolve(pop);
    ++o.generations;
    // The best of this generation, not the champion of all time: cmaes does not keep the best.
    for (const auto& f : pop.get_f()) best = std::min(best, f[0]);
    o.solved = best <= target;
  }
  o.best_age = -best / double(udp.trials->size());
  o.wall_ms = wall_ms() - wall0;
  o.cpu_ms = cpu_ms() - cpu0;
  o.agent_steps = *steps;
  return o;
}

struct Contender {
  std::string name;
  int max_generations;
  std::function<Outcome(std::uint64_t)> run;
};

// `cma_cap`: the generation cap of full CMA-ES (ours and pagmo's). It decomposes a 540 x 540
// matrix every few generations (ours) and costs seconds a generation (pagmo's, measured: 427 s
// for 50 generations on this loaded machine), so the race caps it.
// `cap`: the generation cap of the others (the paper's max_generations, 2000, by default).
std::vector<Contender> contenders(const Setting& setting, int cap, int cma_cap) {
  const unsigned lambda = 22;  // 4 + floor(3 ln 540), Hansen's default for the 540 genes
  std::vector<Contender> c;
  auto ours = [&](std::string name, json optimiser, int max) {
    c.push_back({std::move(name), max, [setting, optimiser, max](std::uint64_t seed) {
                   return run_ours(setting, optimiser, max, seed);
                 }});
  };
  ours("ga", nullptr, cap);
  ours("ga_plus", {{"kind", "ga_plus"}}, cap);
  ours("sep_cma_es", {{"kind", "sep_cma_es"}}, cap);
  ours("snes", {{"kind", "snes"}}, cap);
  ours("cma_es", {{"kind", "cma_es"}}, cma_cap);
  c.push_back({"pagmo_sga", cap, [setting, cap](std::uint64_t seed) {
                 // The settings of issue 15: (mu + lambda) "pure elitism" (sga's only
                 // reinsertion), single-point crossover with pagmo's default cr = 0.9, uniform
                 // mutation of each gene with probability 0.02, tournaments of 5.
                 auto make = [](unsigned s) {
                   return pagmo::algorithm(pagmo::sga(1u, 0.9, 1.0, 0.02, 1.0, 5u, "single",
                                                      "uniform", "tournament", s));
                 };
                 return run_pagmo(setting, make, 500, cap, seed);
               }});
  // `lambda` is a constant, read by value: not captured (clang 14 refuses the capture).
  c.push_back({"pagmo_cmaes", cma_cap, [setting, cma_cap](std::uint64_t seed) {
                 // Hansen's defaults (-1 lets pagmo compute them), sigma0 0.5 as ours; memory
                 // keeps the adaptation across the one-generation evolve() calls; the ftol and
                 // xtol stops are off (an age plateau would end the run early).
                 auto make = [](unsigned s) {
                   return pagmo::algorithm(
                       pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 0.0, 0.0, true, false, s));
                 };
                 return run_pagmo(setting, make, lambda, cma_cap, seed);
               }});
  return c;
}

// Whether `name` is one of the comma-separated names of `list`.
bool listed(const std::string& list, const std::string& name) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    if (list.compare(start, end - start, name) == 0) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20;
  std::uint64_t first = 1;
  std::string only;
  bool list = false;
  int cma_cap = 50;
  int cap = 2000;
  Setting setting;
  std::vector<std::pair<std::string, json>> presets;  // --preset NAME=JSON
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "optimiser_race: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seeds")
      seeds = std::atoi(value().c_str());
    else if (a == "--first-seed")
      first = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--only")
      only = value();
    else if (a == "--cma-cap")
      cma_cap = std::atoi(value().c_str());
    else if (a == "--cap")
      cap = std::atoi(value().c_str());
    else if (a == "--worlds")
      setting.worlds = std::atoi(value().c_str());
    else if (a == "--world-size")
      setting.world_size = std::atoi(value().c_str());
    else if (a == "--target-age")
      setting.target_age = std::atoi(value().c_str());
    else if (a == "--preset") {
      const std::string v = value();
      const std::size_t eq = v.find('=');
      json optimiser =
          eq == std::string::npos ? json() : json::parse(v.substr(eq + 1), nullptr, false);
      if (eq == 0 || optimiser.is_discarded() || !optimiser.is_object()) {
        std::fprintf(stderr, "optimiser_race: --preset wants NAME={\"kind\": ...}, got %s\n",
                     v.c_str());
        return 2;
      }
      presets.emplace_back(v.substr(0, eq), std::move(optimiser));
    } else if (a == "--list")
      list = true;
    else {
      std::fprintf(stderr,
                   "usage: optimiser_race [--seeds N] [--first-seed S] [--only A,B] "
                   "[--cap G] [--cma-cap G] [--worlds K] [--world-size SIZE] "
                   "[--target-age A] [--preset NAME=JSON] [--list]\n");
      return 2;
    }
  }
  if (setting.worlds < 0 || setting.world_size < 2 || cap < 1 || cma_cap < 1 ||
      setting.target_age < 0) {
    std::fprintf(stderr,
                 "optimiser_race: --worlds must be >= 0, --world-size >= 2, the caps "
                 ">= 1\n");
    return 2;
  }
  auto all = contenders(setting, cap, cma_cap);
  for (const auto& [name, optimiser] : presets) {
    try {
      (void)ala::parse_job_config(json{{"optimiser", optimiser}});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "optimiser_race: --preset %s: %s\n", name.c_str(), e.what());
      return 2;
    }
    // An init-capture: clang 14 does not capture a structured binding.
    all.push_back({name, cap, [setting, preset = optimiser, cap](std::uint64_t seed) {
                     return run_ours(setting, preset, cap, seed);
                   }});
  }
  if (list) {
    for (const auto& c : all) std::printf("%s\n", c.name.c_str());
    return 0;
  }
  // Seed after seed, every contender in turn: load from elsewhere on the machine then falls on
  // all of them alike.
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t seed = first + std::uint64_t(k);
    for (const auto& c : all) {
      if (!only.empty() && !listed(only, c.name)) continue;
      const Outcome o = c.run(seed);
      std::printf("%s\n", json{{"optimiser", c.name},
                               {"seed", seed},
                               {"max_generations", c.max_generations},
                               {"worlds", setting.worlds},
                               {"world_size", setting.world_size},
                               {"target_age", setting.target_age},
                               {"solved", o.solved},
                               {"generations", o.generations},
                               {"agent_steps", o.agent_steps},
                               {"wall_ms", o.wall_ms},
                               {"cpu_ms", o.cpu_ms},
                               {"best_age", o.best_age}}
                              .dump()
                              .c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

// Writes tests/data/evolved_population.bin: a population that lives long, as raw little-endian
// doubles, 540 per genome. It is run 0 (seed 1) of the Table 1 job evolved with max_age raised
// to 1000, until it first lives 1000 steps (generation 186; its mean age under the defaults is
// 389). Rerun it only if the GA changes.
// The agreement test and the benchmarks read it. Usage:
//   make_evolved_population OUT.bin
#include <cstdio>
#include <fstream>

#include "ala/life/life.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_evolved_population OUT.bin\n");
    return 2;
  }
  auto longer = std::make_shared<ala::JobConfig>();
  longer->agent.max_age = 1000;
  longer->ga.max_generations = 2000;
  std::shared_ptr<const ala::JobConfig> config = longer;
  ala::ThreadPool pool(2);
  ala::Run run(config, 0);
  while (!run.finished()) run.step(pool);
  const auto& p = run.population();
  std::ofstream out(argv[1], std::ios::binary);
  out.write(reinterpret_cast<const char*>(p.genes.data()), std::streamsize(p.genes.size() * 8));
  // The ages they live under the default configuration (max_age 500).
  const ala::JobConfig defaults;
  const ala::Environment env(defaults);
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += ala::live(env, p.genome(i)).age;
  std::printf("generation %d, %zu genomes, mean age %.1f under the defaults\n", run.generation(),
              p.size(), sum / double(p.size()));
  return out ? 0 : 1;
}

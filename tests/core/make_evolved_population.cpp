// Writes tests/data/evolved_population.bin: the population of the Table 1 job's run 0 (seed 1)
// in the generation where it first reached max_age, as raw little-endian doubles, 540 per genome.
// The agreement test and the benchmarks read it as a population that lives long. Usage:
//   make_evolved_population OUT.bin
#include <cstdio>
#include <fstream>

#include "ala/run.hpp"
#include "ala/thread_pool.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_evolved_population OUT.bin\n");
    return 2;
  }
  auto config = std::make_shared<const ala::JobConfig>();
  ala::ThreadPool pool(2);
  ala::Run run(config, 0);
  while (!run.finished()) run.step(pool);
  const auto& p = run.population();
  std::ofstream out(argv[1], std::ios::binary);
  out.write(reinterpret_cast<const char*>(p.genes.data()), std::streamsize(p.genes.size() * 8));
  std::printf("generation %d, solved %d, %zu genomes\n", run.generation(), int(run.solved()),
              p.size());
  return out ? 0 : 1;
}

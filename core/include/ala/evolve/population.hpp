// A Population is one generation of genomes stored as a single contiguous block (genome i at
// genes[i * L]), with each genome's fitness. A fitness of kUnknownFitness means the genome has
// not lived yet; breeding copies a parent's fitness into a child that is an exact copy of it,
// since in this deterministic world it would live the same life again.
// Not thread-safe for writes; disjoint genomes may be written from different threads.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace ala {

inline constexpr int kUnknownFitness = -1;

struct Population {
  Population() = default;
  Population(std::size_t size, std::size_t genome_length)
      : length(genome_length), genes(size * genome_length), fitness(size, kUnknownFitness) {}

  std::size_t size() const { return fitness.size(); }
  std::span<double> genome(std::size_t i) { return {genes.data() + i * length, length}; }
  std::span<const double> genome(std::size_t i) const {
    return {genes.data() + i * length, length};
  }

  std::size_t length = 0;
  std::vector<double> genes;
  std::vector<int> fitness;
};

}  // namespace ala

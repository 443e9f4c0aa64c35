// The stored evolved population (tests/data/evolved_population.bin, made by
// make_evolved_population): 500 genomes of the default network from a run that reached
// max_age 1000: under the defaults their mean age is 389.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

#include "ala/evolve/population.hpp"
#include "ala/network/network_shape.hpp"

namespace ala::testing {

inline Population evolved_population() {
  const std::string path = std::string(ALA_TEST_DATA_DIR) + "/evolved_population.bin";
  std::ifstream in(path, std::ios::binary);
  const std::size_t L = genome_length(NetworkConfig{});
  Population p(500, L);
  in.read(reinterpret_cast<char*>(p.genes.data()),
          std::streamsize(p.genes.size() * sizeof(double)));
  if (!in) throw std::runtime_error(path + ": cannot be read");
  return p;
}

}  // namespace ala::testing

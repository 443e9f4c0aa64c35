// GaConfig is the paper's genetic algorithm in a job's configuration (SPEC section 5, `ga`): the
// population, the generations, the rates of the three ways a child is bred (breeding.hpp), the
// tournament and the crossover. Plain values: safe to share between threads once built.
#pragma once

#include "ala/input/names.hpp"

namespace ala {

enum class CrossoverKind { one_point, two_point, uniform };
inline constexpr NameTable<CrossoverKind, 3> kCrossoverNames = {
    {"one_point", CrossoverKind::one_point},
    {"two_point", CrossoverKind::two_point},
    {"uniform", CrossoverKind::uniform}};
inline const char* to_string(CrossoverKind k) { return name_of(k, kCrossoverNames); }

struct GaConfig {
  int population = 500;
  int max_generations = 2000;
  double crossover_rate = 0.5;
  double mutation_rate = 0.4;
  double reproduction_rate = 0.1;
  int tournament_size = 5;
  CrossoverKind crossover = CrossoverKind::one_point;
  double gene_mutation_probability = 0.02;
  int elitism = 0;
};

}  // namespace ala

// An Optimiser is what a Run breeds with: it fills the first generation and, from each
// evaluated generation, the next one (docs/optimisers.md). make_optimiser() builds the one a
// job's configuration selects: the paper's GA (breeding.hpp), the (mu + lambda) GA (ga_plus.hpp),
// or an evolution strategy (cma_es.hpp, snes.hpp) behind a Population adapter.
//
// Determinism: an optimiser draws only from the Random it is given, and its update is a fixed
// sequence of operations, so a run is the same at any number of evaluation threads. Its state
// beyond the population goes into the run's checkpoint through save()/load(), so a restored run
// goes on exactly as the original.
// Not thread-safe: one per run, used only in the run's single-threaded phase.
#pragma once

#include <memory>

#include "ala/evolve/optimiser_state.hpp"
#include "ala/evolve/population.hpp"
#include "ala/random/random.hpp"

namespace ala {

struct JobConfig;

class Optimiser {
 public:
  virtual ~Optimiser() = default;
  // Fills `p` (population_size(config) genomes) with the first generation, fitness unknown.
  virtual void first_generation(Random& rng, Population& p) = 0;
  // Fills `next` (same shape as `evaluated`). A genome whose fitness is known (a copy of an
  // evaluated one) may carry it; any other has kUnknownFitness.
  // REQUIRES: every fitness in `evaluated` is known.
  virtual void next_generation(const Population& evaluated, Random& rng, Population& next) = 0;
  // The state that next_generation() depends on besides its arguments.
  virtual void save(StateWriter&) const {}
  // Throws InputError if the state does not fit this optimiser.
  virtual void load(StateReader&) {}
};

// REQUIRES: `c` came from parse_job_config.
std::unique_ptr<Optimiser> make_optimiser(const JobConfig& c);

}  // namespace ala

// OptimiserConfig chooses how a run turns one evaluated generation into the next: the paper's GA
// (the default, configured by the job's `ga` section alone) or one of the presets of
// docs/optimisers.md. It is the optional `optimiser` section of the job configuration; a job
// without it, or with {"kind": "ga"}, is the paper's GA bit for bit. parse_optimiser_config()
// checks it (after the network and `ga` sections, which it depends on); every refusal is an
// InputError naming the field. Plain values: safe to share between threads once built.
// population_size() and describe_optimiser(), which read the `ga` section too, are config.hpp's.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "ala/input/names.hpp"

namespace ala {

enum class OptimiserKind {
  ga,          // the paper's generational GA (SPEC section 5)
  ga_plus,     // (mu + lambda): parents and children compete, the best `ga.population` survive
  cma_es,      // Hansen's (mu/mu_w, lambda)-CMA-ES, full covariance matrix
  sep_cma_es,  // the same with a diagonal covariance matrix (Ros and Hansen 2008)
  snes,        // separable natural evolution strategy (Schaul, Glasmachers, Schmidhuber 2011)
};
inline constexpr NameTable<OptimiserKind, 5> kOptimiserKindNames = {
    {"ga", OptimiserKind::ga},
    {"ga_plus", OptimiserKind::ga_plus},
    {"cma_es", OptimiserKind::cma_es},
    {"sep_cma_es", OptimiserKind::sep_cma_es},
    {"snes", OptimiserKind::snes}};
inline const char* to_string(OptimiserKind k) { return name_of(k, kOptimiserKindNames); }
inline bool is_evolution_strategy(OptimiserKind k) {
  return k == OptimiserKind::cma_es || k == OptimiserKind::sep_cma_es || k == OptimiserKind::snes;
}

enum class MutationKind { replace, gaussian };
inline constexpr NameTable<MutationKind, 2> kMutationKindNames = {
    {"replace", MutationKind::replace}, {"gaussian", MutationKind::gaussian}};
inline const char* to_string(MutationKind k) { return name_of(k, kMutationKindNames); }

struct OptimiserConfig {
  OptimiserKind kind = OptimiserKind::ga;
  // ga_plus: how a mutated gene changes (a fresh uniform value, or plus sigma * N(0, 1)).
  MutationKind mutation = MutationKind::gaussian;
  // ga_plus: the standard deviation of a Gaussian mutation. cma_es, sep_cma_es, snes: the
  // initial step size.
  double sigma = 0.0;
  // cma_es, sep_cma_es, snes: samples per generation (lambda); 0 in a parsed configuration
  // never occurs: parse_optimiser_config puts Hansen's default 4 + floor(3 ln n) there.
  int population = 0;
};

// The largest genome full CMA-ES accepts: its n x n covariance matrix and eigenvectors.
inline constexpr std::size_t kMaxCmaEsGenes = 2000;

// Reads `j` (the `optimiser` member; nullptr when absent), filling the defaults of its kind for
// a genome of `genes` genes (the job's network). Throws InputError.
OptimiserConfig parse_optimiser_config(const nlohmann::json* j, std::size_t genes);
// The section as parse_optimiser_config reads it back; null for the paper's GA, whose jobs keep
// the configuration they had before optimisers were selectable.
nlohmann::json optimiser_config_to_json(const OptimiserConfig& o);

}  // namespace ala

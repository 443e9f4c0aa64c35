// The optimiser of a job as the rest of the job's configuration sizes it (config.hpp).
#include <sstream>

#include "ala/config/config.hpp"

namespace ala {

std::size_t population_size(const JobConfig& c) {
  return is_evolution_strategy(c.optimiser.kind) ? std::size_t(c.optimiser.population)
                                                 : std::size_t(c.ga.population);
}

std::string describe_optimiser(const JobConfig& c) {
  const OptimiserConfig& o = c.optimiser;
  std::ostringstream s;
  s << to_string(o.kind);
  switch (o.kind) {
    case OptimiserKind::ga:
      s << " (the paper's GA: generational, elitism " << c.ga.elitism << ")";
      break;
    case OptimiserKind::ga_plus:
      s << " ((mu + lambda) = (" << c.ga.population << " + " << c.ga.population << "), "
        << to_string(o.mutation) << " mutation";
      if (o.mutation == MutationKind::gaussian) s << ", sigma " << o.sigma;
      s << ")";
      break;
    default:
      s << " (lambda " << o.population << ", sigma " << o.sigma << ")";
      break;
  }
  return s.str();
}

}  // namespace ala

// Parsing of the optional `optimiser` section. It reads its few fields itself rather than
// through config.cpp's reader so that the two files change independently; the messages follow
// the same form ("optimiser.sigma: must be ... (got ...)"), in json_fields.hpp's words.
#include "ala/evolve/optimiser_config.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "ala/input/json_fields.hpp"

namespace ala {
namespace {

using input::shown;
using nlohmann::json;

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  input::fail("optimiser." + key, what);
}

// Hansen's default population size, also SNES's (Schaul et al. 2011).
int default_lambda(std::size_t n) { return 4 + int(std::floor(3.0 * std::log(double(n)))); }

}  // namespace

OptimiserConfig parse_optimiser_config(const json* j, std::size_t genes) {
  OptimiserConfig o;
  if (j) {
    if (!j->is_object()) input::fail("optimiser", "must be an object (got " + shown(*j) + ")");
    if (const auto it = j->find("kind"); it != j->end())
      o.kind = input::choice(*it, "optimiser.kind", kOptimiserKindNames);
  }
  // The fields each kind reads; any other is refused, so that a setting never silently does
  // nothing.
  const bool es = is_evolution_strategy(o.kind);
  const bool plus = o.kind == OptimiserKind::ga_plus;
  o.sigma = plus ? 0.5 : es ? 0.5 : 0.0;
  o.population = es ? default_lambda(genes) : 0;
  if (!j) return o;
  for (const auto& [key, v] : j->items()) {
    if (key == "kind") continue;
    const bool known = key == "mutation" || key == "sigma" || key == "population";
    if (!known) fail(key, "unknown field");
    const bool applies = (plus && key != "population") || (es && key != "mutation");
    if (!applies) fail(key, std::string("is not a setting of kind \"") + to_string(o.kind) + "\"");
    if (key == "mutation") {
      o.mutation = input::choice(v, "optimiser." + key, kMutationKindNames);
    } else if (key == "sigma") {
      const double x = v.is_number() ? v.get<double>() : NAN;
      if (!v.is_number() || !std::isfinite(x) || x <= 0 || x > 1e6)
        fail(key, "must be a number greater than 0 and at most 1000000 (got " + shown(v) + ")");
      o.sigma = x;
    } else {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 4 || v.get<std::int64_t>() > 100000 ||
          (v.is_number_unsigned() && v.get<std::uint64_t>() > 100000))
        fail(key, "must be an integer between 4 and 100000 (got " + shown(v) + ")");
      o.population = v.get<int>();
    }
  }
  if (plus && o.mutation == MutationKind::replace && j->contains("sigma"))
    fail("sigma", "applies only to mutation \"gaussian\" (mutation is \"replace\")");
  if (o.kind == OptimiserKind::cma_es && genes > kMaxCmaEsGenes)
    fail("kind", "\"cma_es\" keeps an n x n covariance matrix and takes at most " +
                     std::to_string(kMaxCmaEsGenes) + " genes; this network has " +
                     std::to_string(genes) + " (use \"sep_cma_es\" or \"snes\")");
  return o;
}

json optimiser_config_to_json(const OptimiserConfig& o) {
  switch (o.kind) {
    case OptimiserKind::ga:
      return nullptr;
    case OptimiserKind::ga_plus:
      if (o.mutation == MutationKind::replace)
        return {{"kind", to_string(o.kind)}, {"mutation", to_string(o.mutation)}};
      return {{"kind", to_string(o.kind)}, {"mutation", to_string(o.mutation)}, {"sigma", o.sigma}};
    default:
      return {{"kind", to_string(o.kind)}, {"population", o.population}, {"sigma", o.sigma}};
  }
}

}  // namespace ala

// Parsing of the optional `optimiser` section. It reads its few fields itself rather than
// through config.cpp's reader so that the two files change independently; the messages follow
// the same form ("optimiser.sigma: must be ... (got ...)").
#include "ala/optimiser_config.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ala/config.hpp"
#include "ala/input_error.hpp"
#include "ala/network_shape.hpp"

namespace ala {
namespace {

using nlohmann::json;

constexpr std::pair<const char*, OptimiserKind> kKinds[] = {
    {"ga", OptimiserKind::ga},
    {"ga_plus", OptimiserKind::ga_plus},
    {"cma_es", OptimiserKind::cma_es},
    {"sep_cma_es", OptimiserKind::sep_cma_es},
    {"snes", OptimiserKind::snes}};
constexpr std::pair<const char*, MutationKind> kMutations[] = {
    {"replace", MutationKind::replace}, {"gaussian", MutationKind::gaussian}};

template <class E, std::size_t N>
const char* name_of(E value, const std::pair<const char*, E> (&options)[N]) {
  for (const auto& [name, v] : options)
    if (v == value) return name;
  return "?";
}

std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw InputError("optimiser." + key, what);
}

template <class E, std::size_t N>
E choice(const std::string& key, const json& v, const std::pair<const char*, E> (&options)[N]) {
  std::string names;
  for (const auto& [name, value] : options) {
    if (v.is_string() && v.get<std::string>() == name) return value;
    names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
  }
  fail(key, "must be one of " + names + " (got " + shown(v) + ")");
}

bool is_evolution_strategy(OptimiserKind k) {
  return k == OptimiserKind::cma_es || k == OptimiserKind::sep_cma_es || k == OptimiserKind::snes;
}

// Hansen's default population size, also SNES's (Schaul et al. 2011).
int default_lambda(std::size_t n) { return 4 + int(std::floor(3.0 * std::log(double(n)))); }

}  // namespace

void parse_optimiser_config(const json* j, JobConfig& c) {
  OptimiserConfig& o = c.optimiser;
  o = OptimiserConfig{};
  const std::size_t genes = genome_length(c.network);
  if (j) {
    if (!j->is_object()) throw InputError("optimiser", "must be an object (got " + shown(*j) + ")");
    if (const auto it = j->find("kind"); it != j->end()) o.kind = choice("kind", *it, kKinds);
  }
  // The fields each kind reads; any other is refused, so that a setting never silently does
  // nothing.
  const bool es = is_evolution_strategy(o.kind);
  const bool plus = o.kind == OptimiserKind::ga_plus;
  o.sigma = plus ? 0.5 : es ? 0.5 : 0.0;
  o.population = es ? default_lambda(genes) : 0;
  if (!j) return;
  for (const auto& [key, v] : j->items()) {
    if (key == "kind") continue;
    const bool known = key == "mutation" || key == "sigma" || key == "population";
    if (!known) fail(key, "unknown field");
    const bool applies = (plus && key != "population") || (es && key != "mutation");
    if (!applies)
      fail(key, std::string("is not a setting of kind \"") + to_string(o.kind) + "\"");
    if (key == "mutation") {
      o.mutation = choice(key, v, kMutations);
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

const char* to_string(OptimiserKind k) { return name_of(k, kKinds); }
const char* to_string(MutationKind k) { return name_of(k, kMutations); }

}  // namespace ala

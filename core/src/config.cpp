// Parsing and validation of the job configuration: every rule of SPEC section 9 in one place.
#include "ala/config.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ala/input_error.hpp"
#include "ala/network_shape.hpp"

namespace ala {
namespace {

using nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// Reads the members of one JSON object, each at most once; finish() refuses the rest.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_, "must be an object (got " + shown(j_) + ")");
  }

  [[noreturn]] static void fail(const std::string& field, const std::string& what) {
    throw InputError(field, what);
  }

  std::string field(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* member(const char* key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  void integer(const char* key, int& out, long long lo, long long hi) {
    std::int64_t v = out;
    integer64(key, v, lo, hi);
    out = int(v);
  }

  void integer64(const char* key, std::int64_t& out, long long lo, long long hi) {
    const json* v = member(key);
    if (!v) return;
    if (!v->is_number_integer()) fail(field(key), "must be an integer (got " + shown(*v) + ")");
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > std::uint64_t(hi)) out_of(key, lo, hi, *v);
    const auto x = v->get<std::int64_t>();
    if (x < lo || x > hi) out_of(key, lo, hi, *v);
    out = x;
  }

  void number(const char* key, double& out, double lo, double hi, bool open_low = false) {
    const json* v = member(key);
    if (!v) return;
    if (!v->is_number()) fail(field(key), "must be a number (got " + shown(*v) + ")");
    const double x = v->get<double>();
    if (!std::isfinite(x) || x > hi || x < lo || (open_low && x == lo)) {
      std::ostringstream m;
      m.precision(17);
      m << "must be " << (open_low ? "greater than " : "between ") << lo
        << (open_low ? " and at most " : " and ") << hi << " (got " << shown(*v) << ")";
      fail(field(key), m.str());
    }
    out = x;
  }

  template <class E, std::size_t N>
  void choice(const char* key, E& out, const std::pair<const char*, E> (&options)[N]) {
    const json* v = member(key);
    if (!v) return;
    std::string names;
    for (const auto& [name, value] : options) {
      if (v->is_string() && v->get<std::string>() == name) {
        out = value;
        return;
      }
      names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
    }
    fail(field(key), "must be one of " + names + " (got " + shown(*v) + ")");
  }

  void finish() const {
    for (const auto& [key, value] : j_.items()) {
      if (!seen_.count(key)) fail(field(key.c_str()), "unknown field");
    }
  }

 private:
  [[noreturn]] void out_of(const char* key, long long lo, long long hi, const json& v) const {
    fail(field(key), "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                         " (got " + shown(v) + ")");
  }

  const json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

constexpr std::pair<const char*, Topology> kTopologies[] = {{"torus", Topology::torus},
                                                            {"bounded", Topology::bounded}};
constexpr std::pair<const char*, Activation> kActivations[] = {
    {"linear", Activation::linear}, {"tanh", Activation::tanh},
    {"sigmoid", Activation::sigmoid}, {"relu", Activation::relu}};
constexpr std::pair<const char*, CrossoverKind> kCrossovers[] = {
    {"one_point", CrossoverKind::one_point}, {"two_point", CrossoverKind::two_point},
    {"uniform", CrossoverKind::uniform}};
constexpr std::pair<const char*, StopWhenSolved> kStops[] = {{"run", StopWhenSolved::run},
                                                             {"job", StopWhenSolved::job}};

template <class E, std::size_t N>
const char* name_of(E value, const std::pair<const char*, E> (&options)[N]) {
  for (const auto& [name, v] : options)
    if (v == value) return name;
  return "?";
}

constexpr int kMaxGridSide = 64;
constexpr double kMaxLevel = 1e6;

void parse_layout(ObjectReader& r, std::vector<std::string>& layout) {
  const json* v = r.member("layout");
  if (!v) return;
  const std::string field = r.field("layout");
  if (!v->is_array() || v->empty() || v->size() > kMaxGridSide)
    r.fail(field, "must be an array of 1 to " + std::to_string(kMaxGridSide) +
                      " strings (got " + shown(*v) + ")");
  std::vector<std::string> rows;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& row = (*v)[i];
    const std::string row_field = field + "[" + std::to_string(i) + "]";
    if (!row.is_string()) r.fail(row_field, "must be a string (got " + shown(row) + ")");
    const auto s = row.get<std::string>();
    if (s.empty() || s.size() > kMaxGridSide)
      r.fail(row_field, "must have 1 to " + std::to_string(kMaxGridSide) + " cells (got " +
                            std::to_string(s.size()) + ")");
    if (!rows.empty() && s.size() != rows.front().size())
      r.fail(row_field, "must have as many cells as row 0 (" +
                            std::to_string(rows.front().size()) + "), got " +
                            std::to_string(s.size()));
    for (char c : s) {
      if (c != '0' && c != '.' && c != 'H' && c != 'E')
        r.fail(row_field, std::string("has the character '") + c +
                              "': cells are 0 or . (empty), H (home), E (energy)");
    }
    rows.push_back(s);
  }
  layout = std::move(rows);
}

void parse_world(const json& j, WorldConfig& w) {
  ObjectReader r(j, "world");
  parse_layout(r, w.layout);
  r.choice("topology", w.topology, kTopologies);
  r.number("energy_per_cell", w.energy_per_cell, 0, kMaxLevel);
  r.number("maintenance_per_home", w.maintenance_per_home, 0, kMaxLevel);
  r.integer("energy_regrowth_delay", w.energy_regrowth_delay, 0, 1000000);
  r.finish();
}

void parse_agent(const json& j, AgentConfig& a, const WorldConfig& w) {
  ObjectReader r(j, "agent");
  if (const json* v = r.member("start")) {
    const auto rows = int(w.layout.size()), cols = int(w.layout.front().size());
    const bool pair = v->is_array() && v->size() == 2 && (*v)[0].is_number_integer() &&
                      (*v)[1].is_number_integer();
    if (!pair) r.fail("agent.start", "must be [row, col], two integers (got " + shown(*v) + ")");
    const auto row = (*v)[0].get<long long>(), col = (*v)[1].get<long long>();
    if (row < 0 || row >= rows || col < 0 || col >= cols)
      r.fail("agent.start", "must be inside the " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " world (got " + shown(*v) + ")");
    a.start_row = int(row);
    a.start_col = int(col);
  }
  r.number("initial_energy", a.initial_energy, 0, kMaxLevel);
  r.number("initial_maintenance", a.initial_maintenance, 0, kMaxLevel);
  r.number("max_energy", a.max_energy, 0, kMaxLevel, true);
  r.number("max_maintenance", a.max_maintenance, 0, kMaxLevel, true);
  r.number("energy_cost", a.energy_cost, 0, kMaxLevel);
  r.number("maintenance_cost", a.maintenance_cost, 0, kMaxLevel);
  r.integer("max_age", a.max_age, 1, 100000);
  r.finish();
}

void parse_network(const json& j, NetworkConfig& n) {
  ObjectReader r(j, "network");
  r.integer("hidden", n.hidden, 1, 1000);
  r.integer("context", n.context, 0, 1000);
  r.choice("activation", n.activation, kActivations);
  r.finish();
  if (n.context > n.hidden)
    r.fail("network.context", "must be at most network.hidden (" + std::to_string(n.hidden) +
                                  "), got " + std::to_string(n.context));
}

void parse_ga(const json& j, GaConfig& g) {
  ObjectReader r(j, "ga");
  r.integer("population", g.population, 2, 100000);
  r.integer("max_generations", g.max_generations, 1, 1000000);
  r.number("crossover_rate", g.crossover_rate, 0, 1);
  r.number("mutation_rate", g.mutation_rate, 0, 1);
  r.number("reproduction_rate", g.reproduction_rate, 0, 1);
  r.integer("tournament_size", g.tournament_size, 1, 100000);
  r.choice("crossover", g.crossover, kCrossovers);
  r.number("gene_mutation_probability", g.gene_mutation_probability, 0, 1);
  r.integer("elitism", g.elitism, 0, 100000);
  r.finish();
  const double sum = g.crossover_rate + g.mutation_rate + g.reproduction_rate;
  if (std::abs(sum - 1.0) > 1e-9) {
    std::ostringstream m;
    m.precision(17);
    m << "crossover_rate + mutation_rate + reproduction_rate must be 1 (got " << sum << ")";
    r.fail("ga.reproduction_rate", m.str());
  }
  if (g.tournament_size > g.population)
    r.fail("ga.tournament_size", "must be at most ga.population (" +
                                     std::to_string(g.population) + "), got " +
                                     std::to_string(g.tournament_size));
  if (g.elitism >= g.population)
    r.fail("ga.elitism", "must be less than ga.population (" + std::to_string(g.population) +
                             "), got " + std::to_string(g.elitism));
}

}  // namespace

JobConfig parse_job_config(const json& j) {
  JobConfig c;
  ObjectReader r(j, "");
  if (const json* v = r.member("name")) {
    if (!v->is_string()) r.fail("name", "must be a string (got " + shown(*v) + ")");
    c.name = v->get<std::string>();
    if (c.name.size() > 200)
      r.fail("name", "must be at most 200 characters (got " + std::to_string(c.name.size()) + ")");
  }
  std::int64_t seed = std::int64_t(c.seed);
  r.integer64("seed", seed, 0, std::int64_t(kMaxSeed));
  c.seed = std::uint64_t(seed);
  r.integer("runs", c.runs, 1, 100);
  r.choice("stop_when_solved", c.stop_when_solved, kStops);
  if (const json* v = r.member("world")) parse_world(*v, c.world);
  if (const json* v = r.member("agent")) parse_agent(*v, c.agent, c.world);
  if (const json* v = r.member("network")) parse_network(*v, c.network);
  if (const json* v = r.member("ga")) parse_ga(*v, c.ga);
  parse_optimiser_config(r.member("optimiser"), c);  // optimiser_config.cpp
  r.finish();

  const std::uint64_t bytes = std::uint64_t(c.runs) * std::uint64_t(population_size(c)) *
                              genome_length(c.network) * sizeof(double) * 2;
  if (bytes > kMaxJobPopulationBytes)
    r.fail(population_size(c) == std::size_t(c.ga.population) ? "ga.population"
                                                               : "optimiser.population",
           "runs x population x genome length needs " + std::to_string(bytes >> 20) +
               " MiB for the populations, more than the " +
               std::to_string(kMaxJobPopulationBytes >> 20) + " MiB one job may use");
  return c;
}

json job_config_to_json(const JobConfig& c) {
  json j{
      {"name", c.name},
      {"seed", c.seed},
      {"runs", c.runs},
      {"stop_when_solved", to_string(c.stop_when_solved)},
      {"world",
       {{"layout", c.world.layout},
        {"topology", to_string(c.world.topology)},
        {"energy_per_cell", c.world.energy_per_cell},
        {"maintenance_per_home", c.world.maintenance_per_home},
        {"energy_regrowth_delay", c.world.energy_regrowth_delay}}},
      {"agent",
       {{"start", {c.agent.start_row, c.agent.start_col}},
        {"initial_energy", c.agent.initial_energy},
        {"initial_maintenance", c.agent.initial_maintenance},
        {"max_energy", c.agent.max_energy},
        {"max_maintenance", c.agent.max_maintenance},
        {"energy_cost", c.agent.energy_cost},
        {"maintenance_cost", c.agent.maintenance_cost},
        {"max_age", c.agent.max_age}}},
      {"network",
       {{"hidden", c.network.hidden},
        {"context", c.network.context},
        {"activation", to_string(c.network.activation)}}},
      {"ga",
       {{"population", c.ga.population},
        {"max_generations", c.ga.max_generations},
        {"crossover_rate", c.ga.crossover_rate},
        {"mutation_rate", c.ga.mutation_rate},
        {"reproduction_rate", c.ga.reproduction_rate},
        {"tournament_size", c.ga.tournament_size},
        {"crossover", to_string(c.ga.crossover)},
        {"gene_mutation_probability", c.ga.gene_mutation_probability},
        {"elitism", c.ga.elitism}}},
  };
  // Absent for the paper's GA, so that its canonical configuration is what it always was.
  if (json o = optimiser_config_to_json(c.optimiser); !o.is_null()) j["optimiser"] = std::move(o);
  return j;
}

std::uint64_t run_seed(const JobConfig& c, int run) { return c.seed + std::uint64_t(run); }

const char* to_string(Topology t) { return name_of(t, kTopologies); }
const char* to_string(Activation a) { return name_of(a, kActivations); }
const char* to_string(CrossoverKind k) { return name_of(k, kCrossovers); }
const char* to_string(StopWhenSolved s) { return name_of(s, kStops); }

}  // namespace ala

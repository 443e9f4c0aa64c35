// Parsing and validation of the job configuration: every rule of SPEC section 9 in one place.
#include "ala/config/config.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ala/config/training_worlds.hpp"
#include "ala/input/json_fields.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/world/world_generator.hpp"

namespace ala {
namespace {

using nlohmann::json;

using input::shown;

// Reads the members of one JSON object, each at most once; finish() refuses the rest.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_, "must be an object (got " + shown(j_) + ")");
  }

  [[noreturn]] static void fail(const std::string& field, const std::string& what) {
    input::fail(field, what);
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
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > std::uint64_t(hi))
      out_of(key, lo, hi, *v);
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
  void choice(const char* key, E& out, const NameTable<E, N>& names) {
    if (const json* v = member(key)) out = input::choice(*v, field(key), names);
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

constexpr int kMaxGridSide = 64;
constexpr double kMaxLevel = 1e6;
constexpr int kMaxWorlds = 1000;  // per list, generators expanded
constexpr int kMaxEpisodes = 1000;

// The agent's further variables, whose letters a layout may use.
using Variables = std::vector<VariableConfig>;

void parse_layout(ObjectReader& r, std::vector<std::string>& layout, const Variables& vars) {
  const json* v = r.member("layout");
  if (!v) return;
  const std::string field = r.field("layout");
  if (!v->is_array() || v->empty() || v->size() > kMaxGridSide)
    r.fail(field, "must be an array of 1 to " + std::to_string(kMaxGridSide) + " strings (got " +
                      shown(*v) + ")");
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
      r.fail(row_field, "must have as many cells as row 0 (" + std::to_string(rows.front().size()) +
                            "), got " + std::to_string(s.size()));
    for (char c : s) {
      if (c != '0' && c != '.' && c != 'H' && c != 'E' && variable_with_cell(vars, c) < 0) {
        std::string cells = "cells are 0 or . (empty), H (home), E (energy)";
        for (const VariableConfig& var : vars)
          cells += std::string(", ") + var.cell + " (" + var.name + ")";
        if (vars.empty()) cells += " (other letters once declared in agent.variables)";
        r.fail(row_field, std::string("has the character '") + c + "': " + cells);
      }
    }
    rows.push_back(s);
  }
  layout = std::move(rows);
}

// The world fields besides the layout, shared by a world object and a generator entry.
void parse_world_rules(ObjectReader& r, WorldConfig& w) {
  r.choice("topology", w.topology, kTopologyNames);
  r.number("energy_per_cell", w.energy_per_cell, 0, kMaxLevel);
  r.number("maintenance_per_home", w.maintenance_per_home, 0, kMaxLevel);
  r.integer("energy_regrowth_delay", w.energy_regrowth_delay, 0, 1000000);
}

void parse_world(const json& j, WorldConfig& w, const Variables& vars) {
  ObjectReader r(j, "world");
  parse_layout(r, w.layout, vars);
  parse_world_rules(r, w);
  r.finish();
}

bool parse_cell(const json& v, int& row, int& col) {
  const bool pair =
      v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_number_integer();
  if (!pair) return false;
  const auto r = v[0].get<long long>(), c = v[1].get<long long>();
  if (r < 0 || r > kMaxGridSide || c < 0 || c > kMaxGridSide) return false;
  row = int(r);
  col = int(c);
  return true;
}

void check_inside(const std::string& field, int row, int col, const WorldConfig& w,
                  const std::string& world_field) {
  const auto rows = int(w.layout.size()), cols = int(w.layout.front().size());
  if (row < 0 || row >= rows || col < 0 || col >= cols)
    throw InputError(field, "must be inside the " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " world " + world_field + " (got [" +
                                std::to_string(row) + ", " + std::to_string(col) + "])");
}

// generate.variables: {"water": 2, ...}, how many cells of each declared variable a generated
// world has (none when left out).
void parse_generated_variables(ObjectReader& gr, const std::string& field, const Variables& vars,
                               VariableCells& cells) {
  const json* v = gr.member("variables");
  if (!v) return;
  if (!v->is_object())
    gr.fail(field, "must be an object of variable names and counts (got " + shown(*v) + ")");
  for (const auto& [name, count] : v->items()) {
    const std::string at = field + "." + name;
    const auto it = std::find_if(vars.begin(), vars.end(),
                                 // A structured binding can't be captured before C++20
                                 // (clang 14): an init-capture names it.
                                 [&key = name](const VariableConfig& x) { return x.name == key; });
    if (it == vars.end()) gr.fail(at, "is not a variable of agent.variables");
    const int most = kMaxGridSide * kMaxGridSide;
    if (!count.is_number_integer() || count.get<long long>() < 0 || count.get<long long>() > most)
      gr.fail(at, "must be an integer between 0 and " + std::to_string(most) + " (got " +
                      shown(count) + ")");
    cells.emplace_back(it->cell, count.get<int>());
  }
}

// One list of worlds (`worlds` or `test_worlds`): world objects, each with an optional "start",
// and generator entries {"generate": {...}, <world fields but layout>}, expanded in order.
// Generated worlds are marked by `generated` (their start is resolved later).
void parse_world_list(const json& v, const std::string& field, std::vector<WorldConfig>& out,
                      std::vector<bool>& generated, const Variables& vars) {
  if (!v.is_array() || v.empty())
    throw InputError(field, "must be a non-empty array of worlds (got " + shown(v) + ")");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string entry = field + "[" + std::to_string(i) + "]";
    ObjectReader r(v[i], entry);
    WorldConfig w;
    if (const json* g = r.member("generate")) {
      if (r.member("layout")) r.fail(entry + ".layout", "cannot be given with generate");
      if (r.member("start"))
        r.fail(entry + ".start", "cannot be given with generate (use agent.start)");
      ObjectReader gr(*g, entry + ".generate");
      WorldGenerator gen;
      gr.integer("rows", gen.rows, 1, kMaxGridSide);
      gr.integer("cols", gen.cols, 1, kMaxGridSide);
      gr.integer("homes", gen.homes, 1, kMaxGridSide * kMaxGridSide);
      gr.integer("energy", gen.energy, 1, kMaxGridSide * kMaxGridSide);
      gr.integer("count", gen.count, 1, kMaxWorlds);
      VariableCells cells;
      parse_generated_variables(gr, entry + ".generate.variables", vars, cells);
      std::int64_t seed = std::int64_t(gen.seed);
      gr.integer64("seed", seed, 0, std::int64_t(kMaxSeed));
      gen.seed = std::uint64_t(seed);
      gr.finish();
      int placed = gen.homes + gen.energy;
      for (const auto& [letter, n] : cells) placed += n;
      if (placed > gen.rows * gen.cols)
        gr.fail(entry + ".generate.energy",
                "homes + energy" + std::string(cells.empty() ? "" : " + variables") + " (" +
                    std::to_string(placed) + ") must be at most rows x cols (" +
                    std::to_string(gen.rows * gen.cols) + ")");
      int every = 0;
      if (r.member("resample_every")) {
        if (field != "worlds")
          r.fail(entry + ".resample_every", "only training worlds (worlds) are redrawn");
        r.integer("resample_every", every, 1, 1000000);
      }
      parse_world_rules(r, w);
      r.finish();
      if (out.size() + std::size_t(gen.count) > std::size_t(kMaxWorlds))
        gr.fail(entry + ".generate.count",
                "makes more than " + std::to_string(kMaxWorlds) + " worlds in " + field);
      for (int k = 0; k < gen.count; ++k) {
        w.layout = generate_layout(gen, k, cells);
        if (every > 0) w.resample = WorldResample{gen, cells, k, every, std::nullopt};
        out.push_back(w);
        generated.push_back(true);
      }
      continue;
    }
    if (!r.member("layout")) r.fail(entry + ".layout", "is missing (or give generate)");
    parse_layout(r, w.layout, vars);
    parse_world_rules(r, w);
    if (const json* s = r.member("start")) {
      int row = 0, col = 0;
      if (!parse_cell(*s, row, col))
        r.fail(entry + ".start", "must be [row, col], two integers (got " + shown(*s) + ")");
      check_inside(entry + ".start", row, col, w, "");
      w.start = std::pair{row, col};
    }
    r.finish();
    if (out.size() >= std::size_t(kMaxWorlds))
      r.fail(field, "has more than " + std::to_string(kMaxWorlds) + " worlds");
    out.push_back(w);
    generated.push_back(false);
  }
}

// Every world of a list gets its start: its own, else agent.start when given, else the first
// home cell of a generated world, else [0, 0].
void resolve_starts(std::vector<WorldConfig>& worlds, const std::vector<bool>& generated,
                    const std::string& field, const AgentConfig& a, bool start_given) {
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    WorldConfig& w = worlds[i];
    const std::string name = field + "[" + std::to_string(i) + "]";
    if (a.random_start) {
      bool empty = false;
      for (const auto& row : w.layout)
        for (char c : row) empty = empty || c == '0' || c == '.';
      if (!empty)
        throw InputError("agent.start", "\"random\" needs an empty cell in every world, and " +
                                            name + " has none");
    }
    if (w.start) continue;
    if (start_given) {
      check_inside("agent.start", a.start_row, a.start_col, w, name);
      w.start = std::pair{a.start_row, a.start_col};
      continue;
    }
    w.start = std::pair{0, 0};
    if (!generated[i]) continue;
    bool found = false;
    for (std::size_t r = 0; r < w.layout.size() && !found; ++r)
      for (std::size_t c = 0; c < w.layout[r].size() && !found; ++c)
        if (w.layout[r][c] == 'H') {
          w.start = std::pair{int(r), int(c)};
          found = true;
        }
  }
}

// `single` is the one world when no list is given: agent.start must lie inside it.
void parse_agent(const json& j, AgentConfig& a, const WorldConfig* single, bool& start_given) {
  ObjectReader r(j, "agent");
  if (const json* v = r.member("start")) {
    start_given = true;
    if (v->is_string() && v->get<std::string>() == "random") {
      a.random_start = true;
    } else {
      const bool pair = v->is_array() && v->size() == 2 && (*v)[0].is_number_integer() &&
                        (*v)[1].is_number_integer();
      if (!pair)
        r.fail("agent.start",
               "must be [row, col], two integers, or \"random\" (got " + shown(*v) + ")");
      const auto row = (*v)[0].get<long long>(), col = (*v)[1].get<long long>();
      const bool inside = single ? row >= 0 && row < int(single->layout.size()) && col >= 0 &&
                                       col < int(single->layout.front().size())
                                 : row >= 0 && row < kMaxGridSide && col >= 0 && col < kMaxGridSide;
      if (!inside) {
        const auto rows = single ? int(single->layout.size()) : kMaxGridSide;
        const auto cols = single ? int(single->layout.front().size()) : kMaxGridSide;
        r.fail("agent.start", "must be inside the " + std::to_string(rows) + "x" +
                                  std::to_string(cols) + " world (got " + shown(*v) + ")");
      }
      a.start_row = int(row);
      a.start_col = int(col);
    }
  }
  r.number("slip_probability", a.slip_probability, 0, 1);
  r.number("initial_energy", a.initial_energy, 0, kMaxLevel);
  r.number("initial_maintenance", a.initial_maintenance, 0, kMaxLevel);
  r.number("max_energy", a.max_energy, 0, kMaxLevel, true);
  r.number("max_maintenance", a.max_maintenance, 0, kMaxLevel, true);
  r.number("energy_cost", a.energy_cost, 0, kMaxLevel);
  r.number("maintenance_cost", a.maintenance_cost, 0, kMaxLevel);
  r.integer("max_age", a.max_age, 1, 100000);
  r.member("variables");  // read before the worlds (parse_job_config), whose layouts use them
  a.senses = parse_senses(r.member("senses"));
  r.finish();
}

void parse_network(const json& j, NetworkConfig& n) {
  ObjectReader r(j, "network");
  // An integer (one layer), or a list of layer sizes (the first holds the context nodes).
  if (const json* v = r.member("hidden"); v && v->is_array()) {
    if (v->empty() || v->size() > std::size_t(kMaxHiddenLayers))
      r.fail("network.hidden", "must be an integer or a list of 1 to " +
                                   std::to_string(kMaxHiddenLayers) + " layer sizes (got " +
                                   shown(*v) + ")");
    n.further.clear();
    for (std::size_t i = 0; i < v->size(); ++i) {
      const json& e = (*v)[i];
      const bool ok = e.is_number_integer() && e.get<long long>() >= 1 &&
                      e.get<long long>() <= 1000 &&
                      !(e.is_number_unsigned() && e.get<unsigned long long>() > 1000);
      if (!ok)
        r.fail("network.hidden[" + std::to_string(i) + "]",
               "must be an integer between 1 and 1000 (got " + shown(e) + ")");
      if (i == 0)
        n.hidden = e.get<int>();
      else
        n.further.push_back(e.get<int>());
    }
  } else {
    r.integer("hidden", n.hidden, 1, 1000);
  }
  r.integer("context", n.context, 0, 1000);
  if (const json* v = r.member("activation"))
    parse_activation(*v, "network.activation", 1 + int(n.further.size()), n.activation,
                     n.activations);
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
  r.choice("crossover", g.crossover, kCrossoverNames);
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
    r.fail("ga.tournament_size", "must be at most ga.population (" + std::to_string(g.population) +
                                     "), got " + std::to_string(g.tournament_size));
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
  if (const json* v = r.member("tags")) c.tags = parse_tags(*v);
  if (const json* v = r.member("metadata")) c.metadata = parse_metadata(*v);
  std::int64_t seed = std::int64_t(c.seed);
  r.integer64("seed", seed, 0, std::int64_t(kMaxSeed));
  c.seed = std::uint64_t(seed);
  r.integer("runs", c.runs, 1, 100);
  r.choice("stop_when_solved", c.stop_when_solved, kStopWhenSolvedNames);
  // The further variables first: the layouts may use their letters.
  if (const auto agent = j.find("agent"); agent != j.end() && agent->is_object())
    c.agent.variables =
        parse_variables(agent->contains("variables") ? &(*agent)["variables"] : nullptr);
  const Variables& vars = c.agent.variables;
  const json* world = r.member("world");
  if (world) parse_world(*world, c.world, vars);
  std::vector<bool> generated, test_generated;
  if (const json* v = r.member("worlds")) {
    if (world) r.fail("worlds", "cannot be given with world (put that world in the list)");
    parse_world_list(*v, "worlds", c.worlds, generated, vars);
    c.world = c.worlds.front();
  }
  if (const json* v = r.member("test_worlds"))
    parse_world_list(*v, "test_worlds", c.test_worlds, test_generated, vars);
  if (const json* v = r.member("fitness")) {
    ObjectReader f(*v, "fitness");
    f.choice("aggregate", c.aggregate, kAggregateNames);
    f.finish();
  }
  r.integer("episodes", c.episodes, 1, kMaxEpisodes);
  bool start_given = false;
  if (const json* v = r.member("agent"))
    parse_agent(*v, c.agent, c.worlds.empty() ? &c.world : nullptr, start_given);
  c.agent.start_given = start_given;
  if (c.worlds.empty() && c.agent.random_start) {
    std::vector<WorldConfig> one{c.world};
    resolve_starts(one, {false}, "world", c.agent, false);
  }
  resolve_starts(c.worlds, generated, "worlds", c.agent, start_given);
  resolve_starts(c.test_worlds, test_generated, "test_worlds", c.agent, start_given);
  // Redrawn worlds: their first draw, which is no held-out task either (world_resample.hpp).
  if (resamples(c)) {
    const std::set<std::string> held_out = held_out_tasks(c);
    for (WorldConfig& w : c.worlds) {
      if (!w.resample) continue;
      if (start_given && !c.agent.random_start)
        w.resample->start = std::pair{c.agent.start_row, c.agent.start_col};
      w = draw_world(w, *w.resample, 0, 0, held_out);
    }
  }
  if (!c.worlds.empty()) c.world = c.worlds.front();
  if (const json* v = r.member("network")) parse_network(*v, c.network);
  c.network.inputs = kInputs + variable_inputs(c.agent.variables) + sense_inputs(c.agent.senses);
  if (const json* v = r.member("ga")) parse_ga(*v, c.ga);
  c.optimiser = parse_optimiser_config(r.member("optimiser"), genome_length(c.network));
  r.finish();

  // The score (a sum of ages) must fit an int.
  const std::uint64_t lives = std::uint64_t(lives_per_genome(c));
  if (lives * std::uint64_t(c.agent.max_age) > std::uint64_t(INT32_MAX))
    r.fail("episodes", "worlds x episodes x agent.max_age (" + std::to_string(lives) + " x " +
                           std::to_string(c.agent.max_age) + ") must be at most " +
                           std::to_string(INT32_MAX));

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

namespace {

json world_to_json(const WorldConfig& w, bool with_start) {
  json j = {{"layout", w.layout},
            {"topology", to_string(w.topology)},
            {"energy_per_cell", w.energy_per_cell},
            {"maintenance_per_home", w.maintenance_per_home},
            {"energy_regrowth_delay", w.energy_regrowth_delay}};
  if (with_start && w.start) j["start"] = {w.start->first, w.start->second};
  return j;
}

// One layer stays an integer, as in the paper's canonical form; several are a list.
json hidden_to_json(const NetworkConfig& n) {
  if (n.further.empty()) return n.hidden;
  json list = json::array({n.hidden});
  for (int s : n.further) list.push_back(s);
  return list;
}

// A redrawn world's entry: its generator, as it was given (the worlds of one entry follow each
// other, the first of them with index 0).
json resampled_entry(const WorldConfig& w, const Variables& vars) {
  const WorldResample& r = *w.resample;
  json gen = {{"rows", r.generator.rows},   {"cols", r.generator.cols},
              {"homes", r.generator.homes}, {"energy", r.generator.energy},
              {"count", r.generator.count}, {"seed", r.generator.seed}};
  if (!r.variables.empty()) {
    gen["variables"] = json::object();
    for (const auto& [letter, n] : r.variables)
      gen["variables"][vars[std::size_t(variable_with_cell(vars, letter))].name] = n;
  }
  json j = world_to_json(w, false);
  j.erase("layout");
  j["generate"] = std::move(gen);
  j["resample_every"] = r.every;
  return j;
}

json world_list_to_json(const std::vector<WorldConfig>& worlds, bool with_start,
                        const Variables& vars) {
  json list = json::array();
  for (const WorldConfig& w : worlds) {
    if (!w.resample)
      list.push_back(world_to_json(w, with_start));
    else if (w.resample->index == 0)
      list.push_back(resampled_entry(w, vars));
  }
  return list;
}

}  // namespace

json job_config_to_json(const JobConfig& c) {
  // A job that uses none of the settings beyond the paper's keeps exactly its old canonical form.
  const bool extended = !c.worlds.empty() || !c.test_worlds.empty() ||
                        c.aggregate != Aggregate::mean || c.episodes != 1 || is_stochastic(c.agent);
  // With a random start, per-world starts mean nothing and are left out.
  const bool starts = !c.agent.random_start;
  json j = json{
      {"name", c.name},
      {"seed", c.seed},
      {"runs", c.runs},
      {"stop_when_solved", to_string(c.stop_when_solved)},
      {"agent",
       {{"start",
         c.agent.random_start ? json("random") : json{c.agent.start_row, c.agent.start_col}},
        {"initial_energy", c.agent.initial_energy},
        {"initial_maintenance", c.agent.initial_maintenance},
        {"max_energy", c.agent.max_energy},
        {"max_maintenance", c.agent.max_maintenance},
        {"energy_cost", c.agent.energy_cost},
        {"maintenance_cost", c.agent.maintenance_cost},
        {"max_age", c.agent.max_age}}},
      {"network",
       {{"hidden", hidden_to_json(c.network)},
        {"context", c.network.context},
        {"activation", activation_to_json(c.network.activation, c.network.activations)}}},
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
  // With a list of worlds, each world says where it starts; agent.start only when it was given,
  // so that the list's generated and redrawn worlds start where they did.
  if (!c.worlds.empty() && !c.agent.start_given) j["agent"].erase("start");
  if (c.worlds.empty())
    j["world"] = world_to_json(c.world, false);
  else
    j["worlds"] = world_list_to_json(c.worlds, starts, c.agent.variables);
  if (extended) {
    j["agent"]["slip_probability"] = c.agent.slip_probability;
    j["fitness"] = {{"aggregate", to_string(c.aggregate)}};
    j["episodes"] = c.episodes;
  }
  if (!c.test_worlds.empty())
    j["test_worlds"] = world_list_to_json(c.test_worlds, starts, c.agent.variables);
  // Absent for the paper's agent, as above.
  if (!c.agent.variables.empty()) j["agent"]["variables"] = variables_to_json(c.agent.variables);
  if (!c.agent.senses.paper()) j["agent"]["senses"] = senses_to_json(c.agent.senses);
  // Absent for the paper's GA, so that its canonical configuration is what it always was.
  if (json o = optimiser_config_to_json(c.optimiser); !o.is_null()) j["optimiser"] = std::move(o);
  // Absent when empty, as above.
  if (!c.tags.empty()) j["tags"] = c.tags;
  if (!c.metadata.empty()) j["metadata"] = json::parse(c.metadata);
  return j;
}

void parse_activation(const json& v, const std::string& field, int layers, Activation& every,
                      std::vector<Activation>& per_layer) {
  auto one = [](const json& e, const std::string& at) {
    return input::choice(e, at, kActivationNames);
  };
  if (!v.is_array()) {
    every = one(v, field);
    per_layer.clear();
    return;
  }
  const std::size_t want = std::size_t(layers) + 1;
  if (v.size() != want)
    throw InputError(field, "must be one name or a list of " + std::to_string(want) +
                                " names, one per hidden layer (" + std::to_string(layers) +
                                ") and one for the output layer (got " + std::to_string(v.size()) +
                                ")");
  std::vector<Activation> list;
  for (std::size_t i = 0; i < v.size(); ++i)
    list.push_back(one(v[i], field + "[" + std::to_string(i) + "]"));
  every = list.front();
  const bool same = std::all_of(list.begin(), list.end(), [&](Activation a) { return a == every; });
  per_layer = same ? std::vector<Activation>{} : std::move(list);
}

json activation_to_json(Activation every, const std::vector<Activation>& per_layer) {
  if (per_layer.empty()) return to_string(every);
  json list = json::array();
  for (Activation a : per_layer) list.push_back(to_string(a));
  return list;
}

std::vector<WorldConfig> training_worlds(const JobConfig& c) {
  return c.worlds.empty() ? std::vector<WorldConfig>{c.world} : c.worlds;
}

int lives_per_genome(const JobConfig& c) {
  return int(c.worlds.empty() ? 1 : c.worlds.size()) * c.episodes;
}

int fitness_scale(const JobConfig& c) {
  return c.aggregate == Aggregate::mean ? lives_per_genome(c) : 1;
}

int solved_score(const JobConfig& c) { return c.agent.max_age * fitness_scale(c); }

std::uint64_t run_seed(const JobConfig& c, int run) { return c.seed + std::uint64_t(run); }

}  // namespace ala

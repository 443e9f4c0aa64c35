#include "ala/run/genome_file.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"  // to_string(Activation), activation names
#include "ala/input/input_error.hpp"
#include "ala/run/generation_stats.hpp"

namespace ala {
namespace {

using nlohmann::json;

const json& require(const json& j, const char* key, const char* field) {
  auto it = j.find(key);
  if (it == j.end()) throw InputError(field, "is missing");
  return *it;
}

int integer(const json& v, const char* field, long long lo, long long hi) {
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi ||
      (v.is_number_unsigned() && v.get<unsigned long long>() > (unsigned long long)hi))
    throw InputError(field, "must be an integer between " + std::to_string(lo) + " and " +
                                std::to_string(hi) + " (got " + v.dump() + ")");
  return int(v.get<long long>());
}

double number(const json& v, const char* field, double lo, double hi) {
  if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi))
    throw InputError(field, "must be a number between " + json(lo).dump() + " and " +
                                json(hi).dump() + " (got " + v.dump() + ")");
  return v.get<double>();
}

// The names of the genome's blocks in order (SPEC section 4): with one hidden layer the
// paper's six; hidden layers k = 2..n add w_k and b_k after b_hidden.
json layout_of(const NetworkShape& s) {
  json l = {"w_in", "w_ctx", "b_hidden"};
  for (int k = 2; k <= s.layers(); ++k) {
    l.push_back("w_" + std::to_string(k));
    l.push_back("b_" + std::to_string(k));
  }
  for (const char* b : {"w_out", "b_out", "context_init"}) l.push_back(b);
  return l;
}

json hidden_of(const NetworkShape& s) {
  if (s.further.empty()) return s.hidden;
  json list = json::array({s.hidden});
  for (int h : s.further) list.push_back(h);
  return list;
}

std::string sizes_of(const NetworkShape& s) { return hidden_of(s).dump(); }

}  // namespace

NetworkConfig network_config(const NetworkShape& s) {
  return NetworkConfig{s.hidden, s.context, s.activation, s.further, s.activations, s.inputs};
}

json to_json(const GenomeFile& g) {
  json j = {{"format", "ala-genome"},
            {"version", 1},
            {"network",
             {{"inputs", g.network.inputs},
              {"hidden", hidden_of(g.network)},
              {"context", g.network.context},
              {"outputs", g.network.outputs},
              {"activation", activation_to_json(g.network.activation, g.network.activations)}}},
            {"layout", layout_of(g.network)},
            {"genes", g.genes}};
  if (g.fitness) j["fitness"] = age_to_json(*g.fitness);
  if (g.test_mean) j["test_mean"] = *g.test_mean;
  if (g.test_survived) j["test_survived"] = *g.test_survived;
  if (g.job) j["job"] = *g.job;
  if (g.run) j["run"] = *g.run;
  if (g.generation) j["generation"] = *g.generation;
  if (g.origin) {
    json job = job_config_to_json(*g.origin);
    j["agent"] = job["agent"];
    // Only a start other than the default [0, 0]: else each world of a list starts where it
    // says, or on its first home when generated (so that a genome lives in generated worlds as
    // it was trained, whatever world it is given), and a job's canonical form, which always
    // names the start of its one world, writes the same file as the job it came from.
    const AgentConfig& a = g.origin->agent;
    if (!a.start_given || (!a.random_start && a.start_row == 0 && a.start_col == 0))
      j["agent"].erase("start");
    j["worlds"] = job.contains("worlds") ? job["worlds"] : json::array({job["world"]});
    if (job.contains("test_worlds")) j["test_worlds"] = job["test_worlds"];
  }
  return j;
}

GenomeFile genome_file_from_json(const json& j) {
  if (!j.is_object()) throw InputError("genome", "must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    static const char* const known[] = {
        "format", "version",    "network",   "layout",        "genes", "fitness", "job",
        "run",    "generation", "test_mean", "test_survived", "agent", "worlds",  "test_worlds"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw InputError(key, "unknown field of a genome file");
  }
  if (require(j, "format", "format") != "ala-genome")
    throw InputError("format", "must be \"ala-genome\" (got " + j["format"].dump() + ")");
  if (require(j, "version", "version") != 1)
    throw InputError("version", "must be 1 (got " + j["version"].dump() + ")");

  GenomeFile g;
  const json& n = require(j, "network", "network");
  if (!n.is_object()) throw InputError("network", "must be an object");
  for (const auto& [key, value] : n.items()) {
    if (key != "inputs" && key != "hidden" && key != "context" && key != "outputs" &&
        key != "activation")
      throw InputError("network." + key, "unknown field");
  }
  // The paper's five inputs, and more for an agent with further variables (agent.variables).
  g.network.inputs =
      integer(require(n, "inputs", "network.inputs"), "network.inputs", kInputs, kMaxInputs);
  integer(require(n, "outputs", "network.outputs"), "network.outputs", kOutputs, kOutputs);
  // An integer (one hidden layer), or the list of the layers' sizes.
  if (const json& h = require(n, "hidden", "network.hidden"); h.is_array()) {
    if (h.empty() || h.size() > std::size_t(kMaxHiddenLayers))
      throw InputError("network.hidden", "must be an integer or a list of 1 to " +
                                             std::to_string(kMaxHiddenLayers) +
                                             " layer sizes (got " + h.dump() + ")");
    for (std::size_t i = 0; i < h.size(); ++i) {
      const std::string field = "network.hidden[" + std::to_string(i) + "]";
      const int size = integer(h[i], field.c_str(), 1, 1000);
      if (i == 0)
        g.network.hidden = size;
      else
        g.network.further.push_back(size);
    }
  } else {
    g.network.hidden = integer(h, "network.hidden", 1, 1000);
  }
  g.network.context =
      integer(require(n, "context", "network.context"), "network.context", 0, g.network.hidden);
  // One name for every layer, or one per hidden layer and then the output layer.
  parse_activation(require(n, "activation", "network.activation"), "network.activation",
                   g.network.layers(), g.network.activation, g.network.activations);

  if (auto it = j.find("layout"); it != j.end() && *it != layout_of(g.network))
    throw InputError("layout", "must be " + layout_of(g.network).dump() + " for network.hidden " +
                                   sizes_of(g.network) + " (got " + it->dump() + ")");

  const json& genes = require(j, "genes", "genes");
  if (!genes.is_array()) throw InputError("genes", "must be an array of numbers");
  const std::size_t want = g.network.genome_length();
  if (genes.size() != want)
    throw InputError("genes", "has " + std::to_string(genes.size()) + " genes, but a network of " +
                                  sizes_of(g.network) + " hidden, " +
                                  std::to_string(g.network.context) + " context nodes and " +
                                  std::to_string(g.network.inputs) + " inputs needs " +
                                  std::to_string(want));
  g.genes.reserve(want);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (!genes[i].is_number() || !std::isfinite(genes[i].get<double>()))
      throw InputError("genes[" + std::to_string(i) + "]",
                       "must be a finite number (got " + genes[i].dump() + ")");
    g.genes.push_back(genes[i].get<double>());
  }
  if (auto it = j.find("fitness"); it != j.end()) g.fitness = number(*it, "fitness", 0, 100000);
  if (auto it = j.find("test_mean"); it != j.end())
    g.test_mean = number(*it, "test_mean", 0, 100000);
  if (auto it = j.find("test_survived"); it != j.end())
    g.test_survived = number(*it, "test_survived", 0, 1);
  if (auto it = j.find("run"); it != j.end()) g.run = integer(*it, "run", 0, 100000);
  if (auto it = j.find("generation"); it != j.end())
    g.generation = integer(*it, "generation", 0, 1000000000);
  if (j.contains("agent") || j.contains("worlds") || j.contains("test_worlds")) {
    // Checked as a job's configuration is, with the genome's network.
    json job = {
        {"network",
         {{"hidden", hidden_of(g.network)},
          {"context", g.network.context},
          {"activation", activation_to_json(g.network.activation, g.network.activations)}}}};
    for (const char* key : {"agent", "worlds", "test_worlds"})
      if (j.contains(key)) job[key] = j[key];
    g.origin = parse_job_config(job);
    if (g.origin->network.inputs != g.network.inputs)
      throw InputError("network.inputs",
                       "the genome has " + std::to_string(g.network.inputs) +
                           " inputs, but its agent (agent.variables, agent.senses) senses " +
                           std::to_string(g.origin->network.inputs));
  }
  if (auto it = j.find("job"); it != j.end()) {
    if (!it->is_number_integer() || it->get<long long>() < 0)
      throw InputError("job", "must be a non-negative integer (got " + it->dump() + ")");
    g.job = it->get<std::int64_t>();
  }
  return g;
}

}  // namespace ala

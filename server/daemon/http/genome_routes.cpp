// Genomes and their lives: a job's (or a run's) best genome, the life it lives, and any genome
// posted for evaluation.
#include <cstdint>

#include "ala/config/config.hpp"
#include "ala/input/input_error.hpp"
#include "ala/life/life.hpp"
#include "ala/life/life_record.hpp"
#include "ala/life/trial.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/genome_file.hpp"
#include "daemon/http/etag.hpp"
#include "daemon/http/request_parsing.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;

// The most agent-steps one POST /api/v1/evaluate may record (docs/api.md): as many as one life
// of the largest max_age, so that whatever a single life can show can still be evaluated.
constexpr std::uint64_t kMaxEvaluationSteps = 100'000;

HttpResponse best_genome(ApiContext& api, std::int64_t id, std::optional<int> run) {
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  if (run && *run >= int(job->runs.size()))
    raise(ErrorCode::not_found, "job " + std::to_string(id) + " has no run " + std::to_string(*run),
          "run");
  auto best = api.store.best(id, run);
  if (!best) raise_no_generation_yet();
  return json_response(200, genome_view(*best, id));
}

HttpResponse get_run_best(ApiContext& api, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  auto run = parse_integer(params.at(1), 0, 1'000'000);
  if (!run)
    raise(ErrorCode::invalid_id,
          "run: must be a non-negative integer (got " + shown(params.at(1)) + ")", "run");
  return best_genome(api, id, int(*run));
}

HttpResponse get_best_life(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  if (!api.store.job_exists(id)) raise_no_such_job(id);
  auto best = api.store.best(id, std::nullopt);
  if (!best) raise_no_generation_yet();
  const JobConfig& config = *best->config;
  // ?world=W picks one training world (default 0), or with ?test=1 one test world.
  const bool test = int_param(request, "test", 0, 1).value_or(0) == 1;
  if (test && config.test_worlds.empty())
    raise(ErrorCode::invalid_parameter, "test: the job has no test worlds", "test");
  const Environment env(config, test ? config.test_worlds : training_worlds(config));
  int world = 0;
  if (const auto w = request.param("world")) {
    const auto v = parse_integer(*w, 0, std::int64_t(env.worlds.size()) - 1);
    if (!v)
      raise(ErrorCode::invalid_parameter,
            "world: must be an integer from 0 to " + std::to_string(env.worlds.size() - 1) +
                " (got " + shown(*w) + ")",
            "world");
    world = int(*v);
  }
  const std::vector<Trial> trials = draw_trials(env, config.seed, 0, TrialStream::evaluation);
  return json_response(
      200, to_json(live_recorded(env, best->genes, trials[std::size_t(world * env.episodes)])));
}

// An evaluation's answer records every step of every life: lives (worlds x episodes) x max_age
// steps at most, about 80 bytes each in the answer and some 600 while it is built. Past the
// limit it is refused before any world is built, naming the field that multiplies it most.
void refuse_costly_evaluation(const JobConfig& config, bool worlds_in_body) {
  const std::uint64_t worlds = training_worlds(config).size();
  const std::uint64_t lives = worlds * std::uint64_t(config.episodes);
  const std::uint64_t steps = lives * std::uint64_t(config.agent.max_age);
  if (steps <= kMaxEvaluationSteps) return;
  std::string field = "config.agent.max_age";
  if (worlds > 1)
    field = worlds_in_body ? "worlds" : "config.worlds";
  else if (config.episodes > 1)
    field = "config.episodes";
  raise(ErrorCode::invalid_config,
        field + ": the evaluation would record up to " + std::to_string(steps) + " agent-steps (" +
            std::to_string(worlds) + " worlds x " + std::to_string(config.episodes) +
            " episodes x max_age " + std::to_string(config.agent.max_age) + "); the limit is " +
            std::to_string(kMaxEvaluationSteps) + ": fewer worlds or episodes, or a lower max_age",
        field);
}

HttpResponse post_evaluate(ApiContext& api, const HttpRequest& request) {
  const json body = parse_body(request, api.options.max_json_depth);
  for (const auto& [key, value] : body.items())
    if (key != "genome" && key != "config" && key != "worlds")
      raise(ErrorCode::invalid_json, key + ": unknown field (expected genome, config, worlds)",
            key);
  if (!body.contains("genome")) raise(ErrorCode::invalid_genome, "genome: is required", "genome");
  const GenomeFile genome = parse_with(ErrorCode::invalid_genome, "genome", [&] {
    if (!body["genome"].is_object()) throw InputError("", "must be an object");
    return genome_file_from_json(body["genome"]);
  });
  json config_json = json::object();
  // Without a configuration, the genome lives where it was found, when its file says.
  if (!body.contains("config") && genome.origin) {
    const json found = to_json(genome);
    for (const char* key : {"agent", "worlds", "test_worlds"})
      if (found.contains(key)) config_json[key] = found[key];
  }
  if (body.contains("config")) {
    if (!body["config"].is_object())
      raise(ErrorCode::invalid_config, "config: must be an object", "config");
    config_json = body["config"];
  }
  // "worlds": a world list (worlds and generators) to live in instead of the config's worlds.
  if (body.contains("worlds")) {
    config_json.erase("world");
    config_json.erase("test_worlds");
    config_json["worlds"] = body["worlds"];
  }
  // Without a network in the configuration, the genome's own network is the one that lives.
  const bool own_network = !config_json.contains("network");
  JobConfig config = parse_with(ErrorCode::invalid_config, "config",
                                [&] { return parse_job_config(config_json); });
  if (genome.origin && !(config.agent.senses == genome.origin->agent.senses))
    raise(ErrorCode::invalid_genome,
          "genome.agent.senses: the genome was found by an agent that senses " +
              senses_to_json(genome.origin->agent.senses).dump() +
              ", but the configuration's agent senses " +
              senses_to_json(config.agent.senses).dump(),
          "genome.agent.senses");
  // The inputs follow from agent.variables; a genome made for other variables cannot live here.
  if (genome.network.inputs != config.network.inputs)
    raise(ErrorCode::invalid_genome,
          "genome.network.inputs: the genome has " + std::to_string(genome.network.inputs) +
              " inputs, but the configuration's agent senses " +
              std::to_string(config.network.inputs) +
              " (5 and those of agent.variables and agent.senses)",
          "genome.network.inputs");
  if (own_network) {
    config.network = network_config(genome.network);
  } else if (!(NetworkShape::from(config.network) == genome.network)) {
    raise(ErrorCode::invalid_genome,
          "genome.network: does not match config.network (hidden layer sizes, context and "
          "activation must agree)",
          "genome.network");
  }
  refuse_costly_evaluation(config, body.contains("worlds"));
  const Environment env(config);
  const std::vector<Trial> trials = draw_trials(env, config.seed, 0, TrialStream::evaluation);
  return json_response(200, evaluation_to_json(env, genome.genes, trials));
}

}  // namespace

void add_genome_routes(Router& router, ApiContext& api) {
  // Genome files carry an ETag: a client that keeps one asks again with If-None-Match.
  router.add("GET", "/api/v1/jobs/{id}/best", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) {
               return with_etag(r, best_genome(api, job_id_param(p), std::nullopt));
             });
  router.add(
      "GET", "/api/v1/jobs/{id}/best/life", Access::token,
      [&api](const HttpRequest& r, const RouteParams& p) { return get_best_life(api, r, p); });
  router.add("GET", "/api/v1/jobs/{id}/runs/{run}/best", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) {
               return with_etag(r, get_run_best(api, p));
             });
  router.add("POST", "/api/v1/evaluate", Access::token,
             [&api](const HttpRequest& r, const RouteParams&) { return post_evaluate(api, r); });
}

}  // namespace ala::daemon

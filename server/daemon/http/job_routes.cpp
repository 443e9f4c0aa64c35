// Jobs: the default configuration, submitting, listing, reading, cancelling, extending and
// deleting jobs.
#include <algorithm>
#include <cstdint>
#include <memory>

#include <spdlog/spdlog.h>

#include "ala/config/config.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/run.hpp"
#include "daemon/http/request_parsing.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;

constexpr int kDefaultJobsLimit = 20;
constexpr int kMaxJobsLimit = 100;

HttpResponse get_defaults(const HttpRequest&, const RouteParams&) {
  return json_response(200, job_config_to_json(parse_job_config(json::object())));
}

// A write while the database cannot be written is refused before it is tried.
void require_writable(const ApiContext& api) {
  if (!api.options.health) return;
  if (auto problem = api.options.health->problem())
    raise(ErrorCode::storage_unavailable, *problem + "; try again later");
}

// Admission: a run whose checkpoint the store cannot hold would grow to that size and fail
// only when it first checkpoints. (A few kilobytes are left for the rest of the row.)
void require_storable_checkpoint(ApiContext& api, const JobConfig& config) {
  const std::uint64_t checkpoint = Run::checkpoint_size(config);
  const std::int64_t limit = api.store.max_value_bytes() - 4096;
  if (std::int64_t(std::min<std::uint64_t>(checkpoint, INT64_MAX)) <= limit) return;
  raise(ErrorCode::invalid_config,
        "ga.population: a run's checkpoint (" + std::to_string(config.ga.population) +
            " genomes of " + std::to_string(genome_length(config.network)) + " genes) would take " +
            std::to_string(checkpoint >> 20) + " MiB, more than the " +
            std::to_string(limit >> 20) +
            " MiB the database stores in one value; lower ga.population, network.hidden or "
            "network.context",
        "ga.population");
}

HttpResponse post_job(ApiContext& api, const HttpRequest& request) {
  const std::optional<std::string> key = idempotency_key(request);
  const json body = parse_body(request, api.options.max_json_depth);
  // The one parse and validation of this configuration: the store keeps the result.
  const auto config = std::make_shared<const JobConfig>(
      parse_with(ErrorCode::invalid_config, "", [&] { return parse_job_config(body); }));
  require_storable_checkpoint(api, *config);
  require_writable(api);
  SubmitResult result;
  try {
    result = api.store.submit(config, key);
  } catch (const IdempotencyConflict& e) {
    raise(ErrorCode::idempotency_conflict, e.what(), "Idempotency-Key");
  }
  if (result.created) {
    spdlog::info("job {}: queued ({} runs, population {}, {} generations, optimiser {})",
                 result.job.id, config->runs, population_size(*config), config->ga.max_generations,
                 describe_optimiser(*config));
    api.hub.publish();
    api.scheduler.wake();
  }
  HttpResponse r;
  if (!result.created && result.original_response) {
    // A replay is answered as the first request was: 201 and the body it got then.
    r.status = 201;
    r.body = *result.original_response;
  } else {
    // (A key kept before responses were, schema version 2, answers the job as it is now.)
    r = json_response(result.created ? 201 : 200, to_json(result.job));
    if (result.created && key) api.store.keep_response(*key, r.body);
  }
  r.headers.emplace_back("Location", "/api/v1/jobs/" + std::to_string(result.job.id));
  if (!result.created) r.headers.emplace_back("Idempotent-Replayed", "true");
  return r;
}

HttpResponse list_jobs(ApiContext& api, const HttpRequest& request) {
  require_known_params(request, {"status", "limit", "before", "tag", "name", "study", "view"});
  JobFilter filter;
  std::optional<Status>& status = filter.status;
  if (auto s = request.param("status")) {
    status = status_from_string(*s);
    if (!status)
      raise(ErrorCode::invalid_parameter,
            "status: must be one of queued, running, completed, cancelled, failed (got " +
                shown(*s) + ")",
            "status");
  }
  if (auto t = request.param("tag")) filter.tag = std::string(*t);
  if (auto n = request.param("name")) filter.name = std::string(*n);
  filter.study = int_param(request, "study", 1, kMaxId);
  bool summary = false;
  if (auto v = request.param("view")) {
    if (*v != "summary" && *v != "full")
      raise(ErrorCode::invalid_parameter, "view: must be summary or full (got " + shown(*v) + ")",
            "view");
    summary = *v == "summary";
  }
  const int limit = int(int_param(request, "limit", 1, kMaxJobsLimit).value_or(kDefaultJobsLimit));
  const auto before = int_param(request, "before", 1, kMaxId);
  // One more than the page: next_before is set only when there is a next page.
  return json_response(200,
                       job_list_view(api.store.jobs(filter, limit + 1, before), limit, summary));
}

HttpResponse get_job(ApiContext& api, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  return json_response(200, to_json(*job));
}

HttpResponse post_cancel(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  require_json_if_body(request);
  require_writable(api);
  switch (api.store.cancel(id)) {
    case CancelResult::not_found:
      raise_no_such_job(id);
    case CancelResult::finished:
      raise(ErrorCode::job_finished, "job " + std::to_string(id) + " has already finished");
    case CancelResult::cancelled:
      spdlog::info("job {}: cancel requested", id);
      api.hub.publish();
      break;
    case CancelResult::already_cancelled:
      break;
  }
  api.scheduler.cancel(id, api.options.cancel_wait);
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  return json_response(200, to_json(*job));
}

// The job's configuration with a higher ga.max_generations, from the body
// {"max_generations": N}: the one field an extension changes.
JobConfigPtr extended_config(const JobConfig& before, const json& body) {
  if (!body.is_object()) raise(ErrorCode::invalid_json, "the body must be a JSON object");
  for (const auto& [key, value] : body.items())
    if (key != "max_generations")
      raise(ErrorCode::invalid_parameter,
            key + ": unknown member (an extension takes only max_generations)", key);
  const auto it = body.find("max_generations");
  if (it == body.end() || !it->is_number_integer())
    raise(ErrorCode::invalid_parameter, "max_generations: must be an integer", "max_generations");
  const std::int64_t n = it->get<std::int64_t>();
  if (n <= before.ga.max_generations || n > 1000000)
    raise(ErrorCode::invalid_parameter,
          "max_generations: must be above the job's " + std::to_string(before.ga.max_generations) +
              " and at most 1000000 (got " + std::to_string(n) + ")",
          "max_generations");
  json j = job_config_to_json(before);
  j["ga"]["max_generations"] = n;
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

HttpResponse post_extend(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  const json body = parse_body(request, api.options.max_json_depth);
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  const JobConfigPtr config = extended_config(*job->config, body);
  require_writable(api);
  const std::string name = "job " + std::to_string(id);
  switch (api.store.extend(id, config)) {
    case ExtendResult::not_found:
      raise_no_such_job(id);
    case ExtendResult::not_finished:
      raise(ErrorCode::job_running, name + " has not finished; extend it once it has");
    case ExtendResult::failed:
      raise(ErrorCode::job_finished, name + " failed; a failed job is not extended");
    case ExtendResult::solved:
      raise(ErrorCode::job_finished,
            name +
                " has no run that stopped at its limit (each was solved, or its job "
                "stopped when one was): extending it would change nothing");
    case ExtendResult::extended:
      break;
  }
  spdlog::info("job {}: extended to {} generations", id, config->ga.max_generations);
  api.hub.publish();
  api.scheduler.wake();
  job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  return json_response(200, to_json(*job));
}

HttpResponse delete_job(ApiContext& api, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  require_writable(api);
  switch (api.store.remove(id)) {
    case DeleteResult::not_found:
      raise_no_such_job(id);
    case DeleteResult::running:
      raise(ErrorCode::job_running, "job " + std::to_string(id) + " is running; cancel it first");
    case DeleteResult::deleted:
      break;
  }
  spdlog::info("job {}: deleted", id);
  api.hub.publish();  // streams of the job notice it is gone
  HttpResponse r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

}  // namespace

void add_job_routes(Router& router, ApiContext& api) {
  router.add("GET", "/api/v1/defaults", Access::token, get_defaults);
  router.add("GET", "/api/v1/jobs", Access::token,
             [&api](const HttpRequest& r, const RouteParams&) { return list_jobs(api, r); });
  router.add("POST", "/api/v1/jobs", Access::token,
             [&api](const HttpRequest& r, const RouteParams&) { return post_job(api, r); });
  router.add("GET", "/api/v1/jobs/{id}", Access::token,
             [&api](const HttpRequest&, const RouteParams& p) { return get_job(api, p); });
  router.add("DELETE", "/api/v1/jobs/{id}", Access::token,
             [&api](const HttpRequest&, const RouteParams& p) { return delete_job(api, p); });
  router.add("POST", "/api/v1/jobs/{id}/cancel", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) { return post_cancel(api, r, p); });
  router.add("POST", "/api/v1/jobs/{id}/extend", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) { return post_extend(api, r, p); });
}

}  // namespace ala::daemon

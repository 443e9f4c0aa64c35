// Studies: submitting (the whole study checked first, then the study and all its jobs stored in
// one transaction), listing, reading with the live result (JSON or CSV), cancelling, deleting.
#include <memory>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>

#include "daemon/http/request_parsing.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/study_views.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;

constexpr int kDefaultStudiesLimit = 20;
constexpr int kMaxStudiesLimit = 100;

[[noreturn]] void raise_no_such_study(std::int64_t id) {
  raise(ErrorCode::not_found, "study " + std::to_string(id) + " does not exist");
}

std::int64_t study_id_param(const RouteParams& params) {
  const auto id = parse_integer(params.at(0), 1, kMaxId);
  if (!id)
    raise(ErrorCode::invalid_id,
          "study id: must be a positive integer (got " + shown(params.at(0)) + ")", "id");
  return *id;
}

// json_response() of views.hpp, for the ordered views of studies.
HttpResponse ordered_response(int status, const nlohmann::ordered_json& body) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  return r;
}

// A CSV table of study `id` for download, named study-ID-TABLE.csv.
HttpResponse csv_response(std::int64_t id, const std::string& table, std::string body) {
  HttpResponse r;
  r.content_type = "text/csv; charset=utf-8";
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"study-" +
                                                    std::to_string(id) + "-" + table + ".csv\"");
  r.body = std::move(body);
  return r;
}

// ?compare=A,B: two different arm labels of the study.
std::optional<std::pair<int, int>> compare_param(const HttpRequest& request,
                                                 const study::Study& s) {
  const auto text = request.param("compare");
  if (!text) return std::nullopt;
  const auto comma = text->find(',');
  if (comma != std::string::npos) {
    const int a = s.find_arm(text->substr(0, comma));
    const int b = s.find_arm(text->substr(comma + 1));
    if (a >= 0 && b >= 0 && a != b) return std::pair{a, b};
  }
  raise(ErrorCode::invalid_parameter,
        "compare: must be two different arms A,B of the study (got " + shown(*text) + ")",
        "compare");
}

struct LiveStudy {
  StudySummary summary;
  std::vector<study::RunOutcome> outcomes;
  study::StudyResult result;
};

LiveStudy load(ApiContext& api, const HttpRequest& request, std::int64_t id) {
  auto summary = api.store.study(id);
  if (!summary) raise_no_such_study(id);
  auto outcomes = api.store.study_outcomes(id);
  if (!outcomes) raise_no_such_study(id);  // deleted in between
  const auto pair = compare_param(request, *summary->study);
  study::StudyResult result = study::study_result(*summary->study, *outcomes, pair);
  return {std::move(*summary), std::move(*outcomes), std::move(result)};
}

HttpResponse post_study(ApiContext& api, const HttpRequest& request) {
  const std::optional<std::string> key = idempotency_key(request);
  parse_body(request, api.options.max_json_depth);  // content type, depth, an object
  // Again as ordered_json: the order of the variants fixes their seeds.
  const auto body = nlohmann::ordered_json::parse(request.body);
  // The one parse and validation: every arm's job through parse_job_config, the limits on jobs
  // and runs. Nothing is stored unless all of it passes.
  const auto parsed = std::make_shared<const study::Study>(parse_with(
      ErrorCode::invalid_study, "", [&] { return study::parse_study(body, api.options.studies); }));
  StudySubmitResult result;
  try {
    result = api.store.submit_study(parsed, key);
  } catch (const IdempotencyConflict& e) {
    raise(ErrorCode::idempotency_conflict, e.what(), "Idempotency-Key");
  }
  if (result.created) {
    spdlog::info("study {}: queued ({} jobs, {} runs)", result.study.id, parsed->jobs.size(),
                 parsed->total_runs());
    api.hub.publish();
    api.scheduler.wake();
  }
  const auto outcomes =
      api.store.study_outcomes(result.study.id).value_or(std::vector<study::RunOutcome>{});
  // A replay is 201 too, as a job's is (with the study as it is now: no answer is kept).
  HttpResponse r =
      ordered_response(201, study_view(result.study, study::study_result(*parsed, outcomes)));
  r.headers.emplace_back("Location", "/api/v1/studies/" + std::to_string(result.study.id));
  if (!result.created) r.headers.emplace_back("Idempotent-Replayed", "true");
  return r;
}

HttpResponse list_studies(ApiContext& api, const HttpRequest& request) {
  require_known_params(request, {"limit", "before", "tag", "name"});
  StudyFilter filter;
  if (auto t = request.param("tag")) filter.tag = std::string(*t);
  if (auto n = request.param("name")) filter.name = std::string(*n);
  const int limit =
      int(int_param(request, "limit", 1, kMaxStudiesLimit).value_or(kDefaultStudiesLimit));
  const auto before = int_param(request, "before", 1, kMaxId);
  return ordered_response(200, study_list_view(api.store.studies(filter, limit, before), limit));
}

HttpResponse get_study(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = study_id_param(params);
  const LiveStudy s = load(api, request, id);
  const auto format = request.param("format");
  if (format && *format == "csv")
    return csv_response(id, "result", study::arms_csv(*s.summary.study, s.result));
  if (format && *format != "json")
    raise(ErrorCode::invalid_parameter, "format: must be json or csv (got " + shown(*format) + ")",
          "format");
  return ordered_response(200, study_view(s.summary, s.result));
}

// /result.csv, /comparisons.csv, /runs.csv
HttpResponse get_csv(ApiContext& api, const HttpRequest& request, const RouteParams& params,
                     const std::string& which) {
  const std::int64_t id = study_id_param(params);
  const LiveStudy s = load(api, request, id);
  if (which == "comparisons") return csv_response(id, which, study::comparisons_csv(s.result));
  if (which == "runs")
    return csv_response(id, which, study::runs_csv(*s.summary.study, s.outcomes));
  return csv_response(id, which, study::arms_csv(*s.summary.study, s.result));
}

HttpResponse post_cancel(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = study_id_param(params);
  const auto before = api.store.study(id);
  if (!before) raise_no_such_study(id);
  switch (api.store.cancel_study(id)) {
    case CancelResult::not_found:
      raise_no_such_study(id);
    case CancelResult::finished:
      raise(ErrorCode::job_finished, "study " + std::to_string(id) + " has already finished");
    case CancelResult::cancelled:
      spdlog::info("study {}: cancel requested", id);
      api.hub.publish();
      break;
    case CancelResult::already_cancelled:
      break;
  }
  // Running runs are the scheduler's to stop.
  for (const StudyJobState& j : before->jobs)
    if (!is_terminal(j.status)) api.scheduler.cancel(j.job_id, api.options.cancel_wait);
  const LiveStudy after = load(api, request, id);
  return ordered_response(200, study_view(after.summary, after.result));
}

HttpResponse delete_study(ApiContext& api, const RouteParams& params) {
  const std::int64_t id = study_id_param(params);
  switch (api.store.delete_study(id)) {
    case DeleteResult::not_found:
      raise_no_such_study(id);
    case DeleteResult::running:
      raise(ErrorCode::job_running,
            "a job of study " + std::to_string(id) + " is running; cancel the study first");
    case DeleteResult::deleted:
      break;
  }
  spdlog::info("study {}: deleted with its jobs", id);
  api.hub.publish();  // streams of its jobs notice they are gone
  HttpResponse r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

}  // namespace

void add_study_routes(Router& router, ApiContext& api) {
  router.add("GET", "/api/v1/studies", Access::token,
             [&api](const HttpRequest& r, const RouteParams&) { return list_studies(api, r); });
  router.add("POST", "/api/v1/studies", Access::token,
             [&api](const HttpRequest& r, const RouteParams&) { return post_study(api, r); });
  router.add("GET", "/api/v1/studies/{id}", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) { return get_study(api, r, p); });
  router.add("DELETE", "/api/v1/studies/{id}", Access::token,
             [&api](const HttpRequest&, const RouteParams& p) { return delete_study(api, p); });
  router.add("POST", "/api/v1/studies/{id}/cancel", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) { return post_cancel(api, r, p); });
  for (const char* which : {"result", "comparisons", "runs"}) {
    router.add("GET", std::string("/api/v1/studies/{id}/") + which + ".csv", Access::token,
               [&api, which](const HttpRequest& r, const RouteParams& p) {
                 return get_csv(api, r, p, which);
               });
  }
}

}  // namespace ala::daemon

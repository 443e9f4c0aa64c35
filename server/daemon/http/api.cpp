#include "daemon/http/api.hpp"

#include <spdlog/spdlog.h>

#include "daemon/http/api_error.hpp"
#include "daemon/http/request_parsing.hpp"

namespace ala::daemon {

Api::Api(JobStore& store, Scheduler& scheduler, EventHub& hub, Metrics& metrics,
         const StaticFiles& web, ApiOptions options)
    : options_(std::move(options)), web_(web), metrics_(metrics),
      context_{store, scheduler, hub, metrics, options_, readiness_,
               std::make_shared<std::atomic<int>>(0)} {
  // Registration order is the order of the methods in a 405's Allow header.
  add_job_routes(router_, context_);
  add_stats_routes(router_, context_);
  add_genome_routes(router_, context_);
  add_health_routes(router_, context_);
  add_meta_routes(router_, context_);
}

HttpResponse Api::handle(const HttpRequest& request) {
  HttpResponse response;
  try {
    response = dispatch(request);
  } catch (const ApiError& e) {
    response = error_response(e);
  } catch (const std::exception& e) {
    spdlog::error("{} {}: {}", request.method, request.path, e.what());
    response = error_response({ErrorCode::internal, "internal error"});
  }
  if (response.route.empty()) response.route = "unmatched";
  metrics_.count_request(request.method, response.route, response.status);
  if (response.status >= 500)
    spdlog::error("{} {} -> {}", request.method, request.path, response.status);
  else if (response.status >= 400)
    spdlog::info("{} {} -> {} {}", request.method, request.path, response.status,
                 response.body.substr(0, 200));
  return response;
}

// Two policies share the one route table. Under /api/ the token is checked first (a client
// without it learns nothing, not even which routes exist), then the method. Outside it (health
// and metrics) the method comes first, so that a probe gets its 405 whatever it sends.
// An ApiError from a handler is answered here so that the response keeps its route's name.
HttpResponse Api::dispatch(const HttpRequest& request) {
  if (request.body.size() > options_.max_body)
    raise(ErrorCode::body_too_large, "the request body is larger than " +
                                         std::to_string(options_.max_body) + " bytes");
  const std::string& path = request.path;
  const Router::Match m = router_.match(request);
  const bool api = path == "/api" || path.starts_with("/api/");
  HttpResponse r;
  if (api) {
    const bool query_token = m.route && m.route->access == Access::token_or_query;
    if (!authorised(request, query_token ? Access::token_or_query : Access::token)) {
      r = error_response({ErrorCode::unauthorized, "a valid bearer token is required"});
      if (m.route) r.route = m.route->pattern;
      return r;
    }
    if (!m.route && m.path_known()) {
      r = error_response(
          {ErrorCode::method_not_allowed, request.method + " is not allowed on this route"});
      r.headers.emplace_back("Allow", m.allowed);
      return r;
    }
    if (!m.route) raise(ErrorCode::not_found, "no such route: " + shown(path));
  } else if (m.path_known()) {
    if (!m.route) {
      // Every route outside /api is GET (and so HEAD) only.
      r = error_response({ErrorCode::method_not_allowed, request.method + " is not allowed here"});
      r.headers.emplace_back("Allow", "GET, HEAD");
      r.route = m.same_path->pattern;
      return r;
    }
    if (!authorised(request, m.route->access)) {
      r = error_response({ErrorCode::unauthorized, "a valid bearer token is required"});
      r.route = m.route->pattern;
      return r;
    }
  } else {
    if (request.method == "GET" || request.method == "HEAD")
      if (auto file = web_.serve(path)) return *file;
    raise(ErrorCode::not_found, "no such page: " + shown(path));
  }
  try {
    r = m.route->handler(request, m.params);
  } catch (const ApiError& e) {
    r = error_response(e);
  }
  r.route = m.route->pattern;
  return r;
}

bool Api::authorised(const HttpRequest& request, Access access) const {
  if (access == Access::open || !options_.token) return true;
  if (auto header = request.header("Authorization")) {
    constexpr std::string_view kBearer = "Bearer ";
    if (header->size() > kBearer.size() &&
        iequals(std::string_view(*header).substr(0, kBearer.size()), kBearer))
      return secure_equals(std::string_view(*header).substr(kBearer.size()), *options_.token);
    return false;
  }
  if (access == Access::token_or_query)
    if (auto token = request.param("token")) return secure_equals(*token, *options_.token);
  return false;
}

}  // namespace ala::daemon

#include "daemon/http/api.hpp"

#include <chrono>
#include <cstdio>
#include <random>
#include <set>

#include <spdlog/spdlog.h>

#include "daemon/http/api_error.hpp"
#include "daemon/http/request_parsing.hpp"

namespace ala::daemon {
namespace {

// 401, named after the route when one matched (so that metrics count it there). Its field is
// the credential that was missing or wrong: the Authorization header, or the `token` query
// parameter when only that was sent to a route that takes it.
HttpResponse unauthorized(const HttpRequest& request, const Route* route) {
  const bool query_token = route && route->access == Access::token_or_query &&
                           !request.header("Authorization") && request.param("token");
  HttpResponse r = error_response({ErrorCode::unauthorized, "a valid bearer token is required",
                                   query_token ? "token" : "Authorization"});
  if (route) r.route = route->pattern;
  return r;
}

}  // namespace

Api::Api(JobStore& store, Scheduler& scheduler, EventHub& hub, Metrics& metrics,
         const StaticFiles& web, ApiOptions options)
    : options_(std::move(options)),
      web_(web),
      metrics_(metrics),
      context_{store,
               scheduler,
               hub,
               metrics,
               options_,
               readiness_,
               std::make_shared<std::atomic<int>>(0)},
      id_base_(std::random_device{}()) {
  // Registration order is the order of the methods in a 405's Allow header.
  add_job_routes(router_, context_);
  add_stats_routes(router_, context_);
  add_genome_routes(router_, context_);
  add_ceiling_routes(router_, context_);
  add_study_routes(router_, context_);
  add_health_routes(router_, context_);
  add_meta_routes(router_, context_);
}

namespace {

// Client errors are the client's business (debug); the 503s of a daemon starting or stopping are
// expected (info); anything else at 5xx is ours (error).
void log_outcome(const HttpRequest& request, const HttpResponse& response) {
  if (response.status >= 500 && response.status != 503 && response.status != 501)
    spdlog::error("{} {} -> {}", request.method, request.path, response.status);
  else if (response.status == 503)
    spdlog::info("{} {} -> {}", request.method, request.path, response.status);
  else if (response.status >= 400)
    spdlog::debug("{} {} -> {} {}", request.method, request.path, response.status,
                  response.body.substr(0, 200));
}

// A client's own X-Request-Id is kept when it is short and printable.
bool usable_request_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char ch : id)
    if (ch <= ' ' || ch > '~') return false;
  return true;
}

}  // namespace

std::string Api::request_id(const HttpRequest& request) {
  if (auto given = request.header("X-Request-Id"); given && usable_request_id(*given))
    return *given;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(id_base_ * 0x9E3779B97F4A7C15ull +
                                                next_request_.fetch_add(1)));
  return buf;
}

HttpResponse Api::refuse(const std::string& method, const std::string& target, int status) {
  // cpp-httplib answers 400 to a request line whose method it does not know; that is 501.
  static const std::set<std::string> kKnown = {"GET",     "HEAD",    "POST",  "PUT",   "DELETE",
                                               "CONNECT", "OPTIONS", "TRACE", "PATCH", "PRI"};
  // Only a request line that is otherwise well formed (method, target, version) is a 501.
  bool unknown_method =
      status == 400 && !method.empty() && target.starts_with('/') && !kKnown.contains(method);
  for (char ch : method)
    if (ch < 'A' || ch > 'Z') unknown_method = false;
  const ErrorCode code =
      unknown_method ? ErrorCode::not_implemented : error_code_for_status(status);
  std::string message, field;
  switch (code) {
    case ErrorCode::body_too_large:
      message = "the request body is larger than the limit";
      field = "Content-Length";
      break;
    case ErrorCode::length_required:
      message = "send the body with a Content-Length, not chunked";
      field = "Transfer-Encoding";
      break;
    case ErrorCode::not_implemented:
      message = method + " is not a method this daemon knows";
      break;
    default:
      message = "the request could not be served (" + std::to_string(status) + ")";
  }
  HttpResponse r = error_response({code, message, field});
  r.route = "(transport)";
  metrics_.count_refusal(to_string(code));
  metrics_.count_request(unknown_method   ? "(other)"
                         : method.empty() ? "(none)"
                                          : method,
                         r.route, r.status, 0.0);
  // The path only: the query may hold the token (?token=...), which never reaches the log.
  const std::string path = target.substr(0, target.find('?')).substr(0, 200);
  spdlog::debug("{} {} -> {} (transport)", method, path, r.status);
  return r;
}

HttpResponse Api::handle(const HttpRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  const std::string id = request_id(request);
  HttpResponse response;
  try {
    response = dispatch(request);
  } catch (const ApiError& e) {
    response = error_response(e);
  } catch (const StorageUnavailable& e) {
    // Logged once where it was noticed (StorageHealth), not once per request.
    response = error_response({ErrorCode::storage_unavailable, e.what()});
  } catch (const StoreUnavailable& e) {
    // The database server went away (logged once by the store); retry after it.
    response = error_response({ErrorCode::storage_unavailable, e.what()});
  } catch (const std::exception& e) {
    spdlog::error("{} {}: {}", request.method, request.path, e.what());
    response = error_response({ErrorCode::internal, "internal error"});
  }
  if (response.route.empty()) response.route = "unmatched";
  response.headers.emplace_back("X-Request-Id", id);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  metrics_.count_request(request.method, response.route, response.status, seconds);
  log_outcome(request, response);
  // The access log: one line per request, at debug.
  spdlog::debug("access method={} route={} status={} bytes={} latency_ms={:.3f} request_id={}",
                request.method, response.route, response.status,
                response.stream ? std::string("stream") : std::to_string(response.body.size()),
                seconds * 1000.0, id);
  return response;
}

// Two policies share the one route table. Under /api/ the token is checked first (a client
// without it learns nothing, not even which routes exist), then the method. Outside it (health
// and metrics) the method comes first, so that a probe gets its 405 whatever it sends.
// An ApiError from a handler is answered here so that the response keeps its route's name.
HttpResponse Api::dispatch(const HttpRequest& request) {
  if (request.body.size() > options_.max_body)
    raise(ErrorCode::body_too_large,
          "the request body is larger than " + std::to_string(options_.max_body) + " bytes",
          "Content-Length");
  const std::string& path = request.path;
  const Router::Match m = router_.match(request);
  const bool api = path == "/api" || path.starts_with("/api/");
  HttpResponse r;
  if (api) {
    const bool query_token = m.route && m.route->access == Access::token_or_query;
    if (!authorised(request, query_token ? Access::token_or_query : Access::token))
      return unauthorized(request, m.route);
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
    if (!authorised(request, m.route->access)) return unauthorized(request, m.route);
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

#include "daemon/http/api_error.hpp"

#include <nlohmann/json.hpp>

namespace ala::daemon {
namespace {
// Problem types are identifiers, not pages: .invalid (RFC 2606) never resolves.
constexpr const char* kProblemTypeBase = "https://ala.invalid/problems/";
}  // namespace

const char* to_string(ErrorCode c) {
  switch (c) {
    case ErrorCode::bad_request:
      return "bad_request";
    case ErrorCode::invalid_json:
      return "invalid_json";
    case ErrorCode::invalid_config:
      return "invalid_config";
    case ErrorCode::invalid_genome:
      return "invalid_genome";
    case ErrorCode::invalid_study:
      return "invalid_study";
    case ErrorCode::invalid_parameter:
      return "invalid_parameter";
    case ErrorCode::invalid_id:
      return "invalid_id";
    case ErrorCode::unauthorized:
      return "unauthorized";
    case ErrorCode::not_found:
      return "not_found";
    case ErrorCode::not_available:
      return "not_available";
    case ErrorCode::method_not_allowed:
      return "method_not_allowed";
    case ErrorCode::request_timeout:
      return "request_timeout";
    case ErrorCode::job_running:
      return "job_running";
    case ErrorCode::job_finished:
      return "job_finished";
    case ErrorCode::idempotency_conflict:
      return "idempotency_conflict";
    case ErrorCode::length_required:
      return "length_required";
    case ErrorCode::body_too_large:
      return "body_too_large";
    case ErrorCode::uri_too_long:
      return "uri_too_long";
    case ErrorCode::unsupported_media_type:
      return "unsupported_media_type";
    case ErrorCode::headers_too_large:
      return "headers_too_large";
    case ErrorCode::not_implemented:
      return "not_implemented";
    case ErrorCode::too_many_streams:
      return "too_many_streams";
    case ErrorCode::not_ready:
      return "not_ready";
    case ErrorCode::storage_unavailable:
      return "storage_unavailable";
    case ErrorCode::internal:
      return "internal";
  }
  return "internal";
}

int http_status(ErrorCode c) {
  switch (c) {
    case ErrorCode::bad_request:
    case ErrorCode::invalid_json:
    case ErrorCode::invalid_config:
    case ErrorCode::invalid_genome:
    case ErrorCode::invalid_study:
    case ErrorCode::invalid_parameter:
    case ErrorCode::invalid_id:
      return 400;
    case ErrorCode::unauthorized:
      return 401;
    case ErrorCode::not_found:
    case ErrorCode::not_available:
      return 404;
    case ErrorCode::method_not_allowed:
      return 405;
    case ErrorCode::request_timeout:
      return 408;
    case ErrorCode::job_running:
    case ErrorCode::job_finished:
    case ErrorCode::idempotency_conflict:
      return 409;
    case ErrorCode::length_required:
      return 411;
    case ErrorCode::body_too_large:
      return 413;
    case ErrorCode::uri_too_long:
      return 414;
    case ErrorCode::unsupported_media_type:
      return 415;
    case ErrorCode::headers_too_large:
      return 431;
    case ErrorCode::not_implemented:
      return 501;
    case ErrorCode::too_many_streams:
    case ErrorCode::not_ready:
    case ErrorCode::storage_unavailable:
      return 503;
    case ErrorCode::internal:
      return 500;
  }
  return 500;
}

const char* title(ErrorCode c) {
  switch (c) {
    case ErrorCode::bad_request:
      return "Malformed request";
    case ErrorCode::invalid_json:
      return "Body is not the JSON expected";
    case ErrorCode::invalid_config:
      return "Invalid job configuration";
    case ErrorCode::invalid_genome:
      return "Invalid genome";
    case ErrorCode::invalid_study:
      return "Invalid study";
    case ErrorCode::invalid_parameter:
      return "Invalid parameter";
    case ErrorCode::invalid_id:
      return "Invalid id";
    case ErrorCode::unauthorized:
      return "Token required";
    case ErrorCode::not_found:
      return "Not found";
    case ErrorCode::not_available:
      return "Nothing to show yet";
    case ErrorCode::method_not_allowed:
      return "Method not allowed";
    case ErrorCode::request_timeout:
      return "Request took too long to arrive";
    case ErrorCode::job_running:
      return "Job is running";
    case ErrorCode::job_finished:
      return "Job has finished";
    case ErrorCode::idempotency_conflict:
      return "Idempotency key reused";
    case ErrorCode::length_required:
      return "Content-Length required";
    case ErrorCode::body_too_large:
      return "Body too large";
    case ErrorCode::uri_too_long:
      return "Request line too long";
    case ErrorCode::unsupported_media_type:
      return "Unsupported media type";
    case ErrorCode::headers_too_large:
      return "Request headers too large";
    case ErrorCode::not_implemented:
      return "Not implemented";
    case ErrorCode::too_many_streams:
      return "Too many event streams";
    case ErrorCode::not_ready:
      return "Not ready";
    case ErrorCode::storage_unavailable:
      return "Storage unavailable";
    case ErrorCode::internal:
      return "Internal error";
  }
  return "Internal error";
}

ErrorCode error_code_for_status(int status) {
  switch (status) {
    case 401:
      return ErrorCode::unauthorized;
    case 404:
      return ErrorCode::not_found;
    case 405:
      return ErrorCode::method_not_allowed;
    case 408:
      return ErrorCode::request_timeout;
    case 411:
      return ErrorCode::length_required;
    case 413:
      return ErrorCode::body_too_large;
    case 414:
      return ErrorCode::uri_too_long;
    case 415:
      return ErrorCode::unsupported_media_type;
    case 431:
      return ErrorCode::headers_too_large;
    case 501:
      return ErrorCode::not_implemented;
    case 503:
      return ErrorCode::not_ready;
    default:
      return status >= 500 ? ErrorCode::internal : ErrorCode::bad_request;
  }
}

HttpResponse error_response(const ApiError& e) {
  HttpResponse r;
  r.status = http_status(e.code);
  r.content_type = "application/problem+json";
  nlohmann::json problem = {{"type", std::string(kProblemTypeBase) + to_string(e.code)},
                            {"title", title(e.code)},
                            {"status", r.status},
                            {"detail", e.message},
                            {"code", to_string(e.code)}};
  if (!e.field.empty()) problem["field"] = e.field;
  // Details may quote what the client sent; replace invalid UTF-8 rather than throw.
  r.body = problem.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (e.code == ErrorCode::unauthorized) r.headers.emplace_back("WWW-Authenticate", "Bearer");
  if (r.status == 503) r.headers.emplace_back("Retry-After", std::to_string(kRetryAfterSeconds));
  return r;
}

void raise(ErrorCode code, std::string message, std::string field) {
  throw ApiError{code, std::move(message), std::move(field)};
}

void raise_no_such_job(std::int64_t id) {
  raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
}

void raise_no_generation_yet() {
  raise(ErrorCode::not_available, "no generation has completed yet");
}

}  // namespace ala::daemon

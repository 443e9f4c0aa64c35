// ApiError is the one error shape of the HTTP API, an RFC 9457 problem details object served as
// application/problem+json:
//   {"type": "https://ala.invalid/problems/<code>", "title": "...", "status": 400,
//    "detail": "...", "code": "...", "field": "..."}
// with a stable machine code and the HTTP status that code always maps to (http_status(), the
// single place where that mapping lives). `code` and `field` are extension members; `field` is
// present when one field is to blame. A 503 carries Retry-After.
// Thread-safe: plain values and pure functions.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/http/http_message.hpp"

namespace ala::daemon {

enum class ErrorCode {
  bad_request,             // 400: the HTTP request itself is malformed
  invalid_json,            // 400: the body is not JSON, or not the JSON value expected
  invalid_config,          // 400: a job configuration field breaks a rule
  invalid_genome,          // 400: a genome file breaks a rule
  invalid_study,           // 400: a study field breaks a rule (docs/studies.md)
  invalid_parameter,       // 400: a query parameter or header is wrong
  invalid_id,              // 400: an id in the path is not a positive integer
  unauthorized,            // 401
  not_found,               // 404: unknown route, job or run
  not_available,           // 404: the resource exists but has nothing to show yet
  method_not_allowed,      // 405
  request_timeout,         // 408: the request did not arrive whole in time
  job_running,             // 409: cannot delete a running job
  job_finished,            // 409: cannot cancel a finished job
  idempotency_conflict,    // 409: an Idempotency-Key reused with another body
  length_required,         // 411: a body sent without Content-Length (chunked)
  body_too_large,          // 413
  uri_too_long,            // 414
  unsupported_media_type,  // 415
  headers_too_large,       // 431: the request head is larger than the limit
  not_implemented,         // 501: a method the daemon does not know
  too_many_streams,        // 503: the event-stream cap is reached
  not_ready,               // 503: starting or stopping, or the database cannot be written
  storage_unavailable,     // 503: a write refused while the database cannot be written, or any
                           //      call while a database server cannot be reached
  internal,                // 500
};

const char* to_string(ErrorCode c);
int http_status(ErrorCode c);
// The problem type's title: the same for every occurrence of a code.
const char* title(ErrorCode c);
// Seconds a client should wait before retrying a 503.
inline constexpr int kRetryAfterSeconds = 1;

struct ApiError {
  ApiError(ErrorCode c, std::string m, std::string f = {})
      : code(c), message(std::move(m)), field(std::move(f)) {}
  ErrorCode code;
  std::string message;
  std::string field;  // empty: no single field
};

HttpResponse error_response(const ApiError& e);

// Throw the ApiError; the router's wrapper turns it into the response.
[[noreturn]] void raise(ErrorCode code, std::string message, std::string field = {});
// The errors several routes share, each built in one place.
[[noreturn]] void raise_no_such_job(std::int64_t id);  // 404 "job N does not exist"
[[noreturn]] void raise_no_generation_yet();           // 404 not_available
// The code a bare status stands for, for errors raised by the transport (e.g. 413).
ErrorCode error_code_for_status(int status);

}  // namespace ala::daemon

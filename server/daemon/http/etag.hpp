// Validators for answers a client may keep: a strong ETag computed from the body, and the answer
// to a conditional GET (If-None-Match, RFC 9110 section 13.1.2), for the best genomes and the
// API's description. Pure functions: thread-safe.
#pragma once

#include <string>
#include <string_view>

#include "daemon/http/http_message.hpp"

namespace ala::daemon {

// "\"<16 hex digits>\"": FNV-1a 64 of `body`, the same in every build and run.
std::string etag_of(std::string_view body);

// Whether an If-None-Match value (a list of tags, weak or strong, or "*") matches `etag`
// (weak comparison, as If-None-Match uses).
bool etag_matches(std::string_view if_none_match, std::string_view etag);

// Gives `r` (a 200 with its whole body) an ETag and `Cache-Control: no-cache` (keep it, but ask
// again: a running job's best genome changes); when the request's If-None-Match matches, the
// answer becomes a 304 Not Modified with the same headers and no body.
HttpResponse with_etag(const HttpRequest& request, HttpResponse r);

}  // namespace ala::daemon

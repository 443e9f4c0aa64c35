// HttpRequest and HttpResponse are the plain values the routes see, so that the whole API can be
// exercised without a socket; http_server.cpp converts them from and to cpp-httplib's types.
// A response is either a body, or a stream (Server-Sent Events) that the transport drives on
// its own thread until the stream function returns.
//
// The http/ layer (this folder) is the daemon's edge: transport, router, routes, views and the
// error shape. It may use every layer below it (jobs/, store/, model/, the core); nothing below
// uses it. Only http_server.cpp sees cpp-httplib. Plain values: thread-safe to share once built.
#pragma once

#include <algorithm>
#include <cctype>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ala::daemon {

// Writes one chunk of a streamed body; false when the client is gone.
using ChunkWriter = std::function<bool(std::string_view)>;

inline bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

struct HttpRequest {
  std::string method;  // GET, POST, ...
  std::string path;    // without the query string, percent-decoded
  std::vector<std::pair<std::string, std::string>> query;    // decoded, in order
  std::vector<std::pair<std::string, std::string>> headers;  // names compared case-insensitively
  std::string body;

  std::optional<std::string> header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (iequals(k, name)) return v;
    return std::nullopt;
  }
  std::optional<std::string> param(std::string_view name) const {
    for (const auto& [k, v] : query)
      if (k == name) return v;
    return std::nullopt;
  }
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // When set, the body is ignored and this writes the response, chunk by chunk.
  std::function<void(const ChunkWriter&)> stream;
  // The route pattern that answered, for metrics and logs ("" when none matched).
  std::string route;
};

}  // namespace ala::daemon

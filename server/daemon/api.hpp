// Api is the daemon's HTTP API as a function from HttpRequest to HttpResponse: routing,
// authentication, validation, and the JSON shapes of docs/api.md. It reads and writes through
// the store and tells the scheduler about new or cancelled work; it never touches SQL.
// handle() never throws: every failure becomes the one error shape of api_error.hpp.
// Thread-safe: the transport calls handle() from many threads at once.
#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "daemon/api_error.hpp"
#include "daemon/event_stream.hpp"
#include "daemon/http_message.hpp"
#include "daemon/metrics.hpp"
#include "daemon/scheduler.hpp"
#include "daemon/static_files.hpp"
#include "daemon/store.hpp"

namespace ala::daemon {

enum class Readiness { starting, ready, stopping };

struct ApiOptions {
  std::optional<std::string> token;  // when set, /api/ and /metrics need it
  int max_streams = 32;              // concurrent event streams; 503 past it
  std::size_t max_body = 1 << 20;    // bytes; the transport enforces it before routing too
  int max_json_depth = 32;
  std::chrono::milliseconds cancel_wait{5000};  // how long cancel waits for running runs
  EventStreamOptions events;
};

class Api {
 public:
  Api(StorePool& stores, Scheduler& scheduler, EventHub& hub, Metrics& metrics,
      const StaticFiles& web, ApiOptions options);

  HttpResponse handle(const HttpRequest& request);
  void set_readiness(Readiness r) { readiness_ = r; }
  int streams_open() const { return streams_open_.load(); }

 private:
  using Params = std::vector<std::string>;  // the {placeholders} of a route, in order
  using Handler = HttpResponse (Api::*)(const HttpRequest&, const Params&);
  struct Route {
    const char* method;
    const char* pattern;
    Handler handler;
  };

  HttpResponse dispatch(const HttpRequest& request);
  HttpResponse route_api(const HttpRequest& request);
  bool authorised(const HttpRequest& request, bool allow_query_token) const;

  HttpResponse get_defaults(const HttpRequest&, const Params&);
  HttpResponse post_job(const HttpRequest&, const Params&);
  HttpResponse list_jobs(const HttpRequest&, const Params&);
  HttpResponse get_job(const HttpRequest&, const Params&);
  HttpResponse get_stats(const HttpRequest&, const Params&);
  HttpResponse get_events(const HttpRequest&, const Params&);
  HttpResponse get_best(const HttpRequest&, const Params&);
  HttpResponse get_run_best(const HttpRequest&, const Params&);
  HttpResponse get_best_life(const HttpRequest&, const Params&);
  HttpResponse post_cancel(const HttpRequest&, const Params&);
  HttpResponse delete_job(const HttpRequest&, const Params&);
  HttpResponse post_evaluate(const HttpRequest&, const Params&);
  HttpResponse get_openapi(const HttpRequest&, const Params&);  // api_openapi.cpp
  HttpResponse best_genome(std::int64_t job, std::optional<int> run);

  static const std::vector<Route>& routes();

  StorePool& stores_;
  Scheduler& scheduler_;
  EventHub& hub_;
  Metrics& metrics_;
  const StaticFiles& web_;
  const ApiOptions options_;
  std::atomic<Readiness> readiness_{Readiness::starting};
  std::shared_ptr<std::atomic<int>> streams_ = std::make_shared<std::atomic<int>>(0);
  std::atomic<int>& streams_open_ = *streams_;
};

// The JSON of a job (docs/api.md).
nlohmann::json to_json(const JobSummary& job);

// Strict parsers for ids and integers in paths and query strings: ASCII digits only, no sign,
// no leading zeros, within [min, max].
std::optional<std::int64_t> parse_integer(std::string_view s, std::int64_t min, std::int64_t max);
// The deepest nesting of arrays and objects in a JSON text (strings are skipped correctly).
int json_depth(std::string_view text);
// Constant-time comparison (the time depends only on the lengths).
bool secure_equals(std::string_view a, std::string_view b);

}  // namespace ala::daemon

// Api is the daemon's HTTP API as a function from HttpRequest to HttpResponse: the one router
// (routes registered by resource, routes.hpp), authentication, the dashboard's files, request
// metrics and logs. handle() never throws: every failure becomes the one error shape of
// api_error.hpp.
// Thread-safe: the transport calls handle() from many threads at once.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "daemon/http/http_message.hpp"
#include "daemon/http/router.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/static_files.hpp"

namespace ala::daemon {

class Api {
 public:
  Api(JobStore& store, Scheduler& scheduler, EventHub& hub, Metrics& metrics,
      const StaticFiles& web, ApiOptions options);
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  HttpResponse handle(const HttpRequest& request);
  // The answer to a request the transport refuses before any route (a malformed request's 400,
  // 411, 413, 414, an unknown method's 501), counted and logged like any other. `target` is the
  // request line's target as read (empty when the request line could not be split).
  HttpResponse refuse(const std::string& method, const std::string& target, int status);
  void set_readiness(Readiness r) { readiness_ = r; }
  int streams_open() const { return context_.streams->load(); }

 private:
  HttpResponse dispatch(const HttpRequest& request);
  bool authorised(const HttpRequest& request, Access access) const;
  std::string request_id(const HttpRequest& request);

  const ApiOptions options_;
  const StaticFiles& web_;
  Metrics& metrics_;
  std::atomic<Readiness> readiness_{Readiness::starting};
  ApiContext context_;
  Router router_;
  const std::uint64_t id_base_;  // random per process, so ids differ across runs
  std::atomic<std::uint64_t> next_request_{0};
};

}  // namespace ala::daemon

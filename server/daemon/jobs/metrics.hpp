// Metrics counts what the daemon did since it started (generations and how long they took,
// agent steps, requests by route and status code and how long they took, requests the transport
// refused before any route) and renders them, with the store's current counts and the build, in
// the Prometheus text exposition format. Thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

#include "daemon/jobs/histogram.hpp"
#include "daemon/store/job_store.hpp"

namespace ala::daemon {

class Metrics {
 public:
  Metrics();

  void count_generation(std::uint64_t agent_steps) {
    generations_.fetch_add(1, std::memory_order_relaxed);
    agent_steps_.fetch_add(agent_steps, std::memory_order_relaxed);
  }
  // One step of a work unit: one generation of each of its runs.
  void observe_generation_seconds(double seconds) { generation_seconds_.observe(seconds); }
  // `route` is the route's pattern ("/api/v1/jobs/{id}"), never the raw path, so that the
  // number of series stays bounded.
  void count_request(const std::string& method, const std::string& route, int status,
                     double seconds);
  // A request the transport answered before any route (411, 413, 414, 501, a malformed
  // request's 400), by its error code.
  void count_refusal(const std::string& code);

  std::string render(const StoreCounts& counts, int runs_active) const;

 private:
  std::atomic<std::uint64_t> generations_{0};
  std::atomic<std::uint64_t> agent_steps_{0};
  Histogram generation_seconds_;
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;  // guarded
  std::map<std::string, std::unique_ptr<Histogram>> request_seconds_;  // by route; guarded
  std::map<std::string, std::uint64_t> refusals_;                      // guarded
};

}  // namespace ala::daemon

// Metrics counts what the daemon did since it started (generations, agent steps, requests by
// route and status) and renders them, with the store's current counts, in the Prometheus text
// exposition format. Thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

#include "daemon/store/job_store.hpp"

namespace ala::daemon {

class Metrics {
 public:
  void count_generation(std::uint64_t agent_steps) {
    generations_.fetch_add(1, std::memory_order_relaxed);
    agent_steps_.fetch_add(agent_steps, std::memory_order_relaxed);
  }
  // `route` is the route's pattern ("/api/v1/jobs/{id}"), never the raw path, so that the
  // number of series stays bounded.
  void count_request(const std::string& method, const std::string& route, int status);

  std::string render(const StoreCounts& counts, int runs_active) const;

 private:
  std::atomic<std::uint64_t> generations_{0};
  std::atomic<std::uint64_t> agent_steps_{0};
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;  // guarded
};

}  // namespace ala::daemon

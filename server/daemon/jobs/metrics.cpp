#include "daemon/jobs/metrics.hpp"

#include <sstream>
#include <tuple>

namespace ala::daemon {

void Metrics::count_request(const std::string& method, const std::string& route, int status) {
  std::lock_guard lock(mutex_);
  ++requests_[{method, route, status}];
}

std::string Metrics::render(const StoreCounts& counts, int runs_active) const {
  std::ostringstream out;
  out << "# HELP ala_jobs Jobs in the database by status.\n# TYPE ala_jobs gauge\n";
  for (const auto& [status, n] : counts.jobs_by_status)
    out << "ala_jobs{status=\"" << to_string(status) << "\"} " << n << "\n";
  out << "# HELP ala_runs_running Runs being worked on now.\n# TYPE ala_runs_running gauge\n"
      << "ala_runs_running " << runs_active << "\n";
  out << "# HELP ala_queue_depth Runs waiting for a worker.\n# TYPE ala_queue_depth gauge\n"
      << "ala_queue_depth " << counts.runs_queued << "\n";
  out << "# HELP ala_generations_total Generations completed since start.\n"
      << "# TYPE ala_generations_total counter\n"
      << "ala_generations_total " << generations_.load() << "\n";
  out << "# HELP ala_agent_steps_total Agent steps simulated since start.\n"
      << "# TYPE ala_agent_steps_total counter\n"
      << "ala_agent_steps_total " << agent_steps_.load() << "\n";
  out << "# HELP ala_http_requests_total HTTP requests by method, route and status.\n"
      << "# TYPE ala_http_requests_total counter\n";
  std::lock_guard lock(mutex_);
  for (const auto& [key, n] : requests_) {
    const auto& [method, route, status] = key;
    out << "ala_http_requests_total{method=\"" << method << "\",route=\"" << route
        << "\",status=\"" << status << "\"} " << n << "\n";
  }
  return out.str();
}

}  // namespace ala::daemon

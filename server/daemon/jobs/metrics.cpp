#include "daemon/jobs/metrics.hpp"

#include <sstream>
#include <tuple>

#include "ala_version.hpp"

namespace ala::daemon {

Metrics::Metrics() : generation_seconds_(generation_seconds_bounds()) {}

void Metrics::count_request(const std::string& method, const std::string& route, int status,
                            double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{method, route, status}];
  auto& h = request_seconds_[route];
  if (!h) h = std::make_unique<Histogram>(request_seconds_bounds());
  h->observe(seconds);
}

void Metrics::count_refusal(const std::string& code) {
  std::lock_guard lock(mutex_);
  ++refusals_[code];
}

std::string Metrics::render(const StoreCounts& counts, int runs_active) const {
  std::ostringstream out;
  out << "# HELP ala_build_info The version and git commit of this alad (always 1).\n"
      << "# TYPE ala_build_info gauge\n"
      << "ala_build_info{version=\"" << kVersion << "\",commit=\"" << kGitCommit << "\"} 1\n";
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
  std::string text;
  generation_seconds_.render(text, "ala_generation_duration_seconds", "");
  out << "# HELP ala_generation_duration_seconds Wall time of one step of a work unit (one "
         "generation of each of its runs).\n"
      << "# TYPE ala_generation_duration_seconds histogram\n"
      << text;
  out << "# HELP ala_http_requests_total HTTP requests by method, route and status code.\n"
      << "# TYPE ala_http_requests_total counter\n";
  std::lock_guard lock(mutex_);
  for (const auto& [key, n] : requests_) {
    const auto& [method, route, status] = key;
    out << "ala_http_requests_total{method=\"" << method << "\",route=\"" << route << "\",code=\""
        << status << "\"} " << n << "\n";
  }
  out << "# HELP ala_http_request_duration_seconds Time to answer a request (a stream: until "
         "its headers), by route.\n"
      << "# TYPE ala_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : request_seconds_) {
    text.clear();
    h->render(text, "ala_http_request_duration_seconds", "route=\"" + route + "\"");
    out << text;
  }
  out << "# HELP ala_http_refusals_total Requests the transport refused before any route, by "
         "error code.\n"
      << "# TYPE ala_http_refusals_total counter\n";
  for (const auto& [code, n] : refusals_)
    out << "ala_http_refusals_total{code=\"" << code << "\"} " << n << "\n";
  return out.str();
}

}  // namespace ala::daemon

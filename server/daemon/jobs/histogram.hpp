// Histogram is a Prometheus histogram with fixed bucket bounds (seconds): cumulative counts per
// upper bound, a sum and a count, rendered in the text exposition format. Thread-safe (a mutex:
// observations are per request or per generation, never in a hot loop).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace ala::daemon {

class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double seconds);
  // Lines "<name>_bucket{<labels>,le=...} n", "<name>_sum{<labels>} s", "<name>_count{...} n";
  // `labels` is "" or a list such as `route="/livez"`.
  void render(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  const std::vector<double> bounds_;
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> counts_;  // per bound, not cumulative; guarded
  double sum_ = 0;                     // guarded
  std::uint64_t count_ = 0;            // guarded
};

// Bounds for HTTP requests (1 ms to 10 s) and for generations (1 ms to 60 s).
std::vector<double> request_seconds_bounds();
std::vector<double> generation_seconds_bounds();

}  // namespace ala::daemon

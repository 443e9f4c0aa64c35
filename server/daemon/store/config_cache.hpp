// ConfigCache keeps each job's parsed configuration, so that a store parses a job's JSON at most
// once per process: at submission (where it was validated), or the first time a job stored by
// an earlier process is read. A configuration never changes, so entries are only ever added,
// and dropped when their job is deleted. Thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "ala/config/config.hpp"

namespace ala::daemon {

class ConfigCache {
 public:
  // The cached configuration of `job`, parsing `json` (the store's canonical column) if it is
  // not cached yet. Throws std::runtime_error if a stored configuration no longer parses.
  std::shared_ptr<const JobConfig> get(std::int64_t job, const std::string& json);
  void put(std::int64_t job, std::shared_ptr<const JobConfig> config);
  void forget(std::int64_t job);

 private:
  std::mutex mutex_;
  std::unordered_map<std::int64_t, std::shared_ptr<const JobConfig>> configs_;  // guarded
};

}  // namespace ala::daemon

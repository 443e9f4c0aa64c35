// ConfigCache keeps each job's parsed configuration, so that a store parses a job's JSON at most
// once per process: at submission (where it was validated), or the first time a job stored by
// an earlier process is read. An entry keeps the canonical text it was parsed from: a job
// extended (its ga.max_generations raised, perhaps by another process) reads back a new text and
// is parsed again. Entries are dropped when their job is deleted. Thread-safe.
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
  struct Entry {
    std::string json;  // canonical: job_config_to_json(*config).dump()
    std::shared_ptr<const JobConfig> config;
  };
  std::unordered_map<std::int64_t, Entry> configs_;  // guarded
};

}  // namespace ala::daemon

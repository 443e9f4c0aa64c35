#include "daemon/store/config_cache.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace ala::daemon {

std::shared_ptr<const JobConfig> ConfigCache::get(std::int64_t job, const std::string& json) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = configs_.find(job); it != configs_.end() && it->second.json == json)
      return it->second.config;
  }
  // Parsed outside the lock: two threads may both parse a job read for the first time, and the
  // first to insert wins; both results are equal.
  std::shared_ptr<const JobConfig> parsed;
  try {
    parsed = std::make_shared<const JobConfig>(parse_job_config(nlohmann::json::parse(json)));
  } catch (const std::exception& e) {
    throw std::runtime_error("job " + std::to_string(job) +
                             ": the stored configuration does not parse: " + e.what());
  }
  std::lock_guard lock(mutex_);
  Entry& entry = configs_[job];
  if (entry.json != json) entry = Entry{json, std::move(parsed)};
  return entry.config;
}

void ConfigCache::put(std::int64_t job, std::shared_ptr<const JobConfig> config) {
  std::string json = job_config_to_json(*config).dump();
  std::lock_guard lock(mutex_);
  configs_.insert_or_assign(job, Entry{std::move(json), std::move(config)});
}

void ConfigCache::forget(std::int64_t job) {
  std::lock_guard lock(mutex_);
  configs_.erase(job);
}

}  // namespace ala::daemon

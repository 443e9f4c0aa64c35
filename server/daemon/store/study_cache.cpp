#include "daemon/store/study_cache.hpp"

#include <climits>
#include <stdexcept>

#include "ala/input/input_error.hpp"

namespace ala::daemon {

StudyPtr StudyCache::get(std::int64_t id, const std::string& definition) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = studies_.find(id); it != studies_.end()) return it->second;
  }
  StudyPtr parsed;
  try {
    parsed = std::make_shared<const study::Study>(
        study::parse_study_text(definition, study::StudyLimits{INT_MAX, INT_MAX}));
  } catch (const InputError& e) {
    throw std::runtime_error("study " + std::to_string(id) +
                             ": the stored definition no longer parses: " + e.what());
  }
  std::lock_guard lock(mutex_);
  return studies_.emplace(id, std::move(parsed)).first->second;
}

StudyPtr StudyCache::find(std::int64_t id) {
  std::lock_guard lock(mutex_);
  auto it = studies_.find(id);
  return it == studies_.end() ? nullptr : it->second;
}

void StudyCache::put(std::int64_t id, StudyPtr study) {
  std::lock_guard lock(mutex_);
  studies_[id] = std::move(study);
}

void StudyCache::forget(std::int64_t id) {
  std::lock_guard lock(mutex_);
  studies_.erase(id);
}

}  // namespace ala::daemon

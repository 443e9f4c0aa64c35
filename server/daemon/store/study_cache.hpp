// StudyCache keeps each study's parsed definition, so that a store parses a study's JSON at most
// once per process (at submission, or the first time a study stored by an earlier process is
// read). A definition never changes; entries are dropped when their study is deleted.
// Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>

#include "daemon/store/study_records.hpp"

namespace ala::daemon {

class StudyCache {
 public:
  // The cached study `id`, parsing `definition` (study_to_json's text) if it is not cached yet,
  // without limits (it passed the daemon's when it was submitted). Throws std::runtime_error if
  // a stored definition no longer parses.
  StudyPtr get(std::int64_t id, const std::string& definition);
  // The cached study, or null.
  StudyPtr find(std::int64_t id);
  void put(std::int64_t id, StudyPtr study);
  void forget(std::int64_t id);

 private:
  std::mutex mutex_;
  std::unordered_map<std::int64_t, StudyPtr> studies_;  // guarded by mutex_
};

}  // namespace ala::daemon

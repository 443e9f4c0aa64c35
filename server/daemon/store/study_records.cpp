#include "daemon/store/study_records.hpp"

#include <algorithm>

namespace ala::daemon {

Status study_status(const StudySummary& s) {
  auto any = [&](auto pred) { return std::any_of(s.jobs.begin(), s.jobs.end(), pred); };
  const bool unfinished = any([](const StudyJobState& j) { return !is_terminal(j.status); });
  const bool started = any([](const StudyJobState& j) { return j.status != Status::queued; });
  if (unfinished) return started ? Status::running : Status::queued;
  if (s.cancelled || any([](const StudyJobState& j) { return j.status == Status::cancelled; }))
    return Status::cancelled;
  if (any([](const StudyJobState& j) { return j.status == Status::failed; })) return Status::failed;
  return Status::completed;
}

}  // namespace ala::daemon

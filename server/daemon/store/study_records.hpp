// The values the store speaks about studies (docs/studies.md): a study as stored (its parsed
// definition, shared and immutable like a job's configuration, and its jobs in study order), the
// tag a study's job carries, which studies a list holds, and what submitting one returns. A
// study's status is derived from its jobs' (study_status()), so it can never disagree with them;
// only a cancel is stored.
// Plain values; the shared Study is immutable, so they are safe to share between threads.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/model/status.hpp"
#include "study/study.hpp"
#include "study/study_result.hpp"

namespace ala::daemon {

using StudyPtr = std::shared_ptr<const study::Study>;

// On a job a study made: which study, and which of its jobs (an index in Study::jobs).
struct JobStudyRef {
  std::int64_t id = 0;
  int job = 0;
  StudyPtr study;  // the study's definition, for the tag (study::job_tag)
};

struct StudyJobState {
  std::int64_t job_id = 0;
  int job = 0;  // index in Study::jobs
  Status status = Status::queued;
};

struct StudySummary {
  std::int64_t id = 0;
  std::string name;
  StudyPtr study;
  bool cancelled = false;  // cancel_study() was called
  std::string created_at;
  std::vector<StudyJobState> jobs;  // in study order
};

// Which studies a list holds: every condition given must hold.
struct StudyFilter {
  std::optional<std::string> tag;   // among the study's own tags (its definition's "tags")
  std::optional<std::string> name;  // the whole name
};

struct StudySubmitResult {
  StudySummary study;
  bool created = false;  // false: an earlier request with the same idempotency key
};

// queued while every job is queued; running while any is queued or running and one has
// started; otherwise cancelled (if any job or the study was cancelled), failed (if any failed)
// or completed.
Status study_status(const StudySummary& s);

}  // namespace ala::daemon

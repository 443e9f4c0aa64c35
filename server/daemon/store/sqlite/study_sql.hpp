// The SQL of studies for SqliteStore (store/sqlite/ only): the steps its study methods are made
// of, each run on the caller's connection and inside the caller's transaction when it writes.
// Not thread-safe: a connection is used by one call at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/study_cache.hpp"
#include "daemon/store/study_records.hpp"

namespace ala::daemon::sqlite_studies {

// The study an idempotency key was first used for; throws IdempotencyConflict if it was used
// with another definition.
std::optional<std::int64_t> study_for_key(Database& db, const std::string& key,
                                          const std::string& definition);
// Writes the study row; returns its id.
std::int64_t insert_study(Database& db, const study::Study& s, const std::string& definition,
                          const std::optional<std::string>& key);
// Marks job `job_id` as job `index` of study `study_id`.
void tag_job(Database& db, std::int64_t job_id, std::int64_t study_id, int index);
// The tag of a job whose study_id column holds `study_id`.
JobStudyRef job_ref(Database& db, StudyCache& cache, std::int64_t study_id, int index);
std::optional<StudySummary> load_study(Database& db, StudyCache& cache, std::int64_t id);
std::vector<StudySummary> load_studies(Database& db, StudyCache& cache, const StudyFilter& filter,
                                       int limit, std::optional<std::int64_t> before);
// Completed runs of the study's jobs, in (job, run) order.
std::vector<study::RunOutcome> load_outcomes(Database& db, std::int64_t id);
// Marks the study cancelled; false if it does not exist.
bool mark_cancelled(Database& db, std::int64_t id);
// Whether any job of the study is running or has a running run.
bool any_running(Database& db, std::int64_t id);
// Deletes the study row (its jobs go with it, ON DELETE CASCADE).
void delete_study_row(Database& db, std::int64_t id);

}  // namespace ala::daemon::sqlite_studies

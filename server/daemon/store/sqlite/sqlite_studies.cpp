// Studies: the study row and its jobs (ordinary jobs, tagged) in one transaction, reading,
// outcomes, cancel and delete. The SQL steps are study_store.cpp's.
#include <nlohmann/json.hpp>

#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/study_sql.hpp"

namespace ala::daemon {

StudySubmitResult SqliteStore::Session::submit_study(
    const StudyPtr& s, const std::optional<std::string>& idempotency_key) {
  const std::string definition = study::study_to_json(*s).dump();
  Transaction tx(db_);
  if (idempotency_key) {
    if (auto id = sqlite_studies::study_for_key(db_, *idempotency_key, definition)) {
      tx.commit();
      return {*study(*id), false};
    }
  }
  const std::int64_t id = sqlite_studies::insert_study(db_, *s, definition, idempotency_key);
  std::vector<std::pair<std::int64_t, JobConfigPtr>> made;
  for (std::size_t j = 0; j < s->jobs.size(); ++j) {
    auto config = std::make_shared<const JobConfig>(s->jobs[j].config);
    const std::int64_t job_id = insert_job(*config, job_config_to_json(*config).dump());
    sqlite_studies::tag_job(db_, job_id, id, int(j));
    made.emplace_back(job_id, std::move(config));
  }
  tx.commit();
  studies_.put(id, s);
  for (auto& [job_id, config] : made) configs_.put(job_id, std::move(config));
  return {*study(id), true};
}

std::optional<StudySummary> SqliteStore::Session::study(std::int64_t id) {
  return sqlite_studies::load_study(db_, studies_, id);
}

std::vector<StudySummary> SqliteStore::Session::studies(const StudyFilter& filter, int limit,
                                                        std::optional<std::int64_t> before) {
  return sqlite_studies::load_studies(db_, studies_, filter, limit, before);
}

std::optional<std::vector<study::RunOutcome>> SqliteStore::Session::study_outcomes(
    std::int64_t id) {
  Statement s = db_.prepare("SELECT 1 FROM studies WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return sqlite_studies::load_outcomes(db_, id);  // one statement: one moment
}

CancelResult SqliteStore::Session::cancel_study(std::int64_t id) {
  Transaction tx(db_);
  auto s = sqlite_studies::load_study(db_, studies_, id);
  if (!s) return CancelResult::not_found;
  const Status before = study_status(*s);
  if (s->cancelled && is_terminal(before)) return CancelResult::already_cancelled;
  if (is_terminal(before)) return CancelResult::finished;
  sqlite_studies::mark_cancelled(db_, id);
  for (const StudyJobState& j : s->jobs)
    if (!is_terminal(j.status)) cancel_in_transaction(j.job_id);
  tx.commit();
  return CancelResult::cancelled;
}

DeleteResult SqliteStore::Session::delete_study(std::int64_t id) {
  Transaction tx(db_);
  auto s = sqlite_studies::load_study(db_, studies_, id);
  if (!s) return DeleteResult::not_found;
  if (sqlite_studies::any_running(db_, id)) return DeleteResult::running;
  sqlite_studies::delete_study_row(db_, id);
  tx.commit();
  for (const StudyJobState& j : s->jobs) configs_.forget(j.job_id);
  studies_.forget(id);
  return DeleteResult::deleted;
}

}  // namespace ala::daemon

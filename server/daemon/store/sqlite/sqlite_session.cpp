// The session's connection, and the steps every write shares: events, a run's status, a job's
// end. Each runs inside the caller's transaction.
#include "daemon/store/sqlite/sqlite_session.hpp"

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"

namespace ala::daemon {

using sqlite_values::status_column;

SqliteStore::Session::Session(const std::string& path, ConfigCache& configs, StudyCache& studies)
    : db_(path, Database::Mode::read_write), configs_(configs), studies_(studies) {
  db_.configure_for_use();
}

void SqliteStore::Session::add_event(std::int64_t job, const JobEvent& e) {
  // A generation event's payload is the stats row written beside it: not stored twice.
  Statement s = db_.prepare(
      "INSERT INTO events (job_id, kind, run, generation, data) VALUES (?, ?, ?, ?, ?)");
  s.bind(1, job).bind(2, std::string_view(to_string(e.kind))).bind(3, e.run).bind(4, e.generation);
  if (e.kind == EventKind::generation)
    s.bind_null(5);
  else
    s.bind(5, std::string_view(e.data));
  s.run();
}

void SqliteStore::Session::add_events(std::int64_t job, std::span<const JobEvent> events) {
  for (const JobEvent& e : events) add_event(job, e);
}

void SqliteStore::Session::set_run_status(std::int64_t job, int run, Status s) {
  db_.prepare("UPDATE runs SET status = ?1, finished_at = CASE WHEN ?2 THEN " ALA_NOW
              " ELSE NULL END WHERE job_id = ?3 AND run = ?4")
      .bind(1, std::string_view(to_string(s)))
      .bind(2, int(is_terminal(s)))
      .bind(3, job)
      .bind(4, run)
      .run();
  if (!lifecycle::keeps_checkpoint(s))
    db_.prepare("DELETE FROM checkpoints WHERE job_id = ? AND run = ?")
        .bind(1, job)
        .bind(2, run)
        .run();
}

int SqliteStore::Session::run_generation(std::int64_t job, int run) {
  Statement g = db_.prepare("SELECT generation FROM runs WHERE job_id = ? AND run = ?");
  g.bind(1, job).bind(2, run).step();
  return int(g.int64(0));
}

bool SqliteStore::Session::finish_job_if_done(std::int64_t job) {
  Statement s = db_.prepare(
      "SELECT j.status, j.finished_at IS NOT NULL, "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status IN ('queued', 'running')), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'cancelled'), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'failed'), "
      "(SELECT max(best_fitness) FROM runs r WHERE r.job_id = j.id), j.config "
      "FROM jobs j WHERE j.id = ?");
  s.bind(1, job);
  if (!s.step()) return false;
  const lifecycle::RunTally runs{s.int64(2), s.int64(3), s.int64(4)};
  const std::optional<Status> final =
      lifecycle::job_end(status_column(s, 0), s.int64(1) != 0, runs);
  if (!final) return false;
  const std::optional<std::int64_t> best = s.opt_int64(5);
  const JobConfigPtr config = configs_.get(job, s.text(6));
  db_.prepare("UPDATE jobs SET status = ?, finished_at = " ALA_NOW " WHERE id = ?")
      .bind(1, std::string_view(to_string(*final)))
      .bind(2, job)
      .run();
  add_events(job, lifecycle::ended(job, *final, best, *config));
  return true;
}

}  // namespace ala::daemon

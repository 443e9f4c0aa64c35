// The queue: claims, and the requeueing of runs that a process which died left `running`. One
// process owns the file, so a claim needs no lease.
#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"

namespace ala::daemon {

using sqlite_values::status_column;

int SqliteStore::Session::requeue_interrupted() {
  Transaction tx(db_);
  db_.prepare("UPDATE runs SET status = 'queued' WHERE status = 'running'").run();
  const int n = db_.changes();
  tx.commit();
  return n;
}

std::optional<WorkUnit> SqliteStore::Session::claim() {
  Transaction tx(db_);
  Statement next = db_.prepare(
      "SELECT r.job_id, r.run, j.config, j.status "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.status = 'queued' AND j.status IN ('queued', 'running') "
      "ORDER BY r.job_id, r.run LIMIT 1");
  if (!next.step()) return std::nullopt;
  WorkUnit unit;
  unit.job_id = next.int64(0);
  unit.config = configs_.get(unit.job_id, next.text(2));
  const Status job_status = status_column(next, 3);
  if (lifecycle::claims_whole_job(*unit.config)) {
    Statement all =
        db_.prepare("SELECT run FROM runs WHERE job_id = ? AND status = 'queued' ORDER BY run");
    all.bind(1, unit.job_id);
    while (all.step()) unit.runs.push_back(int(all.int64(0)));
  } else {
    unit.runs.push_back(int(next.int64(1)));
  }
  std::vector<lifecycle::RunAt> started;
  for (int run : unit.runs) {
    db_.prepare("UPDATE runs SET status = 'running', started_at = coalesce(started_at, " ALA_NOW
                ") WHERE job_id = ? AND run = ?")
        .bind(1, unit.job_id)
        .bind(2, run)
        .run();
    started.push_back({run, run_generation(unit.job_id, run)});
  }
  const bool starts = lifecycle::claim_starts_job(job_status);
  if (starts)
    db_.prepare("UPDATE jobs SET status = 'running', started_at = " ALA_NOW " WHERE id = ?")
        .bind(1, unit.job_id)
        .run();
  add_events(unit.job_id, lifecycle::claimed(unit.job_id, starts, started));
  tx.commit();
  return unit;
}

}  // namespace ala::daemon

// The queue: claims (FOR UPDATE SKIP LOCKED), leases and their renewal, the requeueing of runs
// whose lease expired, and the fencing that every write of a unit starts with.
#include <algorithm>

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

int PostgresStore::Session::requeue_interrupted() {
  pqxx::work tx(conn_);
  const pqxx::result r = tx.exec(
      "UPDATE runs SET status = 'queued', lease_owner = NULL, lease_expires_at = NULL "
      "WHERE status = 'running' AND lease_expires_at < now()");
  tx.commit();
  return int(r.affected_rows());
}

std::optional<WorkUnit> PostgresStore::Session::claim() {
  pqxx::work tx(conn_);
  // The queue: the first open run nobody holds. SKIP LOCKED passes over rows that another
  // node's claim (or write) holds at this moment, so claims never queue behind each other.
  const pqxx::result next = tx.exec(
      "SELECT r.job_id, r.run, j.stop_when_solved, j.config "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.status IN ('queued', 'running') AND j.status IN ('queued', 'running') "
      "AND (r.status = 'queued' OR r.lease_expires_at < now()) "
      "ORDER BY r.job_id, r.run LIMIT 1 FOR UPDATE OF r SKIP LOCKED");
  if (next.empty()) return std::nullopt;
  WorkUnit unit;
  unit.job_id = next[0][0].as<std::int64_t>();
  unit.config = configs_.get(unit.job_id, next[0][3].as<std::string>());
  if (lifecycle::claims_whole_job(*unit.config)) {
    // A lockstep job is claimed whole: every open run, each free, or none.
    const pqxx::result open = tx.exec_params(
        "SELECT run, status = 'queued' OR lease_expires_at < now() FROM runs "
        "WHERE job_id = $1 AND status IN ('queued', 'running') ORDER BY run FOR UPDATE SKIP LOCKED",
        unit.job_id);
    const auto all =
        tx.exec_params1(
              "SELECT count(*) FROM runs WHERE job_id = $1 AND status IN ('queued', 'running')",
              unit.job_id)[0]
            .as<std::size_t>();
    for (const pqxx::row& row : open) {
      if (!row[1].as<bool>()) return std::nullopt;
      unit.runs.push_back(row[0].as<int>());
    }
    if (unit.runs.size() != all) return std::nullopt;
  } else {
    unit.runs.push_back(next[0][1].as<int>());
  }
  lock_job_events(tx, unit.job_id);
  const std::string runs = int_array(unit.runs);
  unit.attempt = tx.exec_params1(
                       "SELECT max(attempt) + 1 FROM runs WHERE job_id = $1 AND "
                       "run = ANY($2::int[])",
                       unit.job_id, runs)[0]
                     .as<int>();
  const pqxx::result claimed = tx.exec_params(
      "UPDATE runs SET status = 'running', started_at = coalesce(started_at, " ALA_PG_NOW
      "), "
      "attempt = $3, lease_owner = $4, lease_expires_at = now() + $5 * interval '1 millisecond' "
      "WHERE job_id = $1 AND run = ANY($2::int[]) RETURNING run, generation",
      unit.job_id, runs, unit.attempt, node_.id, std::int64_t(node_.lease.count()));
  std::vector<lifecycle::RunAt> started;
  for (const pqxx::row& row : claimed) started.push_back({row[0].as<int>(), row[1].as<int>()});
  std::sort(started.begin(), started.end(),
            [](const lifecycle::RunAt& a, const lifecycle::RunAt& b) { return a.run < b.run; });
  // Two nodes may claim runs of one queued job at once: the job starts (lifecycle's
  // claim_starts_job) for the one whose update finds it still queued.
  const bool starts = !tx.exec_params("UPDATE jobs SET status = 'running', started_at = " ALA_PG_NOW
                                      " WHERE id = $1 AND status = 'queued' RETURNING id",
                                      unit.job_id)
                           .empty();
  for (const JobEvent& e : lifecycle::claimed(unit.job_id, starts, started))
    add_event(tx, unit.job_id, e);
  tx.commit();
  return unit;
}

void PostgresStore::Session::fence(pqxx::transaction_base& tx, const WorkUnit& unit,
                                   const std::vector<int>& runs) {
  // Takes the rows' locks (in run order) and extends the lease in one statement; a row that was
  // claimed again since (another attempt), or let go, is not updated.
  const pqxx::result held = tx.exec_params(
      "WITH mine AS (SELECT run FROM runs WHERE job_id = $1 AND run = ANY($2::int[]) "
      "AND status = 'running' AND attempt = $3 ORDER BY run FOR UPDATE) "
      "UPDATE runs r SET lease_expires_at = now() + $4 * interval '1 millisecond' FROM mine "
      "WHERE r.job_id = $1 AND r.run = mine.run RETURNING r.run",
      unit.job_id, int_array(runs), unit.attempt, std::int64_t(node_.lease.count()));
  if (held.size() != runs.size())
    throw LeaseLost("job " + std::to_string(unit.job_id) + ": attempt " +
                    std::to_string(unit.attempt) + " no longer holds its runs (lease lost)");
}

int PostgresStore::Session::renew_leases(std::span<const HeldRun> held) {
  std::vector<std::int64_t> jobs;
  std::vector<int> runs, attempts;
  for (const HeldRun& h : held) {
    jobs.push_back(h.job_id);
    runs.push_back(h.run);
    attempts.push_back(h.attempt);
  }
  pqxx::work tx(conn_);
  // Only the runs a worker of this node holds now, under the attempt it holds them with: a run
  // whose unit was dropped (its worker met an error of the store) must see its lease expire.
  // SKIP LOCKED: a row locked now is being written by this node's own worker, whose write
  // extends the lease anyway; waiting for it could only deadlock with a cancel.
  const pqxx::result r = tx.exec_params(
      "WITH held AS (SELECT * FROM unnest($3::bigint[], $4::int[], $5::int[]) "
      "AS h(job_id, run, attempt)), "
      "mine AS (SELECT r.job_id, r.run FROM runs r JOIN held h ON r.job_id = h.job_id AND "
      "r.run = h.run AND r.attempt = h.attempt WHERE r.lease_owner = $1 AND "
      "r.status = 'running' ORDER BY r.job_id, r.run FOR UPDATE OF r SKIP LOCKED) "
      "UPDATE runs r SET lease_expires_at = now() + $2 * interval '1 millisecond' FROM mine "
      "WHERE r.job_id = mine.job_id AND r.run = mine.run",
      node_.id, std::int64_t(node_.lease.count()), int_array(jobs), int_array(runs),
      int_array(attempts));
  tx.commit();
  return int(r.affected_rows());
}

}  // namespace ala::daemon

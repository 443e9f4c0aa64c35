#include "daemon/store/postgres/postgres_session.hpp"

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

namespace pg {

void lock_job_events(pqxx::transaction_base& tx, std::int64_t job) {
  tx.exec_params("SELECT pg_advisory_xact_lock($1)", job);
}

void lock_all_runs(pqxx::transaction_base& tx, std::int64_t job) {
  tx.exec_params("SELECT run FROM runs WHERE job_id = $1 ORDER BY run FOR UPDATE", job);
}

}  // namespace pg

PostgresStore::Session::Session(const PostgresNode& node, ConfigCache& configs, StudyCache& studies)
    : node_(node), configs_(configs), studies_(studies), conn_(node.url) {
  // The durability of the SQLite store (WAL, synchronous=NORMAL): a crash of the database
  // server may lose the last commits, never consistency. Losing them costs a few generations,
  // which the run computes again from its checkpoint; waiting for a disk flush on every commit
  // would cost more than the evolution (docs/scaling.md).
  pqxx::nontransaction tx(conn_);
  if (!node_.durable_commits) tx.exec("SET synchronous_commit = off");
  // A node that stalls inside a transaction (stopped, swapped out, cut off) would hold its row
  // locks for ever, and SKIP LOCKED claims would pass its runs by even after its lease expired:
  // the server ends such a session once it has been idle in a transaction for a lease.
  tx.exec("SET idle_in_transaction_session_timeout = " + std::to_string(node_.lease.count()));
}

void PostgresStore::Session::add_event(pqxx::transaction_base& tx, std::int64_t job,
                                       const JobEvent& e) {
  // A generation event's payload is the stats row written beside it: not stored twice.
  const std::optional<std::string> data =
      e.kind == EventKind::generation ? std::nullopt : std::optional<std::string>(e.data);
  tx.exec_params(
      "INSERT INTO events (job_id, kind, run, generation, data) "
      "VALUES ($1, $2, $3, $4, $5)",
      job, to_string(e.kind), Nullable(e.run).get(), Nullable(e.generation).get(),
      Nullable(data).get());
}

void PostgresStore::Session::set_run_status(pqxx::transaction_base& tx, std::int64_t job, int run,
                                            Status s) {
  // Only `running` holds a lease; a run let go has none.
  tx.exec_params(
      "UPDATE runs SET status = $3, lease_owner = NULL, lease_expires_at = NULL, "
      "finished_at = CASE WHEN $4 THEN " ALA_PG_NOW
      " ELSE NULL END "
      "WHERE job_id = $1 AND run = $2",
      job, run, to_string(s), is_terminal(s));
  if (!lifecycle::keeps_checkpoint(s))
    tx.exec_params("DELETE FROM checkpoints WHERE job_id = $1 AND run = $2", job, run);
}

bool PostgresStore::Session::finish_job_if_done(pqxx::transaction_base& tx, std::int64_t job) {
  const pqxx::result s = tx.exec_params(
      "SELECT j.status, j.finished_at IS NOT NULL, "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status IN ('queued', 'running')), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'cancelled'), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'failed'), "
      "(SELECT max(best_fitness) FROM runs r WHERE r.job_id = j.id), j.config "
      "FROM jobs j WHERE j.id = $1",
      job);
  if (s.empty()) return false;
  const lifecycle::RunTally runs{s[0][2].as<std::int64_t>(), s[0][3].as<std::int64_t>(),
                                 s[0][4].as<std::int64_t>()};
  const std::optional<Status> final =
      lifecycle::job_end(status_field(s[0][0]), s[0][1].as<bool>(), runs);
  if (!final) return false;
  const std::optional<std::int64_t> best = opt_int64(s[0][5]);
  const JobConfigPtr config = configs_.get(job, s[0][6].as<std::string>());
  tx.exec_params("UPDATE jobs SET status = $2, finished_at = " ALA_PG_NOW " WHERE id = $1", job,
                 to_string(*final));
  for (const JobEvent& e : lifecycle::ended(job, *final, best, *config)) add_event(tx, job, e);
  return true;
}

}  // namespace ala::daemon

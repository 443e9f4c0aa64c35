// Jobs: submitting (with an idempotency key), reading, listing, cancelling, deleting, counting.
#include <nlohmann/json.hpp>

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

namespace {

#define ALA_PG_JOB_COLUMNS                                                 \
  "id, name, status, config, " ALA_PG_TIME("created_at") ", " ALA_PG_TIME( \
      "started_at") ", " ALA_PG_TIME("finished_at") ", error, study_id, study_job"

}  // namespace

std::int64_t PostgresStore::Session::insert_job(pqxx::transaction_base& tx, const JobConfig& config,
                                                const std::string& canonical,
                                                std::optional<std::int64_t> study_id,
                                                std::optional<int> study_job) {
  std::string seed_array = "{";
  for (int r = 0; r < config.runs; ++r) {
    if (r > 0) seed_array += ',';
    seed_array += text(std::int64_t(run_seed(config, r)));
  }
  seed_array += '}';
  const std::int64_t id =
      tx.exec_params1(
            "INSERT INTO jobs (name, status, config, stop_when_solved, study_id, "
            "study_job) VALUES ($1, 'queued', $2, $3, $4, $5) RETURNING id",
            config.name, canonical, scheduling_unit(config.stop_when_solved),
            Nullable(study_id).get(), Nullable(study_job).get())[0]
          .as<std::int64_t>();
  tx.exec_params(
      "INSERT INTO runs (job_id, run, seed, status) "
      "SELECT $1, n - 1, s, 'queued' "
      "FROM unnest($2::bigint[]) WITH ORDINALITY AS t(s, n)",
      id, seed_array);
  // A new job: no other transaction sees it yet, so no event lock is needed.
  for (const JobEvent& e : lifecycle::submitted(id)) add_event(tx, id, e);
  return id;
}

SubmitResult PostgresStore::Session::submit(const JobConfigPtr& config_ptr,
                                            const std::optional<std::string>& idempotency_key) {
  const JobConfig& config = *config_ptr;
  const std::string canonical = job_config_to_json(config).dump();
  // Two nodes may take the same new key at once: the loser's insert violates the key's
  // uniqueness, and its second round finds the winner's job.
  for (int round = 0;; ++round) {
    try {
      std::int64_t id = 0;
      bool created = false;
      std::optional<std::string> response;
      {
        pqxx::work tx(conn_);
        if (idempotency_key) {
          if (auto seen = job_for_key(tx, *idempotency_key, canonical)) {
            id = seen->id;
            response = std::move(seen->response);
          }
        }
        if (id == 0) {
          id = insert_job(tx, config, canonical, std::nullopt, std::nullopt);
          if (idempotency_key) insert_key(tx, *idempotency_key, canonical, id);
          created = true;
        }
        tx.commit();
      }
      if (created) configs_.put(id, config_ptr);
      return {*job(id), created, std::move(response)};
    } catch (const pqxx::unique_violation&) {
      if (round > 0 || !idempotency_key) throw;
    }
  }
}

JobSummary PostgresStore::Session::load_job(pqxx::transaction_base& tx, std::int64_t id) {
  const pqxx::result r =
      tx.exec_params("SELECT " ALA_PG_JOB_COLUMNS " FROM jobs WHERE id = $1", id);
  const pqxx::row row = r.at(0);
  JobSummary j;
  j.id = row[0].as<std::int64_t>();
  j.name = row[1].as<std::string>();
  j.status = status_field(row[2]);
  j.config = configs_.get(j.id, row[3].as<std::string>());
  j.created_at = row[4].as<std::string>();
  j.started_at = opt_text(row[5]);
  j.finished_at = opt_text(row[6]);
  j.error = opt_text(row[7]);
  if (auto study = opt_int64(row[8])) j.study = job_study_ref(tx, *study, row[9].as<int>());
  j.runs = load_runs(tx, j.id);
  if (j.status == Status::queued)
    j.queue_position =
        tx.exec_params1(
              "SELECT count(DISTINCT job_id) FROM runs WHERE status = 'queued' AND job_id < $1",
              id)[0]
            .as<std::int64_t>() +
        1;
  lifecycle::summarise_best(j);
  return j;
}

std::vector<RunSummary> PostgresStore::Session::load_runs(pqxx::transaction_base& tx,
                                                          std::int64_t job) {
  const pqxx::result r = tx.exec_params(
      "SELECT run, seed, status, generation, best_fitness, last_mean, solved, " ALA_PG_TIME(
          "started_at") ", " ALA_PG_TIME("finished_at") ", "
      "extract(epoch FROM coalesce(finished_at, clock_timestamp()) - started_at)::float8 * 1000 "
      "FROM runs WHERE job_id = $1 ORDER BY run",
      job);
  std::vector<RunSummary> runs;
  for (const pqxx::row& row : r) {
    RunSummary s;
    s.run = row[0].as<int>();
    s.seed = std::uint64_t(row[1].as<std::int64_t>());
    s.status = status_field(row[2]);
    s.generation = row[3].as<int>();
    if (auto b = opt_int64(row[4])) s.best = int(*b);
    s.mean = opt_real(row[5]);
    s.solved = row[6].as<bool>();
    s.started_at = opt_text(row[7]);
    s.finished_at = opt_text(row[8]);
    s.wall_ms = opt_real(row[9]);
    runs.push_back(s);
  }
  return runs;
}

std::optional<JobSummary> PostgresStore::Session::job(std::int64_t id) {
  ReadTx tx(conn_);
  if (tx.exec_params("SELECT 1 FROM jobs WHERE id = $1", id).empty()) return std::nullopt;
  return load_job(tx, id);
}

std::vector<JobSummary> PostgresStore::Session::jobs(const JobFilter& filter, int limit,
                                                     std::optional<std::int64_t> before) {
  ReadTx tx(conn_);
  // A tag is a member of the configuration's "tags" list (absent when it has none).
  const pqxx::result ids = tx.exec_params(
      "SELECT id FROM jobs WHERE ($1::text IS NULL OR status = $1) "
      "AND ($2::bigint IS NULL OR id < $2) AND ($4::text IS NULL OR name = $4) "
      "AND ($5::bigint IS NULL OR study_id = $5) "
      "AND ($6::text IS NULL OR (config::jsonb -> 'tags') ? $6) ORDER BY id DESC LIMIT $3",
      filter.status ? to_string(*filter.status) : static_cast<const char*>(nullptr),
      Nullable(before).get(), limit, Nullable(filter.name).get(), Nullable(filter.study).get(),
      Nullable(filter.tag).get());
  std::vector<JobSummary> result;
  for (const pqxx::row& row : ids) result.push_back(load_job(tx, row[0].as<std::int64_t>()));
  return result;
}

CancelResult PostgresStore::Session::cancel(std::int64_t job) {
  pqxx::work tx(conn_);
  const CancelResult result = cancel_in_transaction(tx, job);
  if (result == CancelResult::cancelled) tx.commit();
  return result;
}

CancelResult PostgresStore::Session::cancel_in_transaction(pqxx::transaction_base& tx,
                                                           std::int64_t job) {
  lock_all_runs(tx, job);
  lock_job_events(tx, job);
  const pqxx::result s = tx.exec_params("SELECT status FROM jobs WHERE id = $1 FOR UPDATE", job);
  if (auto refused = lifecycle::cancel_refused(s.empty() ? std::nullopt
                                                         : std::optional(status_field(s[0][0]))))
    return *refused;
  // The schema's trigger tells every node (ala_cancel), whose workers stop the job's runs.
  tx.exec_params("UPDATE jobs SET status = 'cancelled' WHERE id = $1", job);
  const pqxx::result queued = tx.exec_params(
      "SELECT run, generation FROM runs WHERE job_id = $1 AND status = 'queued' ORDER BY run", job);
  std::vector<lifecycle::RunAt> runs;
  for (const pqxx::row& row : queued) runs.push_back({row[0].as<int>(), row[1].as<int>()});
  for (const lifecycle::RunAt& r : runs) set_run_status(tx, job, r.run, Status::cancelled);
  for (const JobEvent& e : lifecycle::cancelled(job, runs)) add_event(tx, job, e);
  if (!finish_job_if_done(tx, job)) add_event(tx, job, lifecycle::cancel_without_end(job));
  return CancelResult::cancelled;
}

DeleteResult PostgresStore::Session::remove(std::int64_t job) {
  pqxx::work tx(conn_);
  lock_all_runs(tx, job);
  lock_job_events(tx, job);
  const pqxx::result s = tx.exec_params(
      "SELECT j.status, (SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = "
      "'running') FROM jobs j WHERE j.id = $1 FOR UPDATE",
      job);
  if (auto refused =
          lifecycle::delete_refused(s.empty() ? std::nullopt : std::optional(status_field(s[0][0])),
                                    s.empty() ? 0 : s[0][1].as<std::int64_t>()))
    return *refused;
  tx.exec_params("DELETE FROM jobs WHERE id = $1", job);
  tx.commit();
  configs_.forget(job);
  return DeleteResult::deleted;
}

ExtendResult PostgresStore::Session::extend(std::int64_t job, const JobConfigPtr& config) {
  pqxx::work tx(conn_);
  lock_all_runs(tx, job);
  lock_job_events(tx, job);
  const pqxx::result row =
      tx.exec_params("SELECT status, config FROM jobs WHERE id = $1 FOR UPDATE", job);
  if (row.empty()) return *lifecycle::extend_refused(std::nullopt, 0);
  const Status status = status_field(row[0][0]);
  const JobConfigPtr before = configs_.get(job, row[0][1].as<std::string>());
  const pqxx::result runs = tx.exec_params(
      "SELECT run, status, generation, solved FROM runs WHERE job_id = $1 ORDER BY run", job);
  std::vector<lifecycle::RunAt> going_on;
  std::int64_t open = 0;
  for (const pqxx::row& r : runs) {
    const Status run_status = status_field(r[1]);
    open += !is_terminal(run_status);
    if (lifecycle::extends_run(run_status, r[2].as<int>(), r[3].as<bool>(), *before))
      going_on.push_back({r[0].as<int>(), r[2].as<int>()});
  }
  if (auto refused = lifecycle::extend_refused(status, open)) return *refused;
  if (!lifecycle::extends_job(*before, going_on.size(), runs.size())) return ExtendResult::solved;
  tx.exec_params("UPDATE jobs SET status = 'queued', config = $2, finished_at = NULL WHERE id = $1",
                 job, job_config_to_json(*config).dump());
  for (const lifecycle::RunAt& r : going_on) set_run_status(tx, job, r.run, Status::queued);
  for (const JobEvent& e : lifecycle::extended(job, going_on)) add_event(tx, job, e);
  tx.commit();
  configs_.put(job, config);
  return ExtendResult::extended;
}

bool PostgresStore::Session::job_exists(std::int64_t id) {
  pqxx::nontransaction tx(conn_);
  return !tx.exec_params("SELECT 1 FROM jobs WHERE id = $1", id).empty();
}

StoreCounts PostgresStore::Session::counts() {
  ReadTx tx(conn_);
  StoreCounts c;
  for (int i = 0; i < 5; ++i) c.jobs_by_status.emplace_back(Status(i), 0);
  for (const pqxx::row& row : tx.exec("SELECT status, count(*) FROM jobs GROUP BY status"))
    c.jobs_by_status[std::size_t(status_field(row[0]))].second = row[1].as<std::int64_t>();
  for (const pqxx::row& row :
       tx.exec("SELECT status, count(*) FROM runs WHERE status IN ('queued', 'running') "
               "GROUP BY status"))
    (status_field(row[0]) == Status::queued ? c.runs_queued : c.runs_running) =
        row[1].as<std::int64_t>();
  return c;
}

}  // namespace ala::daemon

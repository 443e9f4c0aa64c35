#include "daemon/store/postgres/postgres_store.hpp"

#include <algorithm>

#include <charconv>
#include <cstring>
#include <random>

#include <nlohmann/json.hpp>
#include <pqxx/pqxx>
#include <unistd.h>

namespace ala::daemon {
namespace {

// Timestamps: written with the database's clock to the millisecond, read as SQLite's store
// writes them (UTC, ISO-8601, milliseconds).
#define ALA_PG_NOW "date_trunc('milliseconds', now())"
#define ALA_PG_TIME(column) \
  "to_char(" column " AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')"
#define ALA_PG_JOB_COLUMNS                                                                     \
  "id, name, status, config, " ALA_PG_TIME("created_at") ", " ALA_PG_TIME("started_at") ", " \
  ALA_PG_TIME("finished_at") ", error"

// Numbers go to and from the server as text written and read here, never by libpqxx's stream
// conversions: std::to_chars and std::from_chars give every double back bit for bit.
std::string text(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}
std::string text(std::int64_t v) { return std::to_string(v); }
std::string text(int v) { return std::to_string(v); }

// A parameter that may be SQL NULL (libpqxx 6 passes a null `const char*` as NULL).
class Nullable {
 public:
  template <class T>
  Nullable(const std::optional<T>& v) {  // NOLINT: implicit on purpose
    if (v) value_ = text(*v);
  }
  Nullable(const std::optional<std::string>& v) : value_(v) {}  // NOLINT
  const char* get() const { return value_ ? value_->c_str() : nullptr; }

 private:
  std::optional<std::string> value_;
};

double real(const pqxx::field& f) {
  double v = 0;
  const char* s = f.c_str();
  const auto [end, ec] = std::from_chars(s, s + std::strlen(s), v);
  if (ec != std::errc()) throw std::runtime_error(std::string("not a number in the database: ") + s);
  return v;
}
std::optional<double> opt_real(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return real(f);
}
std::optional<std::string> opt_text(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return f.as<std::string>();
}
std::optional<std::int64_t> opt_int64(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return f.as<std::int64_t>();
}

Status status_field(const pqxx::field& f) {
  auto status = status_from_string(f.c_str());
  if (!status) throw std::runtime_error(std::string("unknown status in the database: ") + f.c_str());
  return *status;
}

pqxx::binarystring bytes(std::span<const std::uint8_t> data) {
  return pqxx::binarystring(data.data(), data.size());
}

std::vector<std::uint8_t> bytes_from(const pqxx::field& f) {
  const pqxx::binarystring b(f);
  return std::vector<std::uint8_t>(b.data(), b.data() + b.size());
}

pqxx::binarystring genes_bytes(const std::vector<double>& genes) {
  return pqxx::binarystring(genes.data(), genes.size() * sizeof(double));
}

std::vector<double> genes_from(const pqxx::field& f) {
  const pqxx::binarystring b(f);
  std::vector<double> genes(b.size() / sizeof(double));
  if (!genes.empty()) std::memcpy(genes.data(), b.data(), genes.size() * sizeof(double));
  return genes;
}

// A PostgreSQL array literal of integers: {1,2,3}.
std::string int_array(std::span<const int> values) {
  std::string s = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(values[i]);
  }
  return s + "}";
}

// The job's advisory lock: held by every transaction that adds events to the job.
void lock_job_events(pqxx::transaction_base& tx, std::int64_t job) {
  tx.exec_params("SELECT pg_advisory_xact_lock($1)", job);
}

// Row locks on all of a job's runs, in run order: the first lock of cancel and delete.
void lock_all_runs(pqxx::transaction_base& tx, std::int64_t job) {
  tx.exec_params("SELECT run FROM runs WHERE job_id = $1 ORDER BY run FOR UPDATE", job);
}

// A stats row from column `first` on, in the order of the stats table.
GenerationStats stats_from(const pqxx::row& row, int first) {
  GenerationStats g;
  g.run = row[first].as<int>();
  g.generation = row[first + 1].as<int>();
  g.best = row[first + 2].as<int>();
  g.mean = real(row[first + 3]);
  g.min = row[first + 4].as<int>();
  g.median = real(row[first + 5]);
  g.std = real(row[first + 6]);
  g.solved = row[first + 7].as<int>();
  g.agent_steps = std::uint64_t(row[first + 8].as<std::int64_t>());
  g.elapsed_ms = real(row[first + 9]);
  return g;
}

using ReadTx = pqxx::transaction<pqxx::isolation_level::repeatable_read,
                                 pqxx::readwrite_policy::read_only>;

}  // namespace

std::string make_node_id() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  std::random_device random;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "%08x", unsigned(random()));
  return std::string(host) + ":" + std::to_string(::getpid()) + ":" + suffix;
}

// One connection and the store's SQL. Not thread-safe: used by one call at a time.
class PostgresStore::Session {
 public:
  Session(const PostgresNode& node, ConfigCache& configs);

  SubmitResult submit(const JobConfigPtr& config, const std::optional<std::string>& key);
  std::optional<JobSummary> job(std::int64_t id);
  std::vector<JobSummary> jobs(std::optional<Status> status, int limit,
                               std::optional<std::int64_t> before);
  std::optional<std::vector<GenerationStats>> stats(std::int64_t job, std::optional<int> run,
                                                    std::optional<int> after, int limit);
  std::optional<StoredGenome> best(std::int64_t job, std::optional<int> run);
  CancelResult cancel(std::int64_t job);
  DeleteResult remove(std::int64_t job);
  void keep_response(const std::string& idempotency_key, const std::string& body);
  bool job_exists(std::int64_t job);
  std::vector<JobEvent> events(std::int64_t job, std::int64_t after_id, int limit);
  StoreCounts counts();
  int requeue_interrupted();
  std::optional<WorkUnit> claim();
  std::optional<Checkpoint> checkpoint(std::int64_t job, int run);
  void rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best);
  bool record(const WorkUnit& unit, std::span<const RunProgress> progress);
  void fail(const WorkUnit& unit, const std::string& message);
  int renew_leases();
  bool usable() { return conn_.is_open(); }

 private:
  JobSummary load_job(pqxx::transaction_base& tx, std::int64_t id);
  std::vector<RunSummary> load_runs(pqxx::transaction_base& tx, std::int64_t job);
  void fence(pqxx::transaction_base& tx, const WorkUnit& unit, const std::vector<int>& runs);
  void add_event(pqxx::transaction_base& tx, std::int64_t job, const JobEvent& e);
  void set_run_status(pqxx::transaction_base& tx, std::int64_t job, int run, Status s);
  bool finish_job_if_done(pqxx::transaction_base& tx, std::int64_t job);

  const PostgresNode& node_;
  ConfigCache& configs_;
  pqxx::connection conn_;
};

PostgresStore::Session::Session(const PostgresNode& node, ConfigCache& configs)
    : node_(node), configs_(configs), conn_(node.url) {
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

// ---------------------------------------------------------------------------------------------
// The API's side

SubmitResult PostgresStore::Session::submit(const JobConfigPtr& config_ptr,
                                            const std::optional<std::string>& idempotency_key) {
  const JobConfig& config = *config_ptr;
  const std::string canonical = job_config_to_json(config).dump();
  std::string seed_array = "{";
  for (int r = 0; r < config.runs; ++r) {
    if (r > 0) seed_array += ',';
    seed_array += text(std::int64_t(run_seed(config, r)));
  }
  seed_array += '}';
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
          // Expired keys go first, as in the SQLite store.
          tx.exec_params("DELETE FROM idempotency_keys WHERE created_at < now() - $1 * interval "
                         "'1 second'",
                         kIdempotencyKeyTtlSeconds);
          const pqxx::result seen = tx.exec_params(
              "SELECT config, job_id, response FROM idempotency_keys WHERE key = $1",
              *idempotency_key);
          if (!seen.empty()) {
            if (seen[0][0].as<std::string>() != canonical)
              throw IdempotencyConflict("Idempotency-Key was already used for a different job "
                                        "configuration");
            id = seen[0][1].as<std::int64_t>();
            if (!seen[0][2].is_null()) response = seen[0][2].as<std::string>();
          }
        }
        if (id == 0) {
          id = tx.exec_params1("INSERT INTO jobs (name, status, config, stop_when_solved) "
                               "VALUES ($1, 'queued', $2, $3) RETURNING id",
                               config.name, canonical, to_string(config.stop_when_solved))[0]
                   .as<std::int64_t>();
          tx.exec_params("INSERT INTO runs (job_id, run, seed, status) "
                         "SELECT $1, n - 1, s, 'queued' "
                         "FROM unnest($2::bigint[]) WITH ORDINALITY AS t(s, n)",
                         id, seed_array);
          if (idempotency_key)
            tx.exec_params("INSERT INTO idempotency_keys (key, config, job_id) VALUES ($1, $2, $3)",
                           *idempotency_key, canonical, id);
          // A new job: no other transaction sees it yet, so no event lock is needed.
          add_event(tx, id, job_status_event(id, Status::queued));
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
  j.runs = load_runs(tx, j.id);
  if (j.status == Status::queued)
    j.queue_position =
        tx.exec_params1(
              "SELECT count(DISTINCT job_id) FROM runs WHERE status = 'queued' AND job_id < $1", id)[0]
            .as<std::int64_t>() +
        1;
  for (const RunSummary& run : j.runs) {
    if (run.best && (!j.best || *run.best > *j.best)) {
      j.best = run.best;
      j.best_run = run.run;
    }
  }
  return j;
}

std::vector<RunSummary> PostgresStore::Session::load_runs(pqxx::transaction_base& tx, std::int64_t job) {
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

void PostgresStore::Session::keep_response(const std::string& idempotency_key,
                                           const std::string& body) {
  pqxx::work tx(conn_);
  tx.exec_params("UPDATE idempotency_keys SET response = $1 WHERE key = $2", body,
                 idempotency_key);
  tx.commit();
}

bool PostgresStore::Session::job_exists(std::int64_t id) {
  pqxx::nontransaction tx(conn_);
  return !tx.exec_params("SELECT 1 FROM jobs WHERE id = $1", id).empty();
}

std::vector<JobSummary> PostgresStore::Session::jobs(std::optional<Status> status, int limit,
                                            std::optional<std::int64_t> before) {
  ReadTx tx(conn_);
  const pqxx::result ids = tx.exec_params(
      "SELECT id FROM jobs WHERE ($1::text IS NULL OR status = $1) "
      "AND ($2::bigint IS NULL OR id < $2) ORDER BY id DESC LIMIT $3",
      status ? to_string(*status) : static_cast<const char*>(nullptr),
      Nullable(before).get(), limit);
  std::vector<JobSummary> result;
  for (const pqxx::row& row : ids) result.push_back(load_job(tx, row[0].as<std::int64_t>()));
  return result;
}

std::optional<std::vector<GenerationStats>> PostgresStore::Session::stats(std::int64_t job,
                                                                 std::optional<int> run,
                                                                 std::optional<int> after,
                                                                 int limit) {
  ReadTx tx(conn_);
  if (tx.exec_params("SELECT 1 FROM jobs WHERE id = $1", job).empty()) return std::nullopt;
  const pqxx::result r = tx.exec_params(
      "SELECT run, generation, best, mean, min, median, std, solved, agent_steps, elapsed_ms "
      "FROM stats WHERE job_id = $1 AND ($2::int IS NULL OR run = $2) "
      "AND ($3::int IS NULL OR generation > $3) ORDER BY run, generation LIMIT $4",
      job, Nullable(run).get(), Nullable(after).get(), limit);
  std::vector<GenerationStats> result;
  result.reserve(r.size());
  for (const pqxx::row& row : r) result.push_back(stats_from(row, 0));
  return result;
}

std::optional<StoredGenome> PostgresStore::Session::best(std::int64_t job, std::optional<int> run) {
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT r.run, r.best_fitness, r.best_generation, r.best_genes, j.config "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.job_id = $1 AND r.best_genes IS NOT NULL AND ($2::int IS NULL OR r.run = $2) "
      "ORDER BY r.best_fitness DESC, r.run ASC LIMIT 1",
      job, Nullable(run).get());
  if (r.empty()) return std::nullopt;
  StoredGenome g;
  g.run = r[0][0].as<int>();
  g.fitness = r[0][1].as<int>();
  g.generation = r[0][2].as<int>();
  g.genes = genes_from(r[0][3]);
  g.config = configs_.get(job, r[0][4].as<std::string>());
  return g;
}

CancelResult PostgresStore::Session::cancel(std::int64_t job) {
  pqxx::work tx(conn_);
  lock_all_runs(tx, job);
  lock_job_events(tx, job);
  const pqxx::result s = tx.exec_params("SELECT status FROM jobs WHERE id = $1 FOR UPDATE", job);
  if (s.empty()) return CancelResult::not_found;
  const Status status = status_field(s[0][0]);
  if (status == Status::cancelled) return CancelResult::already_cancelled;
  if (is_terminal(status)) return CancelResult::finished;
  tx.exec_params("UPDATE jobs SET status = 'cancelled' WHERE id = $1", job);
  const pqxx::result queued = tx.exec_params(
      "SELECT run, generation FROM runs WHERE job_id = $1 AND status = 'queued' ORDER BY run", job);
  for (const pqxx::row& row : queued) {
    const int run = row[0].as<int>();
    set_run_status(tx, job, run, Status::cancelled);
    add_event(tx, job, run_status_event(job, run, Status::cancelled, row[1].as<int>()));
  }
  if (!finish_job_if_done(tx, job)) add_event(tx, job, job_status_event(job, Status::cancelled));
  tx.commit();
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
  if (s.empty()) return DeleteResult::not_found;
  if (status_field(s[0][0]) == Status::running || s[0][1].as<std::int64_t>() > 0)
    return DeleteResult::running;
  tx.exec_params("DELETE FROM jobs WHERE id = $1", job);
  tx.commit();
  configs_.forget(job);
  return DeleteResult::deleted;
}

std::vector<JobEvent> PostgresStore::Session::events(std::int64_t job, std::int64_t after_id, int limit) {
  // A generation event's payload is its stats row (stored once); other events keep theirs.
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT e.id, e.kind, e.data, s.run, s.generation, s.best, s.mean, s.min, s.median, s.std, "
      "s.solved, s.agent_steps, s.elapsed_ms, e.run, e.generation "
      "FROM events e LEFT JOIN stats s ON e.data IS NULL AND s.job_id = e.job_id "
      "AND s.run = e.run AND s.generation = e.generation "
      "WHERE e.job_id = $1 AND e.id > $2 ORDER BY e.id LIMIT $3",
      job, after_id, limit);
  std::vector<JobEvent> result;
  result.reserve(r.size());
  for (const pqxx::row& row : r) {
    const auto kind = event_kind_from_string(row[1].c_str());
    if (!kind) throw std::runtime_error(std::string("unknown event kind in the database: ") + row[1].c_str());
    JobEvent e;
    if (!row[2].is_null()) {
      e.kind = *kind;
      e.data = row[2].as<std::string>();
      if (auto run = opt_int64(row[13])) e.run = int(*run);
      if (auto generation = opt_int64(row[14])) e.generation = int(*generation);
    } else {
      if (row[3].is_null())
        throw std::runtime_error("event " + row[0].as<std::string>() +
                                 " has neither a payload nor statistics");
      e = generation_event(stats_from(row, 3));
    }
    e.id = row[0].as<std::int64_t>();
    result.push_back(std::move(e));
  }
  return result;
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

// ---------------------------------------------------------------------------------------------
// The scheduler's side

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
  // The one place that decides how a job's runs are worked on.
  if (unit.config->stop_when_solved == StopWhenSolved::job) {
    // A lockstep job is claimed whole: every open run, each free, or none.
    const pqxx::result open = tx.exec_params(
        "SELECT run, status = 'queued' OR lease_expires_at < now() FROM runs "
        "WHERE job_id = $1 AND status IN ('queued', 'running') ORDER BY run FOR UPDATE SKIP LOCKED",
        unit.job_id);
    const auto all = tx.exec_params1(
        "SELECT count(*) FROM runs WHERE job_id = $1 AND status IN ('queued', 'running')",
        unit.job_id)[0].as<std::size_t>();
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
  unit.attempt = tx.exec_params1("SELECT max(attempt) + 1 FROM runs WHERE job_id = $1 AND "
                                 "run = ANY($2::int[])",
                                 unit.job_id, runs)[0]
                     .as<int>();
  const pqxx::result claimed = tx.exec_params(
      "UPDATE runs SET status = 'running', started_at = coalesce(started_at, " ALA_PG_NOW "), "
      "attempt = $3, lease_owner = $4, lease_expires_at = now() + $5 * interval '1 millisecond' "
      "WHERE job_id = $1 AND run = ANY($2::int[]) RETURNING run, generation",
      unit.job_id, runs, unit.attempt, node_.id, std::int64_t(node_.lease.count()));
  std::vector<std::pair<int, int>> generations;
  for (const pqxx::row& row : claimed) generations.emplace_back(row[0].as<int>(), row[1].as<int>());
  std::sort(generations.begin(), generations.end());
  for (auto [run, generation] : generations)
    add_event(tx, unit.job_id, run_status_event(unit.job_id, run, Status::running, generation));
  const pqxx::result started = tx.exec_params(
      "UPDATE jobs SET status = 'running', started_at = " ALA_PG_NOW
      " WHERE id = $1 AND status = 'queued' RETURNING id",
      unit.job_id);
  if (!started.empty())
    add_event(tx, unit.job_id, job_status_event(unit.job_id, Status::running));
  tx.commit();
  return unit;
}

std::optional<Checkpoint> PostgresStore::Session::checkpoint(std::int64_t job, int run) {
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT generation, data FROM checkpoints WHERE job_id = $1 AND run = $2", job, run);
  if (r.empty()) return std::nullopt;
  return Checkpoint{r[0][0].as<int>(), bytes_from(r[0][1])};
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

void PostgresStore::Session::rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) {
  const std::int64_t job = unit.job_id;
  pqxx::work tx(conn_);
  fence(tx, unit, {run});
  lock_job_events(tx, job);
  tx.exec_params("DELETE FROM stats WHERE job_id = $1 AND run = $2 AND generation > $3", job, run,
                 generation);
  tx.exec_params("DELETE FROM events WHERE job_id = $1 AND run = $2 AND generation > $3 "
                 "AND kind = 'generation'",
                 job, run, generation);
  const bool known = best.fitness != kUnknownFitness && !best.genes.empty();
  const std::string set_last_mean =
      "last_mean = (SELECT mean FROM stats WHERE job_id = $1 AND run = $2 AND generation = $3)";
  if (known)
    tx.exec_params("UPDATE runs SET generation = $3, solved = false, best_fitness = $4, "
                   "best_generation = $5, best_genes = $6, " +
                       set_last_mean + " WHERE job_id = $1 AND run = $2",
                   job, run, generation, best.fitness, best.generation, genes_bytes(best.genes));
  else
    tx.exec_params("UPDATE runs SET generation = $3, solved = false, best_fitness = NULL, "
                   "best_generation = NULL, best_genes = NULL, " +
                       set_last_mean + " WHERE job_id = $1 AND run = $2",
                   job, run, generation);
  tx.commit();
}

bool PostgresStore::Session::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  const std::int64_t job = unit.job_id;
  std::vector<int> runs;
  for (const RunProgress& p : progress) runs.push_back(p.run);
  std::sort(runs.begin(), runs.end());
  pqxx::work tx(conn_);
  fence(tx, unit, runs);
  lock_job_events(tx, job);
  bool released_terminal = false;
  for (const RunProgress& p : progress) {
    // Round trips are the cost of a write: one statement stores every generation of the batch
    // and its event (in generation order, so that event ids follow generations), one updates
    // the run.
    if (!p.stats.empty()) {
      std::string columns[9];
      for (std::string& c : columns) c.push_back('{');
      for (std::size_t i = 0; i < p.stats.size(); ++i) {
        const GenerationStats& g = p.stats[i];
        const std::string values[9] = {
            text(g.generation), text(g.best), text(g.mean), text(g.min), text(g.median),
            text(g.std), text(g.solved), text(std::int64_t(g.agent_steps)), text(g.elapsed_ms)};
        for (int c = 0; c < 9; ++c) {
          if (i) columns[c] += ',';
          columns[c] += values[c];
        }
      }
      for (std::string& c : columns) c += "}";
      tx.exec_params(
          "WITH s AS (INSERT INTO stats (job_id, run, generation, best, mean, min, median, std, "
          "solved, agent_steps, elapsed_ms) "
          "SELECT $1, $2, * FROM unnest($3::int[], $4::int[], $5::float8[], $6::int[], "
          "$7::float8[], $8::float8[], $9::int[], $10::bigint[], $11::float8[]) "
          "RETURNING generation) "
          "INSERT INTO events (job_id, kind, run, generation) "
          "SELECT $1, 'generation', $2, generation FROM s ORDER BY generation",
          job, p.run, columns[0], columns[1], columns[2], columns[3], columns[4], columns[5],
          columns[6], columns[7], columns[8]);
    }
    const std::optional<int> last =
        p.stats.empty() ? std::nullopt : std::optional<int>(p.stats.back().generation);
    const std::optional<double> last_mean =
        p.stats.empty() ? std::nullopt : std::optional<double>(p.stats.back().mean);
    if (p.best)
      tx.exec_params("UPDATE runs SET generation = coalesce($3, generation), "
                     "last_mean = coalesce($4, last_mean), solved = $5, best_fitness = $6, "
                     "best_generation = $7, best_genes = $8 WHERE job_id = $1 AND run = $2",
                     job, p.run, Nullable(last).get(), Nullable(last_mean).get(), p.solved,
                     p.best->fitness, p.best->generation, genes_bytes(p.best->genes));
    else
      tx.exec_params("UPDATE runs SET generation = coalesce($3, generation), "
                     "last_mean = coalesce($4, last_mean), solved = $5 "
                     "WHERE job_id = $1 AND run = $2",
                     job, p.run, Nullable(last).get(), Nullable(last_mean).get(), p.solved);
    if (p.checkpoint)
      tx.exec_params(
          "INSERT INTO checkpoints (job_id, run, generation, data) "
          "SELECT job_id, run, generation, $3 FROM runs WHERE job_id = $1 AND run = $2 "
          "ON CONFLICT (job_id, run) DO UPDATE SET generation = excluded.generation, "
          "data = excluded.data",
          job, p.run, bytes(*p.checkpoint));
    if (p.release_as) {
      Status release = *p.release_as;
      if (release == Status::queued &&
          status_field(tx.exec_params1("SELECT status FROM jobs WHERE id = $1", job)[0]) ==
              Status::cancelled)
        release = Status::cancelled;  // a job cancelled meanwhile keeps no queued runs
      set_run_status(tx, job, p.run, release);
      const int generation =
          tx.exec_params1("SELECT generation FROM runs WHERE job_id = $1 AND run = $2", job, p.run)[0]
              .as<int>();
      add_event(tx, job, run_status_event(job, p.run, release, generation));
      released_terminal = released_terminal || is_terminal(release);
    }
  }
  const bool finished = released_terminal && finish_job_if_done(tx, job);
  tx.commit();
  return finished;
}

void PostgresStore::Session::fail(const WorkUnit& unit, const std::string& message) {
  const std::int64_t job = unit.job_id;
  std::vector<int> sorted(unit.runs.begin(), unit.runs.end());
  std::sort(sorted.begin(), sorted.end());
  pqxx::work tx(conn_);
  fence(tx, unit, sorted);
  lock_job_events(tx, job);
  for (int run : sorted) {
    set_run_status(tx, job, run, Status::failed);
    add_event(tx, job, run_failed_event(job, run, message));
  }
  tx.exec_params("UPDATE jobs SET error = coalesce(error, $2) WHERE id = $1", job, message);
  finish_job_if_done(tx, job);
  tx.commit();
}

int PostgresStore::Session::renew_leases() {
  pqxx::work tx(conn_);
  // SKIP LOCKED: a row locked now is being written by this node's own worker, whose write
  // extends the lease anyway; waiting for it could only deadlock with a cancel.
  const pqxx::result r = tx.exec_params(
      "WITH mine AS (SELECT job_id, run FROM runs WHERE lease_owner = $1 AND status = 'running' "
      "ORDER BY job_id, run FOR UPDATE SKIP LOCKED) "
      "UPDATE runs r SET lease_expires_at = now() + $2 * interval '1 millisecond' FROM mine "
      "WHERE r.job_id = mine.job_id AND r.run = mine.run",
      node_.id, std::int64_t(node_.lease.count()));
  tx.commit();
  return int(r.affected_rows());
}

// ---------------------------------------------------------------------------------------------
// Helpers; each runs inside the caller's transaction.

void PostgresStore::Session::add_event(pqxx::transaction_base& tx, std::int64_t job,
                                       const JobEvent& e) {
  // A generation event's payload is the stats row written beside it: not stored twice.
  const std::optional<std::string> data =
      e.kind == EventKind::generation ? std::nullopt : std::optional<std::string>(e.data);
  tx.exec_params("INSERT INTO events (job_id, kind, run, generation, data) "
                 "VALUES ($1, $2, $3, $4, $5)",
                 job, to_string(e.kind), Nullable(e.run).get(), Nullable(e.generation).get(),
                 Nullable(data).get());
}

void PostgresStore::Session::set_run_status(pqxx::transaction_base& tx, std::int64_t job, int run,
                                   Status s) {
  // Only `running` holds a lease; a run let go has none.
  tx.exec_params("UPDATE runs SET status = $3, lease_owner = NULL, lease_expires_at = NULL, "
                 "finished_at = CASE WHEN $4 THEN " ALA_PG_NOW " ELSE NULL END "
                 "WHERE job_id = $1 AND run = $2",
                 job, run, to_string(s), is_terminal(s));
  // A finished run is never resumed: its checkpoint is dead weight.
  if (is_terminal(s))
    tx.exec_params("DELETE FROM checkpoints WHERE job_id = $1 AND run = $2", job, run);
}

bool PostgresStore::Session::finish_job_if_done(pqxx::transaction_base& tx, std::int64_t job) {
  const pqxx::result s = tx.exec_params(
      "SELECT j.status, j.finished_at IS NOT NULL, "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status IN ('queued', 'running')), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'cancelled'), "
      "(SELECT count(*) FROM runs r WHERE r.job_id = j.id AND r.status = 'failed'), "
      "(SELECT max(best_fitness) FROM runs r WHERE r.job_id = j.id) "
      "FROM jobs j WHERE j.id = $1",
      job);
  if (s.empty() || s[0][1].as<bool>() || s[0][2].as<std::int64_t>() != 0) return false;
  Status final = Status::completed;
  if (status_field(s[0][0]) == Status::cancelled || s[0][3].as<std::int64_t>() > 0)
    final = Status::cancelled;
  else if (s[0][4].as<std::int64_t>() > 0)
    final = Status::failed;
  const std::optional<std::int64_t> best = opt_int64(s[0][5]);
  tx.exec_params("UPDATE jobs SET status = $2, finished_at = " ALA_PG_NOW " WHERE id = $1", job,
                 to_string(final));
  add_event(tx, job, job_status_event(job, final));
  add_event(tx, job, end_event(job, final, best ? std::optional<int>(int(*best)) : std::nullopt));
  return true;
}

// ---------------------------------------------------------------------------------------------

class PostgresStore::Borrowed {
 public:
  Borrowed(PostgresStore& store, std::unique_ptr<Session> s) : store_(store), s_(std::move(s)) {}
  ~Borrowed() {
    if (s_) store_.put_back(std::move(s_));
  }
  Borrowed(const Borrowed&) = delete;
  Borrowed& operator=(const Borrowed&) = delete;
  Session* operator->() { return s_.get(); }
  Session& operator*() { return *s_; }
  void discard() { s_.reset(); }

 private:
  PostgresStore& store_;
  std::unique_ptr<Session> s_;
};

PostgresStore::PostgresStore(PostgresNode node) : node_(std::move(node)) {
  put_back(std::make_unique<Session>(node_, configs_));  // connects once, up front
}

PostgresStore::~PostgresStore() = default;

PostgresStore::Borrowed PostgresStore::borrow() {
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      auto s = std::move(idle_.back());
      idle_.pop_back();
      return Borrowed(*this, std::move(s));
    }
  }
  return Borrowed(*this, std::make_unique<Session>(node_, configs_));
}

void PostgresStore::put_back(std::unique_ptr<Session> s) {
  // A session whose connection broke (the server restarted, the network went) is dropped; the
  // next call opens a new one.
  if (!s || !s->usable()) return;
  std::lock_guard lock(mutex_);
  idle_.push_back(std::move(s));
}

template <class Call>
auto PostgresStore::with_session(Call call) {
  Borrowed session = borrow();
  try {
    return call(*session);
  } catch (const pqxx::broken_connection& e) {
    session.discard();
    throw StoreUnavailable(std::string("the database connection broke: ") + e.what());
  } catch (const pqxx::sql_error& e) {
    // Class 08: connection exceptions; 57P: the server is shutting down or restarting;
    // 25P03: ended by idle_in_transaction_session_timeout (this node stalled mid-transaction).
    const std::string state = e.sqlstate();
    if (state.starts_with("08") || state.starts_with("57P") || state == "25P03") {
      session.discard();
      throw StoreUnavailable(std::string("the database is unavailable: ") + e.what());
    }
    throw;
  }
}

SubmitResult PostgresStore::submit(JobConfigPtr config,
                                   const std::optional<std::string>& idempotency_key) {
  return with_session([&](Session& s) { return s.submit(config, idempotency_key); });
}
std::optional<JobSummary> PostgresStore::job(std::int64_t id) {
  return with_session([&](Session& s) { return s.job(id); });
}
std::vector<JobSummary> PostgresStore::jobs(std::optional<Status> status, int limit,
                                            std::optional<std::int64_t> before) {
  return with_session([&](Session& s) { return s.jobs(status, limit, before); });
}
std::optional<std::vector<GenerationStats>> PostgresStore::stats(std::int64_t job,
                                                                 std::optional<int> run,
                                                                 std::optional<int> after,
                                                                 int limit) {
  return with_session([&](Session& s) { return s.stats(job, run, after, limit); });
}
std::optional<StoredGenome> PostgresStore::best(std::int64_t job, std::optional<int> run) {
  return with_session([&](Session& s) { return s.best(job, run); });
}
CancelResult PostgresStore::cancel(std::int64_t job) {
  return with_session([&](Session& s) { return s.cancel(job); });
}
DeleteResult PostgresStore::remove(std::int64_t job) {
  return with_session([&](Session& s) { return s.remove(job); });
}
void PostgresStore::keep_response(const std::string& idempotency_key, const std::string& body) {
  with_session([&](Session& s) { s.keep_response(idempotency_key, body); });
}
bool PostgresStore::job_exists(std::int64_t job) {
  return with_session([&](Session& s) { return s.job_exists(job); });
}
std::vector<JobEvent> PostgresStore::events(std::int64_t job, std::int64_t after_id, int limit) {
  return with_session([&](Session& s) { return s.events(job, after_id, limit); });
}
StoreCounts PostgresStore::counts() {
  return with_session([&](Session& s) { return s.counts(); });
}
int PostgresStore::requeue_interrupted() {
  return with_session([&](Session& s) { return s.requeue_interrupted(); });
}
std::optional<WorkUnit> PostgresStore::claim() {
  return with_session([&](Session& s) { return s.claim(); });
}
std::optional<Checkpoint> PostgresStore::checkpoint(const WorkUnit& unit, int run) {
  return with_session([&](Session& s) { return s.checkpoint(unit.job_id, run); });
}
void PostgresStore::rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) {
  with_session([&](Session& s) { s.rewind(unit, run, generation, best); });
}
bool PostgresStore::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  return with_session([&](Session& s) { return s.record(unit, progress); });
}
void PostgresStore::fail(const WorkUnit& unit, const std::string& message) {
  with_session([&](Session& s) { s.fail(unit, message); });
}
int PostgresStore::renew_leases() {
  return with_session([&](Session& s) { return s.renew_leases(); });
}

// Studies: not kept by this store yet (keeps_studies() is false; the API answers 501).
namespace {
[[noreturn]] void no_studies() {
  throw std::logic_error("the PostgreSQL store does not keep studies");
}
}  // namespace
StudySubmitResult PostgresStore::submit_study(StudyPtr, const std::optional<std::string>&) {
  no_studies();
}
std::optional<StudySummary> PostgresStore::study(std::int64_t) { no_studies(); }
std::vector<StudySummary> PostgresStore::studies(int, std::optional<std::int64_t>) {
  no_studies();
}
std::optional<std::vector<study::RunOutcome>> PostgresStore::study_outcomes(std::int64_t) {
  no_studies();
}
CancelResult PostgresStore::cancel_study(std::int64_t) { no_studies(); }
DeleteResult PostgresStore::delete_study(std::int64_t) { no_studies(); }

}  // namespace ala::daemon

// The store's pool of sessions and its calls, each on a borrowed session (the SQL is in the
// files postgres_session.hpp lists), and the node's id.
#include "daemon/store/postgres/postgres_store.hpp"

#include <cstdio>
#include <cstring>
#include <random>
#include <type_traits>

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <pqxx/pqxx>

#include "daemon/store/postgres/postgres_session.hpp"

namespace ala::daemon {

std::string make_node_id() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  std::random_device random;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "%08x", unsigned(random()));
  return std::string(host) + ":" + std::to_string(::getpid()) + ":" + suffix;
}

namespace {

// Class 08: connection exceptions; 57P: the server is shutting down or restarting; 25P03: ended
// by idle_in_transaction_session_timeout (this node stalled mid-transaction).
bool is_connection_error(const pqxx::sql_error& e) {
  const std::string state = e.sqlstate();
  return state.starts_with("08") || state.starts_with("57P") || state == "25P03";
}

}  // namespace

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
  put_back(std::make_unique<Session>(node_, configs_, studies_));  // connects once, up front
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
  return Borrowed(*this, std::make_unique<Session>(node_, configs_, studies_));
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
  std::string lost;
  try {
    Borrowed session = borrow();  // may connect, and fail to
    try {
      if constexpr (std::is_void_v<decltype(call(*session))>) {
        call(*session);
        note_up();
        return;
      } else {
        auto result = call(*session);
        note_up();
        return result;
      }
    } catch (const pqxx::broken_connection&) {
      session.discard();
      throw;
    } catch (const pqxx::sql_error& e) {
      if (is_connection_error(e)) session.discard();
      throw;
    }
  } catch (const pqxx::broken_connection& e) {
    lost = std::string("the database connection broke: ") + e.what();
  } catch (const pqxx::sql_error& e) {
    if (!is_connection_error(e)) throw;
    lost = std::string("the database is unavailable: ") + e.what();
  }
  // libpqxx's messages end in a line break.
  while (!lost.empty() && (lost.back() == '\n' || lost.back() == ' ')) lost.pop_back();
  note_down(lost);
  throw StoreUnavailable(lost);
}

void PostgresStore::note_down(const std::string& reason) {
  bool first = false;
  {
    std::lock_guard lock(mutex_);
    // The idle sessions are from before the outage: each would fail once more.
    idle_.clear();
    first = !outage_;
    if (first) outage_ = reason;
    down_ = true;
  }
  if (first)
    spdlog::warn(
        "database unavailable: {}; /readyz answers 503 and the runs of this node wait "
        "until it is back",
        reason);
}

void PostgresStore::note_up() {
  if (!down_.load()) return;
  {
    std::lock_guard lock(mutex_);
    if (!outage_) return;
    outage_.reset();
    down_ = false;
  }
  spdlog::info("database available again");
}

std::optional<std::string> PostgresStore::outage() const {
  if (!down_.load()) return std::nullopt;
  std::lock_guard lock(mutex_);
  return outage_;
}

void PostgresStore::hold(const WorkUnit& unit) {
  std::lock_guard lock(mutex_);
  for (int run : unit.runs) held_[{unit.job_id, run}] = unit.attempt;
}

void PostgresStore::let_go(const WorkUnit& unit, std::span<const int> runs) {
  std::lock_guard lock(mutex_);
  for (int run : runs) {
    auto it = held_.find({unit.job_id, run});
    if (it != held_.end() && it->second == unit.attempt) held_.erase(it);
  }
}

template <class Call>
auto PostgresStore::unit_call(const WorkUnit& unit, Call call) {
  try {
    return with_session(call);
  } catch (...) {
    let_go(unit, unit.runs);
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
std::vector<JobSummary> PostgresStore::jobs(const JobFilter& filter, int limit,
                                            std::optional<std::int64_t> before) {
  return with_session([&](Session& s) { return s.jobs(filter, limit, before); });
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
ExtendResult PostgresStore::extend(std::int64_t job, JobConfigPtr config) {
  return with_session([&](Session& s) { return s.extend(job, config); });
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
  std::optional<WorkUnit> unit;
  try {
    unit = with_session([&](Session& s) { return s.claim(); });
  } catch (const StoreUnavailable&) {
    return std::nullopt;  // logged once (note_down); the workers look again as they would
  }
  if (unit) hold(*unit);
  return unit;
}
std::optional<Checkpoint> PostgresStore::checkpoint(const WorkUnit& unit, int run) {
  return unit_call(unit, [&](Session& s) { return s.checkpoint(unit.job_id, run); });
}
void PostgresStore::rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) {
  unit_call(unit, [&](Session& s) { s.rewind(unit, run, generation, best); });
}
bool PostgresStore::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  const bool finished = unit_call(unit, [&](Session& s) { return s.record(unit, progress); });
  std::vector<int> released;
  for (const RunProgress& p : progress)
    if (p.release_as) released.push_back(p.run);
  let_go(unit, released);
  return finished;
}
void PostgresStore::fail(const WorkUnit& unit, const std::string& message) {
  unit_call(unit, [&](Session& s) { s.fail(unit, message); });
  let_go(unit, unit.runs);
}
int PostgresStore::renew_leases() {
  std::vector<HeldRun> held;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [key, attempt] : held_) held.push_back({key.first, key.second, attempt});
  }
  // Also with nothing held: the call tells whether the server answers (outage()).
  return with_session([&](Session& s) { return s.renew_leases(held); });
}

StudySubmitResult PostgresStore::submit_study(StudyPtr study,
                                              const std::optional<std::string>& idempotency_key) {
  return with_session([&](Session& s) { return s.submit_study(study, idempotency_key); });
}
std::optional<StudySummary> PostgresStore::study(std::int64_t id) {
  return with_session([&](Session& s) { return s.study(id); });
}
std::vector<StudySummary> PostgresStore::studies(const StudyFilter& filter, int limit,
                                                 std::optional<std::int64_t> before) {
  return with_session([&](Session& s) { return s.studies(filter, limit, before); });
}
std::optional<std::vector<study::RunOutcome>> PostgresStore::study_outcomes(std::int64_t id) {
  return with_session([&](Session& s) { return s.study_outcomes(id); });
}
CancelResult PostgresStore::cancel_study(std::int64_t id) {
  return with_session([&](Session& s) { return s.cancel_study(id); });
}
DeleteResult PostgresStore::delete_study(std::int64_t id) {
  return with_session([&](Session& s) { return s.delete_study(id); });
}

}  // namespace ala::daemon

// The store's pool of sessions and its calls, each on a borrowed session (the SQL is in the
// files postgres_session.hpp lists), and the node's id.
#include "daemon/store/postgres/postgres_store.hpp"

#include <cstdio>
#include <cstring>
#include <random>

#include <pqxx/pqxx>
#include <unistd.h>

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

StudySubmitResult PostgresStore::submit_study(StudyPtr study,
                                              const std::optional<std::string>& idempotency_key) {
  return with_session([&](Session& s) { return s.submit_study(study, idempotency_key); });
}
std::optional<StudySummary> PostgresStore::study(std::int64_t id) {
  return with_session([&](Session& s) { return s.study(id); });
}
std::vector<StudySummary> PostgresStore::studies(int limit, std::optional<std::int64_t> before) {
  return with_session([&](Session& s) { return s.studies(limit, before); });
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

// SqliteStore itself: its sessions, lent to one call at a time, and the translation of a
// failure of the storage into StorageUnavailable. The SQL is in the session's files
// (sqlite_session.hpp).
#include "daemon/store/sqlite/sqlite_store.hpp"

#include <spdlog/spdlog.h>

#include "daemon/store/sqlite/sqlite_session.hpp"

namespace ala::daemon {

class SqliteStore::Lease {
 public:
  Lease(SqliteStore& store, std::unique_ptr<Session> c, std::uint64_t generation)
      : store_(store), c_(std::move(c)), generation_(generation) {}
  ~Lease() { store_.put_back(std::move(c_), generation_); }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Session* operator->() { return c_.get(); }

 private:
  SqliteStore& store_;
  std::unique_ptr<Session> c_;
  std::uint64_t generation_;
};

SqliteStore::SqliteStore(std::string path, StorageHealth* health)
    : path_(std::move(path)), health_(health) {
  put_back(std::make_unique<Session>(path_, configs_, studies_), 0);  // opens the file once
}

SqliteStore::~SqliteStore() = default;

SqliteStore::Lease SqliteStore::lease() {
  std::uint64_t generation;
  {
    std::lock_guard lock(mutex_);
    generation = generation_;
    if (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      return Lease(*this, std::move(c), generation);
    }
  }
  return Lease(*this, std::make_unique<Session>(path_, configs_, studies_), generation);
}

void SqliteStore::put_back(std::unique_ptr<Session> c, std::uint64_t generation) {
  if (!c) return;
  std::lock_guard lock(mutex_);
  if (generation == generation_) idle_.push_back(std::move(c));
}

void SqliteStore::renew() {
  std::vector<std::unique_ptr<Session>> old;
  {
    std::lock_guard lock(mutex_);
    ++generation_;
    old.swap(idle_);
  }
  old.clear();
  // After a full disk: the write-ahead log grew until it filled the disk (it is checkpointed
  // only at 1000 pages); copy it into the database and truncate it now, or the next writes fill
  // the space just freed again.
  try {
    Database db(path_, Database::Mode::read_write);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (const std::exception& e) {
    spdlog::warn("cannot checkpoint the write-ahead log: {}", e.what());
  }
}

template <class F>
auto SqliteStore::guarded(F&& call) {
  try {
    return call(lease());
  } catch (const DatabaseError& e) {
    if (!is_storage_failure(e.code())) throw;
    if (health_) {
      health_->note_failure(e.code(), e.what());
      throw StorageUnavailable(health_->problem().value_or(e.what()));
    }
    throw StorageUnavailable(e.what());
  }
}

SubmitResult SqliteStore::submit(JobConfigPtr config,
                                 const std::optional<std::string>& idempotency_key) {
  return guarded([&](Lease c) { return c->submit(config, idempotency_key); });
}
std::optional<JobSummary> SqliteStore::job(std::int64_t id) {
  return guarded([&](Lease c) { return c->job(id); });
}
std::vector<JobSummary> SqliteStore::jobs(const JobFilter& filter, int limit,
                                          std::optional<std::int64_t> before) {
  return guarded([&](Lease c) { return c->jobs(filter, limit, before); });
}
std::optional<std::vector<GenerationStats>> SqliteStore::stats(std::int64_t job,
                                                               std::optional<int> run,
                                                               std::optional<int> after,
                                                               int limit) {
  return guarded([&](Lease c) { return c->stats(job, run, after, limit); });
}
std::optional<StoredGenome> SqliteStore::best(std::int64_t job, std::optional<int> run) {
  return guarded([&](Lease c) { return c->best(job, run); });
}
CancelResult SqliteStore::cancel(std::int64_t job) {
  return guarded([&](Lease c) { return c->cancel(job); });
}
DeleteResult SqliteStore::remove(std::int64_t job) {
  return guarded([&](Lease c) { return c->remove(job); });
}
ExtendResult SqliteStore::extend(std::int64_t job, JobConfigPtr config) {
  return guarded([&](Lease c) { return c->extend(job, config); });
}
bool SqliteStore::job_exists(std::int64_t job) {
  return guarded([&](Lease c) { return c->job_exists(job); });
}
void SqliteStore::keep_response(const std::string& idempotency_key, const std::string& body) {
  guarded([&](Lease c) { c->keep_response(idempotency_key, body); });
}
std::vector<JobEvent> SqliteStore::events(std::int64_t job, std::int64_t after_id, int limit) {
  return guarded([&](Lease c) { return c->events(job, after_id, limit); });
}
StoreCounts SqliteStore::counts() {
  return guarded([&](Lease c) { return c->counts(); });
}
std::int64_t SqliteStore::max_value_bytes() {
  return guarded([&](Lease c) { return c->max_value_bytes(); });
}
int SqliteStore::requeue_interrupted() {
  return guarded([&](Lease c) { return c->requeue_interrupted(); });
}
std::optional<WorkUnit> SqliteStore::claim() {
  return guarded([&](Lease c) { return c->claim(); });
}
StudySubmitResult SqliteStore::submit_study(StudyPtr study,
                                            const std::optional<std::string>& idempotency_key) {
  return guarded([&](Lease c) { return c->submit_study(study, idempotency_key); });
}
std::optional<StudySummary> SqliteStore::study(std::int64_t id) {
  return guarded([&](Lease c) { return c->study(id); });
}
std::vector<StudySummary> SqliteStore::studies(const StudyFilter& filter, int limit,
                                               std::optional<std::int64_t> before) {
  return guarded([&](Lease c) { return c->studies(filter, limit, before); });
}
std::optional<std::vector<study::RunOutcome>> SqliteStore::study_outcomes(std::int64_t id) {
  return guarded([&](Lease c) { return c->study_outcomes(id); });
}
CancelResult SqliteStore::cancel_study(std::int64_t id) {
  return guarded([&](Lease c) { return c->cancel_study(id); });
}
DeleteResult SqliteStore::delete_study(std::int64_t id) {
  return guarded([&](Lease c) { return c->delete_study(id); });
}
std::optional<Checkpoint> SqliteStore::checkpoint(const WorkUnit& unit, int run) {
  return guarded([&](Lease c) { return c->checkpoint(unit.job_id, run); });
}
void SqliteStore::rewind(const WorkUnit& unit, int run, int generation, const BestGenome& best) {
  guarded([&](Lease c) { c->rewind(unit.job_id, run, generation, best); });
}
bool SqliteStore::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  return guarded([&](Lease c) { return c->record(unit.job_id, progress); });
}
void SqliteStore::fail(const WorkUnit& unit, const std::string& message) {
  guarded([&](Lease c) { c->fail(unit.job_id, unit.runs, message); });
}

}  // namespace ala::daemon

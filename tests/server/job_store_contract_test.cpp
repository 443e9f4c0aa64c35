// The JobStore contract: one suite of typed tests that every implementation passes, the SQLite
// store on a real file and the PostgreSQL store on a real server (TempPostgres; skipped, saying
// why, where PostgreSQL is not installed). Each test calls the interface only and checks the
// answers it must give on either: ids, statuses, runs, the event log byte for byte, statistics
// and genomes bit for bit, studies.
// What only one store does stays in its own tests: requeueing after a crash (SQLite: every run
// left running; PostgreSQL: runs whose lease expired), leases and fencing, notifications,
// several stores on one file, file faults, migrations.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "daemon/store/job_store.hpp"
#include "daemon/store/postgres/postgres_schema.hpp"
#include "daemon/store/postgres/postgres_store.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "store_values.hpp"
#include "temp_dir.hpp"
#include "temp_postgres.hpp"

namespace ala::daemon {
namespace {

using json = nlohmann::json;

// --- The two implementations, each on fresh storage of its own ---

struct SqliteBackend {
  static constexpr const char* kName = "sqlite";
  // Empty: ready; otherwise why the test is skipped.
  std::optional<std::string> open(const std::string&) {
    path = dir.file("store.db");
    prepare_database(path);
    return std::nullopt;
  }
  std::unique_ptr<JobStore> make_store() { return std::make_unique<SqliteStore>(path); }

  testing::TempDir dir;
  std::string path;
};

struct PostgresBackend {
  static constexpr const char* kName = "postgres";
  std::optional<std::string> open(const std::string& test) {
    testing::TempPostgres* server = testing::TempPostgres::instance();
    if (!server) return testing::TempPostgres::skip_reason();
    url = server->create_database(("contract_" + test).substr(0, 63));
    prepare_postgres(url);
    return std::nullopt;
  }
  std::unique_ptr<JobStore> make_store() {
    return std::make_unique<PostgresStore>(PostgresNode{url, "contract", std::chrono::seconds(30)});
  }

  std::string url;
};

template <class Backend>
class JobStoreContract : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info->name();
    for (char& c : name)
      c = std::isalnum(static_cast<unsigned char>(c)) ? char(std::tolower(c)) : '_';
    if (auto skip = backend_.open(name)) GTEST_SKIP() << *skip;
    store_ = backend_.make_store();
  }
  JobStore& store() { return *store_; }
  // Another store on the same storage, with caches of its own (another process, or a restart).
  std::unique_ptr<JobStore> another_store() { return backend_.make_store(); }

  // Claims the next unit and checks it is `runs` of job `job`.
  WorkUnit claim(std::int64_t job, std::vector<int> runs) {
    std::optional<WorkUnit> unit = store().claim();
    EXPECT_TRUE(unit.has_value());
    if (!unit) return {};
    EXPECT_EQ(unit->job_id, job);
    EXPECT_EQ(unit->runs, runs);
    return *unit;
  }

  Backend backend_;
  std::unique_ptr<JobStore> store_;
};

struct BackendNames {
  template <class T>
  static std::string GetName(int) {
    return T::kName;
  }
};

using Backends = ::testing::Types<SqliteBackend, PostgresBackend>;
TYPED_TEST_SUITE(JobStoreContract, Backends, BackendNames);

// --- Values ---

JobConfigPtr config_of(const json& j) {
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

JobConfigPtr small_config(int runs = 2, const char* mode = "run") {
  return config_of({{"runs", runs},
                    {"seed", 11},
                    {"stop_when_solved", mode},
                    {"ga", {{"population", 10}, {"max_generations", 5}}}});
}

using testing::generations;
using testing::stats;

BestGenome genome(int fitness, int generation) {
  BestGenome b;
  b.fitness = fitness;
  b.generation = generation;
  for (int i = 0; i < 40; ++i) b.genes.push_back(std::sin(i + fitness) / 3.0);
  return b;
}

RunProgress released(int run, Status as) {
  RunProgress p;
  p.run = run;
  p.release_as = as;
  return p;
}

bool record(JobStore& store, const WorkUnit& unit, std::vector<RunProgress> progress) {
  return store.record(unit, progress);
}

// The log without its ids: "kind run generation data" per event.
std::vector<std::string> log_of(JobStore& store, std::int64_t job) {
  std::vector<std::string> lines;
  for (const JobEvent& e : store.events(job, 0, 100000))
    lines.push_back(std::string(to_string(e.kind)) + " " + (e.run ? std::to_string(*e.run) : "-") +
                    " " + (e.generation ? std::to_string(*e.generation) : "-") + " " + e.data);
  return lines;
}

std::string status_line(std::int64_t job, const char* status) {
  return "status - - " + json({{"job", job}, {"status", status}}).dump();
}
std::string run_line(std::int64_t job, int run, const char* status, int generation) {
  return "status " + std::to_string(run) + " - " +
         json({{"job", job}, {"run", run}, {"status", status}, {"generation", generation}}).dump();
}
std::string generation_line(int run, int generation) {
  return "generation " + std::to_string(run) + " " + std::to_string(generation) + " " +
         to_json(stats(run, generation)).dump();
}

StudyPtr small_study(int seeds = 3);

// --- Jobs ---

TYPED_TEST(JobStoreContract, SubmitCreatesAQueuedJobWithSeededRunsAndItsEvent) {
  const JobConfigPtr c = small_config(3);
  const SubmitResult r = this->store().submit(c, std::nullopt);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(r.job.id, 1);
  EXPECT_EQ(r.job.status, Status::queued);
  EXPECT_EQ(r.job.queue_position, 1);
  EXPECT_FALSE(r.job.started_at.has_value());
  EXPECT_FALSE(r.job.best.has_value());
  ASSERT_EQ(r.job.runs.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const RunSummary& run = r.job.runs[std::size_t(i)];
    EXPECT_EQ(run.run, i);
    EXPECT_EQ(run.seed, run_seed(*c, i));
    EXPECT_EQ(run.status, Status::queued);
    EXPECT_EQ(run.generation, 0);
    EXPECT_FALSE(run.best || run.mean || run.started_at);
  }
  EXPECT_EQ(r.job.config, c);  // the configuration parsed at submission, not parsed again
  EXPECT_TRUE(this->store().job_exists(1));
  EXPECT_FALSE(this->store().job_exists(2));
  EXPECT_FALSE(this->store().job(2).has_value());
  EXPECT_EQ(log_of(this->store(), 1), std::vector<std::string>{status_line(1, "queued")});
}

TYPED_TEST(JobStoreContract, AnotherStoreParsesTheStoredConfigurationOnce) {
  const JobConfigPtr c =
      config_of({{"name", "twin"}, {"runs", 1}, {"world", {{"topology", "bounded"}}}});
  this->store().submit(c, std::nullopt);
  auto other = this->another_store();
  const JobConfigPtr read = other->job(1)->config;
  ASSERT_TRUE(read);
  EXPECT_EQ(job_config_to_json(*read), job_config_to_json(*c));
  EXPECT_EQ(other->job(1)->name, "twin");
  EXPECT_EQ(other->job(1)->config, read);  // cached
  EXPECT_EQ(other->claim()->config, read);
}

TYPED_TEST(JobStoreContract, IdempotencyKeyReturnsTheSameJobAndItsResponseOrConflicts) {
  const SubmitResult a = this->store().submit(small_config(), std::string("k1"));
  this->store().keep_response("k1", R"({"id":1})");
  const SubmitResult b = this->store().submit(small_config(), std::string("k1"));
  EXPECT_FALSE(b.created);
  EXPECT_EQ(b.job.id, a.job.id);
  EXPECT_EQ(b.original_response, R"({"id":1})");
  EXPECT_THROW(this->store().submit(small_config(3), std::string("k1")), IdempotencyConflict);
  const SubmitResult c = this->store().submit(small_config(), std::string("k2"));
  EXPECT_TRUE(c.created);
  EXPECT_EQ(c.job.id, 2);
  EXPECT_FALSE(this->store().submit(small_config(), std::string("k2")).original_response);
  EXPECT_EQ(this->store().jobs(std::nullopt, 10, std::nullopt).size(), 2u);
}

TYPED_TEST(JobStoreContract, ClaimsOldestJobFirstAndRunsInOrder) {
  this->store().submit(small_config(2), std::nullopt);
  this->store().submit(small_config(1), std::nullopt);
  this->claim(1, {0});
  this->claim(1, {1});
  this->claim(2, {0});
  EXPECT_FALSE(this->store().claim());
  const JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.status, Status::running);
  EXPECT_TRUE(j.started_at.has_value());
  EXPECT_FALSE(j.queue_position.has_value());
  EXPECT_EQ(j.runs[0].status, Status::running);
  EXPECT_TRUE(j.runs[0].started_at.has_value());
  EXPECT_EQ(log_of(this->store(), 1),
            (std::vector<std::string>{status_line(1, "queued"), run_line(1, 0, "running", 0),
                                      status_line(1, "running"), run_line(1, 1, "running", 0)}));
}

TYPED_TEST(JobStoreContract, LockstepJobIsClaimedWhole) {
  this->store().submit(small_config(3, "job"), std::nullopt);
  const WorkUnit u = this->claim(1, {0, 1, 2});
  EXPECT_EQ(u.config->stop_when_solved, StopWhenSolved::job);
  EXPECT_FALSE(this->store().claim());
  EXPECT_EQ(log_of(this->store(), 1),
            (std::vector<std::string>{status_line(1, "queued"), run_line(1, 0, "running", 0),
                                      run_line(1, 1, "running", 0), run_line(1, 2, "running", 0),
                                      status_line(1, "running")}));
}

TYPED_TEST(JobStoreContract, QueuePositionCountsJobsAhead) {
  for (int i = 0; i < 3; ++i) this->store().submit(small_config(1), std::nullopt);
  EXPECT_EQ(this->store().job(3)->queue_position, 3);
  this->claim(1, {0});
  EXPECT_FALSE(this->store().job(1)->queue_position.has_value());
  EXPECT_EQ(this->store().job(2)->queue_position, 1);
  EXPECT_EQ(this->store().job(3)->queue_position, 2);
}

TYPED_TEST(JobStoreContract, RecordWritesStatsBestAndFinishesTheJob) {
  this->store().submit(small_config(2), std::nullopt);
  const WorkUnit u0 = this->claim(1, {0});
  const WorkUnit u1 = this->claim(1, {1});
  RunProgress p0 = generations(0, 1, 3);
  p0.best = genome(13, 3);
  EXPECT_FALSE(record(this->store(), u0, {p0}));
  RunProgress p1 = generations(1, 1, 5);
  p1.best = genome(15, 5);
  p1.solved = true;
  p1.release_as = Status::completed;
  EXPECT_FALSE(record(this->store(), u1, {p1}));
  EXPECT_EQ(this->store().job(1)->status, Status::running);
  RunProgress last = generations(0, 4, 5);
  last.release_as = Status::completed;
  EXPECT_TRUE(record(this->store(), u0, {last}));

  const JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.status, Status::completed);
  EXPECT_TRUE(j.finished_at.has_value());
  EXPECT_FALSE(j.error.has_value());
  EXPECT_EQ(j.runs[0].status, Status::completed);
  EXPECT_EQ(j.runs[0].generation, 5);
  EXPECT_EQ(j.runs[0].best, 13);
  EXPECT_EQ(j.runs[0].mean, stats(0, 5).mean);
  EXPECT_FALSE(j.runs[0].solved);
  EXPECT_TRUE(j.runs[1].solved);
  EXPECT_TRUE(j.runs[1].finished_at.has_value());
  EXPECT_EQ(j.best, 15);
  EXPECT_EQ(j.best_run, 1);

  // Statistics bit for bit, in (run, generation) order, by pages.
  const auto all = *this->store().stats(1, std::nullopt, std::nullopt, 100);
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const GenerationStats want = stats(i < 5 ? 0 : 1, int(i % 5) + 1);
    EXPECT_EQ(to_json(all[i]).dump(), to_json(want).dump());
    EXPECT_EQ(all[i].std, want.std);
    EXPECT_EQ(all[i].agent_steps, want.agent_steps);
    EXPECT_EQ(all[i].test_mean, want.test_mean);
  }
  const auto page = *this->store().stats(1, 1, 2, 2);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].generation, 3);
  EXPECT_EQ(page[1].generation, 4);
  EXPECT_FALSE(this->store().stats(2, std::nullopt, std::nullopt, 10).has_value());

  const StoredGenome best = *this->store().best(1, std::nullopt);
  EXPECT_EQ(best.run, 1);
  EXPECT_EQ(best.fitness, 15);
  EXPECT_EQ(best.generation, 5);
  EXPECT_EQ(best.genes, genome(15, 5).genes);
  EXPECT_EQ(job_config_to_json(*best.config), job_config_to_json(*small_config(2)));
  EXPECT_EQ(this->store().best(1, 0)->genes, genome(13, 3).genes);
  EXPECT_FALSE(this->store().best(2, std::nullopt).has_value());
  // A finished run is never resumed: its checkpoint is gone.
  EXPECT_FALSE(this->store().checkpoint(u0, 0).has_value());

  std::vector<std::string> want = {status_line(1, "queued"), run_line(1, 0, "running", 0),
                                   status_line(1, "running"), run_line(1, 1, "running", 0)};
  for (int g = 1; g <= 3; ++g) want.push_back(generation_line(0, g));
  for (int g = 1; g <= 5; ++g) want.push_back(generation_line(1, g));
  want.push_back(run_line(1, 1, "completed", 5));
  for (int g = 4; g <= 5; ++g) want.push_back(generation_line(0, g));
  want.push_back(run_line(1, 0, "completed", 5));
  want.push_back(status_line(1, "completed"));
  want.push_back(R"(end - - {"best":15,"job":1,"status":"completed"})");
  EXPECT_EQ(log_of(this->store(), 1), want);

  // The log by pages: ids ascend, `after` excludes, `limit` bounds.
  const auto events = this->store().events(1, 0, 1000);
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GT(events[i].id, events[i - 1].id);
  const auto after = this->store().events(1, events[3].id, 2);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].id, events[4].id);
  EXPECT_TRUE(this->store().events(1, events.back().id, 10).empty());
}

// The stored best is a score, the sum of a genome's ages over its lives; the `end` event shows it
// as a mean age, as every other figure is shown.
TYPED_TEST(JobStoreContract, TheEndEventShowsTheBestAsAMeanAgeOverSeveralWorlds) {
  const JobConfigPtr c = config_of(
      {{"runs", 1},
       {"episodes", 2},
       {"worlds", json::array({{{"layout", {"H000E000000"}}}, {{"layout", {"H000000E000"}}}})},
       {"ga", {{"population", 10}, {"max_generations", 5}}}});
  ASSERT_EQ(fitness_scale(*c), 4);
  this->store().submit(c, std::nullopt);
  const WorkUnit u = this->claim(1, {0});
  RunProgress p = generations(0, 1, 2);
  p.best = genome(90, 2);  // ages summing to 90 over 4 lives: 22.5
  p.release_as = Status::completed;
  EXPECT_TRUE(record(this->store(), u, {p}));
  EXPECT_EQ(this->store().job(1)->best, 90);
  EXPECT_EQ(this->store().best(1, std::nullopt)->fitness, 90);
  EXPECT_EQ(log_of(this->store(), 1).back(),
            R"(end - - {"best":22.5,"job":1,"status":"completed"})");
}

TYPED_TEST(JobStoreContract, BestGenomeTiesGoToTheLowerRun) {
  this->store().submit(small_config(2, "job"), std::nullopt);
  const WorkUnit u = this->claim(1, {0, 1});
  RunProgress p1 = generations(1, 1, 1);
  p1.best = genome(20, 1);
  RunProgress p0 = generations(0, 1, 1);
  p0.best = genome(20, 1);
  p0.best->genes[0] = 2.0;
  record(this->store(), u, {p1, p0});
  EXPECT_EQ(this->store().best(1, std::nullopt)->run, 0);
  EXPECT_EQ(this->store().best(1, std::nullopt)->genes[0], 2.0);
  EXPECT_EQ(this->store().job(1)->best_run, 0);
}

TYPED_TEST(JobStoreContract, CheckpointAndRewindForgetWhatCameAfter) {
  this->store().submit(small_config(1), std::nullopt);
  const WorkUnit u = this->claim(1, {0});
  EXPECT_FALSE(this->store().checkpoint(u, 0).has_value());
  RunProgress p = generations(0, 1, 3);
  p.checkpoint = std::vector<std::uint8_t>(300000);
  for (std::size_t i = 0; i < p.checkpoint->size(); ++i) (*p.checkpoint)[i] = std::uint8_t(i * 31);
  p.best = genome(13, 3);
  record(this->store(), u, {p});
  RunProgress later = generations(0, 4, 6);
  later.best = genome(16, 6);
  record(this->store(), u, {later});

  const Checkpoint cp = *this->store().checkpoint(u, 0);
  EXPECT_EQ(cp.generation, 3);
  EXPECT_EQ(cp.data, *p.checkpoint);

  this->store().rewind(u, 0, 3, genome(13, 3));
  EXPECT_EQ(this->store().stats(1, std::nullopt, std::nullopt, 100)->size(), 3u);
  const JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.runs[0].generation, 3);
  EXPECT_EQ(j.runs[0].best, 13);
  EXPECT_EQ(j.runs[0].mean, stats(0, 3).mean);
  EXPECT_FALSE(j.runs[0].solved);
  EXPECT_EQ(this->store().best(1, 0)->genes, genome(13, 3).genes);
  EXPECT_EQ(this->store().best(1, 0)->generation, 3);
  int generation_events = 0;
  for (const JobEvent& e : this->store().events(1, 0, 1000))
    generation_events += e.kind == EventKind::generation;
  EXPECT_EQ(generation_events, 3);
  // The regenerated generations go in again, once.
  record(this->store(), u, {generations(0, 4, 6)});
  EXPECT_EQ(this->store().stats(1, std::nullopt, std::nullopt, 100)->size(), 6u);

  this->store().rewind(u, 0, 0, BestGenome{});
  EXPECT_TRUE(this->store().stats(1, std::nullopt, std::nullopt, 100)->empty());
  EXPECT_FALSE(this->store().best(1, 0).has_value());
  EXPECT_FALSE(this->store().job(1)->runs[0].best.has_value());
}

TYPED_TEST(JobStoreContract, CancelStopsQueuedRunsAndWaitsForRunningOnes) {
  this->store().submit(small_config(2), std::nullopt);
  const WorkUnit u = this->claim(1, {0});  // run 0 running, run 1 queued
  EXPECT_EQ(this->store().cancel(1), CancelResult::cancelled);
  JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.status, Status::cancelled);
  EXPECT_EQ(j.runs[1].status, Status::cancelled);
  EXPECT_EQ(j.runs[0].status, Status::running);
  EXPECT_FALSE(j.finished_at.has_value());  // run 0 still to let go
  EXPECT_EQ(this->store().remove(1), DeleteResult::running);
  EXPECT_FALSE(this->store().claim());

  RunProgress p = generations(0, 1, 2);
  p.release_as = Status::queued;  // a shutdown racing the cancel: the run is cancelled anyway
  EXPECT_TRUE(record(this->store(), u, {p}));
  j = *this->store().job(1);
  EXPECT_EQ(j.runs[0].status, Status::cancelled);
  EXPECT_TRUE(j.finished_at.has_value());
  EXPECT_EQ(this->store().stats(1, std::nullopt, std::nullopt, 10)->size(), 2u);
  EXPECT_EQ(log_of(this->store(), 1),
            (std::vector<std::string>{
                status_line(1, "queued"), run_line(1, 0, "running", 0), status_line(1, "running"),
                run_line(1, 1, "cancelled", 0), status_line(1, "cancelled"), generation_line(0, 1),
                generation_line(0, 2), run_line(1, 0, "cancelled", 2), status_line(1, "cancelled"),
                R"(end - - {"best":null,"job":1,"status":"cancelled"})"}));
  EXPECT_EQ(this->store().cancel(1), CancelResult::already_cancelled);
  EXPECT_EQ(this->store().remove(1), DeleteResult::deleted);
  EXPECT_FALSE(this->store().job(1).has_value());
  EXPECT_FALSE(this->store().job_exists(1));
  EXPECT_TRUE(this->store().events(1, 0, 10).empty());
  EXPECT_EQ(this->store().remove(1), DeleteResult::not_found);
  EXPECT_EQ(this->store().cancel(1), CancelResult::not_found);
}

TYPED_TEST(JobStoreContract, CancellingAQueuedJobEndsItAtOnce) {
  this->store().submit(small_config(2), std::nullopt);
  EXPECT_EQ(this->store().cancel(1), CancelResult::cancelled);
  EXPECT_TRUE(this->store().job(1)->finished_at.has_value());
  EXPECT_EQ(log_of(this->store(), 1),
            (std::vector<std::string>{status_line(1, "queued"), run_line(1, 0, "cancelled", 0),
                                      run_line(1, 1, "cancelled", 0), status_line(1, "cancelled"),
                                      R"(end - - {"best":null,"job":1,"status":"cancelled"})"}));
  EXPECT_FALSE(this->store().claim());
  EXPECT_EQ(this->store().remove(1), DeleteResult::deleted);
}

TYPED_TEST(JobStoreContract, FinishedJobsCannotBeCancelled) {
  this->store().submit(small_config(1), std::nullopt);
  const WorkUnit u = this->claim(1, {0});
  RunProgress p = generations(0, 1, 5);
  p.checkpoint = std::vector<std::uint8_t>{1, 2, 3};
  p.release_as = Status::completed;
  record(this->store(), u, {p});
  EXPECT_EQ(this->store().cancel(1), CancelResult::finished);
  EXPECT_EQ(this->store().job(1)->status, Status::completed);
}

TYPED_TEST(JobStoreContract, FailedRunsFailTheJobWithTheFirstReason) {
  this->store().submit(small_config(2, "job"), std::nullopt);
  const WorkUnit u = this->claim(1, {0, 1});
  this->store().fail(u, "checkpoint unreadable");
  const JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.status, Status::failed);
  EXPECT_EQ(j.error, "checkpoint unreadable");
  EXPECT_EQ(j.runs[1].status, Status::failed);
  auto log = log_of(this->store(), 1);
  ASSERT_EQ(log.size(), 8u);
  EXPECT_EQ(
      log[4],
      "status 0 - " +
          json({{"job", 1}, {"run", 0}, {"status", "failed"}, {"error", "checkpoint unreadable"}})
              .dump());
  EXPECT_EQ(log[6], status_line(1, "failed"));
  EXPECT_EQ(log[7], R"(end - - {"best":null,"job":1,"status":"failed"})");
  EXPECT_EQ(this->store().cancel(1), CancelResult::finished);
}

// A finished job goes on under a higher limit: the runs that stopped at it (and cancelled ones)
// are queued again with their checkpoints, a solved run stays; the log says so.
TYPED_TEST(JobStoreContract, ExtendQueuesTheRunsThatStoppedAtTheirLimit) {
  this->store().submit(small_config(3), std::nullopt);  // max_generations 5
  EXPECT_EQ(this->store().extend(1, small_config(3)), ExtendResult::not_finished);
  EXPECT_EQ(this->store().extend(2, small_config(3)), ExtendResult::not_found);
  const WorkUnit u0 = this->claim(1, {0});
  const WorkUnit u1 = this->claim(1, {1});
  RunProgress at_limit = generations(0, 1, 5);
  at_limit.release_as = Status::completed;
  at_limit.checkpoint = std::vector<std::uint8_t>{7, 7};  // the continuation
  record(this->store(), u0, {at_limit});
  RunProgress solved = generations(1, 1, 3);
  solved.solved = true;
  solved.release_as = Status::completed;
  record(this->store(), u1, {solved});
  EXPECT_EQ(this->store().cancel(1), CancelResult::cancelled);  // run 2, still queued
  ASSERT_EQ(this->store().job(1)->status, Status::cancelled);
  EXPECT_EQ(this->store().checkpoint(u0, 0)->data, (std::vector<std::uint8_t>{7, 7}));
  const std::size_t logged = log_of(this->store(), 1).size();

  json longer = job_config_to_json(*small_config(3));
  longer["ga"]["max_generations"] = 9;
  const JobConfigPtr extended = config_of(longer);
  EXPECT_EQ(this->store().extend(1, extended), ExtendResult::extended);
  const JobSummary j = *this->store().job(1);
  EXPECT_EQ(j.status, Status::queued);
  EXPECT_FALSE(j.finished_at.has_value());
  EXPECT_EQ(j.config->ga.max_generations, 9);
  EXPECT_EQ(this->another_store()->job(1)->config->ga.max_generations, 9);
  EXPECT_EQ(j.runs[0].status, Status::queued);
  EXPECT_EQ(j.runs[1].status, Status::completed);  // solved
  EXPECT_EQ(j.runs[2].status, Status::queued);
  auto log = log_of(this->store(), 1);
  ASSERT_EQ(log.size(), logged + 3);
  EXPECT_EQ(log[logged], run_line(1, 0, "queued", 5));
  EXPECT_EQ(log[logged + 1], run_line(1, 2, "queued", 0));
  EXPECT_EQ(log[logged + 2], status_line(1, "queued"));
  const WorkUnit again = this->claim(1, {0});
  EXPECT_EQ(again.config->ga.max_generations, 9);
  EXPECT_EQ(this->store().checkpoint(again, 0)->generation, 5);
  EXPECT_EQ(this->store().extend(1, extended), ExtendResult::not_finished);
}

TYPED_TEST(JobStoreContract, ExtendRefusesFailedAndSolvedJobs) {
  this->store().submit(small_config(1), std::nullopt);
  this->store().fail(this->claim(1, {0}), "boom");
  EXPECT_EQ(this->store().extend(1, small_config(1)), ExtendResult::failed);
  this->store().submit(small_config(2, "job"), std::nullopt);
  const WorkUnit u = this->claim(2, {0, 1});
  RunProgress a = generations(0, 1, 2), b = generations(1, 1, 2);
  a.solved = true;  // the lockstep job stopped when run 0 solved: nothing stopped at its limit
  a.release_as = b.release_as = Status::completed;
  record(this->store(), u, {a, b});
  EXPECT_EQ(this->store().extend(2, small_config(2, "job")), ExtendResult::solved);
  EXPECT_EQ(this->store().job(2)->status, Status::completed);
}

TYPED_TEST(JobStoreContract, JobsFilterByTagNameAndStudy) {
  this->store().submit(config_of({{"name", "a"}, {"tags", {"senses", "v2"}}, {"runs", 1}}),
                       std::nullopt);
  this->store().submit(config_of({{"name", "b"}, {"tags", {"v2"}}, {"runs", 1}}), std::nullopt);
  this->store().submit(config_of({{"name", "a"}, {"runs", 1}}), std::nullopt);
  this->store().submit_study(small_study(1), std::nullopt);  // jobs 4 and 5, study 1
  auto ids = [&](const JobFilter& f) {
    std::vector<std::int64_t> out;
    for (const JobSummary& j : this->store().jobs(f, 100, std::nullopt)) out.push_back(j.id);
    return out;
  };
  JobFilter tag;
  tag.tag = "v2";
  EXPECT_EQ(ids(tag), (std::vector<std::int64_t>{2, 1}));
  tag.tag = "senses";
  EXPECT_EQ(ids(tag), (std::vector<std::int64_t>{1}));
  tag.tag = "sens";  // a whole tag, not a part of one
  EXPECT_TRUE(ids(tag).empty());
  JobFilter name;
  name.name = "a";
  EXPECT_EQ(ids(name), (std::vector<std::int64_t>{3, 1}));
  name.tag = "v2";
  EXPECT_EQ(ids(name), (std::vector<std::int64_t>{1}));
  JobFilter study;
  study.study = 1;
  EXPECT_EQ(ids(study), (std::vector<std::int64_t>{5, 4}));
  study.study = 2;
  EXPECT_TRUE(ids(study).empty());
  EXPECT_EQ(this->store().job(1)->config->tags, (std::vector<std::string>{"senses", "v2"}));
}

TYPED_TEST(JobStoreContract, JobsListNewestFirstByPagesAndCounts) {
  for (int i = 0; i < 5; ++i) this->store().submit(small_config(1), std::nullopt);
  const auto page1 = this->store().jobs(std::nullopt, 2, std::nullopt);
  ASSERT_EQ(page1.size(), 2u);
  EXPECT_EQ(page1[0].id, 5);
  EXPECT_EQ(page1[1].id, 4);
  const auto page2 = this->store().jobs(std::nullopt, 2, page1.back().id);
  ASSERT_EQ(page2.size(), 2u);
  EXPECT_EQ(page2[0].id, 3);
  this->store().cancel(2);
  this->claim(1, {0});
  const auto cancelled = this->store().jobs(Status::cancelled, 10, std::nullopt);
  ASSERT_EQ(cancelled.size(), 1u);
  EXPECT_EQ(cancelled[0].id, 2);
  EXPECT_EQ(this->store().jobs(Status::queued, 10, 4).size(), 1u);
  const StoreCounts c = this->store().counts();
  ASSERT_EQ(c.jobs_by_status.size(), 5u);
  EXPECT_EQ(c.jobs_by_status[std::size_t(Status::queued)].second, 3);
  EXPECT_EQ(c.jobs_by_status[std::size_t(Status::running)].second, 1);
  EXPECT_EQ(c.jobs_by_status[std::size_t(Status::cancelled)].second, 1);
  EXPECT_EQ(c.jobs_by_status[std::size_t(Status::completed)].second, 0);
  EXPECT_EQ(c.runs_queued, 3);
  EXPECT_EQ(c.runs_running, 1);
  EXPECT_GE(this->store().max_value_bytes(), std::int64_t{1} << 20);
}

// --- Studies ---

StudyPtr small_study(int seeds) {
  const auto j = nlohmann::ordered_json::parse(R"({
    "name": "s", "seed": 5, "seeds": )" + std::to_string(seeds) +
                                               R"(, "runs_per_job": 2,
    "base": {"ga": {"population": 10, "max_generations": 4}},
    "variants": {"zeta": {}, "alpha": {"world": {"topology": "bounded"}}}})");
  return std::make_shared<const study::Study>(study::parse_study(j));
}

TYPED_TEST(JobStoreContract, StudySubmitWritesItsJobsInPlanOrder) {
  const StudySubmitResult r = this->store().submit_study(small_study(), std::nullopt);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(r.study.id, 1);
  // 2 variants x 3 seeds, 2 runs a job: jobs of 2 and 1 runs per variant, in the variants' order
  // as written (zeta before alpha, not sorted).
  ASSERT_EQ(r.study.jobs.size(), 4u);
  EXPECT_EQ(study_status(r.study), Status::queued);
  const int runs[] = {2, 1, 2, 1};
  const std::uint64_t seeds[] = {5, 7, 8, 10};
  for (int k = 0; k < 4; ++k) {
    const auto job = this->store().job(r.study.jobs[std::size_t(k)].job_id);
    ASSERT_TRUE(job);
    ASSERT_TRUE(job->study);
    EXPECT_EQ(job->study->id, 1);
    EXPECT_EQ(job->study->job, k);
    EXPECT_EQ(job->config->runs, runs[k]);
    EXPECT_EQ(job->runs[0].seed, seeds[k]);
    EXPECT_EQ(job->name, k < 2 ? "s/zeta" : "s/alpha");
  }
  // The definition comes back in its order, from another store's cache too.
  const auto again = this->another_store()->study(1);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->study->variants[0].name, "zeta");
  EXPECT_EQ(study::study_to_json(*again->study), study::study_to_json(*small_study()));
  this->store().submit_study(small_study(1), std::nullopt);
  const auto list = this->store().studies({}, 10, std::nullopt);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].id, 2);
  EXPECT_EQ(this->store().studies({}, 10, 2).size(), 1u);
  EXPECT_FALSE(this->store().study(3).has_value());
}

StudyPtr labelled_study(const std::string& name, const json& tags) {
  auto j = nlohmann::ordered_json::parse(R"({"seeds": 1, "base": {"tags": ["base"]}})");
  j["name"] = name;
  if (!tags.is_null()) j["tags"] = nlohmann::ordered_json(tags);
  return std::make_shared<const study::Study>(study::parse_study(j));
}

TYPED_TEST(JobStoreContract, StudiesFilterByTagAndNameAndLendTheirJobsTheirTags) {
  this->store().submit_study(labelled_study("a", {"senses", "v2"}), std::nullopt);
  this->store().submit_study(labelled_study("b", {"v2"}), std::nullopt);
  this->store().submit_study(labelled_study("a", nullptr), std::nullopt);
  auto ids = [&](const StudyFilter& f) {
    std::vector<std::int64_t> out;
    for (const StudySummary& s : this->store().studies(f, 100, std::nullopt)) out.push_back(s.id);
    return out;
  };
  EXPECT_EQ(ids({}), (std::vector<std::int64_t>{3, 2, 1}));
  StudyFilter f;
  f.tag = "v2";
  EXPECT_EQ(ids(f), (std::vector<std::int64_t>{2, 1}));
  f.tag = "senses";
  EXPECT_EQ(ids(f), (std::vector<std::int64_t>{1}));
  f.tag = "sens";  // a whole tag, not a part of one
  EXPECT_TRUE(ids(f).empty());
  f.tag = "base";  // a tag of the study's jobs only, not of the study
  EXPECT_TRUE(ids(f).empty());
  StudyFilter name;
  name.name = "a";
  EXPECT_EQ(ids(name), (std::vector<std::int64_t>{3, 1}));
  name.tag = "v2";
  EXPECT_EQ(ids(name), (std::vector<std::int64_t>{1}));
  // The study's tags come back from storage, and its jobs carry them before their own.
  const auto s1 = this->another_store()->study(1);
  ASSERT_TRUE(s1);
  EXPECT_EQ(s1->study->tags, (std::vector<std::string>{"senses", "v2"}));
  EXPECT_TRUE(this->another_store()->study(3)->study->tags.empty());
  const auto job = this->another_store()->job(s1->jobs[0].job_id);
  EXPECT_EQ(job->config->tags, (std::vector<std::string>{"senses", "v2", "base"}));
  JobFilter tagged;
  tagged.tag = "senses";
  const auto jobs = this->store().jobs(tagged, 100, std::nullopt);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].id, s1->jobs[0].job_id);
}

TYPED_TEST(JobStoreContract, StudyIdempotencyKeyReplaysOrConflicts) {
  const auto first = this->store().submit_study(small_study(), std::string("k1"));
  const auto replay = this->store().submit_study(small_study(), std::string("k1"));
  EXPECT_FALSE(replay.created);
  EXPECT_EQ(replay.study.id, first.study.id);
  EXPECT_THROW(this->store().submit_study(small_study(4), std::string("k1")), IdempotencyConflict);
  EXPECT_EQ(this->store().jobs(std::nullopt, 100, std::nullopt).size(), 4u);
}

TYPED_TEST(JobStoreContract, StudyOutcomesComeFromCompletedRunsOnly) {
  const auto r = this->store().submit_study(small_study(), std::nullopt);
  EXPECT_EQ(this->store().study_outcomes(1)->size(), 0u);
  EXPECT_FALSE(this->store().study_outcomes(2));
  // The first job's run 0 solves at generation 2; run 1 is still queued.
  const WorkUnit u = this->claim(r.study.jobs[0].job_id, {0});
  RunProgress p = generations(0, 1, 2);
  p.solved = true;
  p.release_as = Status::completed;
  record(this->store(), u, {p});
  const auto outcomes = this->store().study_outcomes(1);
  ASSERT_EQ(outcomes->size(), 1u);
  const study::RunOutcome& o = (*outcomes)[0];
  EXPECT_EQ(o.job, 0);
  EXPECT_EQ(o.run, 0);
  EXPECT_EQ(o.seed, 5u);
  EXPECT_TRUE(o.solved);
  EXPECT_EQ(o.generations, 2);
  EXPECT_EQ(o.mean, stats(0, 2).mean);
  EXPECT_EQ(o.agent_steps, stats(0, 1).agent_steps + stats(0, 2).agent_steps);
  EXPECT_EQ(o.wall_ms, 2.0 / 7.0);
  EXPECT_EQ(study_status(*this->store().study(1)), Status::running);
}

TYPED_TEST(JobStoreContract, StudyCancelThenDeleteRemovesEveryJob) {
  const auto r = this->store().submit_study(small_study(), std::nullopt);
  const WorkUnit u = this->claim(r.study.jobs[0].job_id, {0});
  EXPECT_EQ(this->store().delete_study(1), DeleteResult::running);
  EXPECT_EQ(this->store().cancel_study(1), CancelResult::cancelled);
  auto s = this->store().study(1);
  EXPECT_TRUE(s->cancelled);
  for (std::size_t k = 1; k < s->jobs.size(); ++k) EXPECT_EQ(s->jobs[k].status, Status::cancelled);
  EXPECT_EQ(this->store().delete_study(1), DeleteResult::running);  // still running
  record(this->store(), u, {released(0, Status::cancelled)});
  EXPECT_EQ(study_status(*this->store().study(1)), Status::cancelled);
  EXPECT_EQ(this->store().cancel_study(1), CancelResult::already_cancelled);
  EXPECT_EQ(this->store().delete_study(1), DeleteResult::deleted);
  EXPECT_FALSE(this->store().study(1));
  EXPECT_TRUE(this->store().jobs(std::nullopt, 100, std::nullopt).empty());
  EXPECT_TRUE(this->store().events(r.study.jobs[0].job_id, 0, 10).empty());
  const StoreCounts c = this->store().counts();
  EXPECT_EQ(c.runs_queued + c.runs_running, 0);
  EXPECT_EQ(this->store().delete_study(1), DeleteResult::not_found);
  EXPECT_EQ(this->store().cancel_study(1), CancelResult::not_found);
}

}  // namespace
}  // namespace ala::daemon

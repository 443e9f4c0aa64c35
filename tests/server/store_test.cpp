// Store: jobs and runs, claiming order, progress records, rewinds, cancel and delete, events.
#include "daemon/store/sqlite/sqlite_store.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <thread>

#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

using testing::TempDir;

JobConfigPtr small_config(int runs = 2, StopWhenSolved mode = StopWhenSolved::run) {
  nlohmann::json j = {{"runs", runs},
                      {"seed", 11},
                      {"stop_when_solved", mode == StopWhenSolved::run ? "run" : "job"},
                      {"ga", {{"population", 10}, {"max_generations", 5}}}};
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

// The claim a worker would hold on runs of job `id` (the SQLite store needs only the job's id).
WorkUnit unit(std::int64_t id, std::vector<int> runs = {0}) {
  return {id, nullptr, std::move(runs)};
}

GenerationStats stats(int run, int generation) {
  GenerationStats s;
  s.run = run;
  s.generation = generation;
  s.best = 10 + generation;
  s.mean = 10.5 + generation;
  s.min = 10;
  s.median = 11;
  s.std = 0.25;
  s.agent_steps = 100;
  s.elapsed_ms = 1.5;
  return s;
}

RunProgress generations(int run, int from, int to) {
  RunProgress p;
  p.run = run;
  for (int g = from; g <= to; ++g) p.stats.push_back(stats(run, g));
  return p;
}

std::int64_t count_rows(const std::string& path, const std::string& sql) {
  Database db(path, Database::Mode::read_write_create);
  Statement s = db.prepare(sql);
  s.step();
  return s.int64(0);
}

class StoreTest : public ::testing::Test {
 protected:
  StoreTest() : path_(dir_.file("store.db")) {
    prepare_database(path_);
    store_.emplace(path_);
  }
  SqliteStore& store() { return *store_; }

  TempDir dir_;
  std::string path_;
  std::optional<SqliteStore> store_;
};

using server_store = StoreTest;

TEST_F(server_store, SubmitCreatesAQueuedJobWithSeededRuns) {
  const JobConfigPtr c = small_config(3);
  const SubmitResult r = store().submit(c, std::nullopt);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(r.job.status, Status::queued);
  EXPECT_EQ(r.job.queue_position, 1);
  ASSERT_EQ(r.job.runs.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.job.runs[std::size_t(i)].seed, run_seed(*c, i));
    EXPECT_EQ(r.job.runs[std::size_t(i)].status, Status::queued);
  }
  EXPECT_EQ(r.job.config, c);  // the configuration parsed at submission, not parsed again
  EXPECT_EQ(job_config_to_json(*store().job(r.job.id)->config), job_config_to_json(*c));
  EXPECT_FALSE(r.job.best.has_value());
}

TEST_F(server_store, IdempotencyKeyReturnsTheSameJobOrConflicts) {
  const SubmitResult a = store().submit(small_config(), std::string("k1"));
  const SubmitResult b = store().submit(small_config(), std::string("k1"));
  EXPECT_FALSE(b.created);
  EXPECT_EQ(a.job.id, b.job.id);
  EXPECT_THROW(store().submit(small_config(3), std::string("k1")), IdempotencyConflict);
  EXPECT_NE(store().submit(small_config(), std::string("k2")).job.id, a.job.id);
}

TEST_F(server_store, ClaimsOldestJobFirstAndRunsInOrder) {
  const auto first = store().submit(small_config(2), std::nullopt).job.id;
  const auto second = store().submit(small_config(1), std::nullopt).job.id;
  auto a = store().claim();
  auto b = store().claim();
  auto c = store().claim();
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(std::make_pair(a->job_id, a->runs), std::make_pair(first, std::vector<int>{0}));
  EXPECT_EQ(std::make_pair(b->job_id, b->runs), std::make_pair(first, std::vector<int>{1}));
  EXPECT_EQ(std::make_pair(c->job_id, c->runs), std::make_pair(second, std::vector<int>{0}));
  EXPECT_FALSE(store().claim());
  EXPECT_EQ(store().job(first)->status, Status::running);
  EXPECT_TRUE(store().job(first)->started_at.has_value());
}

TEST_F(server_store, LockstepJobIsClaimedWhole) {
  const auto id = store().submit(small_config(3, StopWhenSolved::job), std::nullopt).job.id;
  auto unit = store().claim();
  ASSERT_TRUE(unit);
  EXPECT_EQ(unit->job_id, id);
  EXPECT_EQ(unit->runs, (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(store().claim());
}

TEST_F(server_store, QueuePositionCountsJobsAhead) {
  const auto a = store().submit(small_config(1), std::nullopt).job.id;
  const auto b = store().submit(small_config(1), std::nullopt).job.id;
  const auto c = store().submit(small_config(1), std::nullopt).job.id;
  EXPECT_EQ(store().job(c)->queue_position, 3);
  store().claim();  // a runs
  EXPECT_FALSE(store().job(a)->queue_position.has_value());
  EXPECT_EQ(store().job(b)->queue_position, 1);
  EXPECT_EQ(store().job(c)->queue_position, 2);
}

TEST_F(server_store, RecordWritesStatsBestAndFinishesTheJob) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  store().claim();
  store().claim();
  RunProgress p0 = generations(0, 1, 3);
  p0.best = BestGenome{{0.5, -0.25}, 13, 3};
  EXPECT_FALSE(store().record(unit(id), std::vector<RunProgress>{p0}));
  RunProgress p1 = generations(1, 1, 5);
  p1.best = BestGenome{{0.125}, 15, 5};
  p1.solved = true;
  p1.release_as = Status::completed;
  EXPECT_FALSE(store().record(unit(id), std::vector<RunProgress>{p1}));
  RunProgress last = generations(0, 4, 5);
  last.release_as = Status::completed;
  EXPECT_TRUE(store().record(unit(id), std::vector<RunProgress>{last}));

  const JobSummary j = *store().job(id);
  EXPECT_EQ(j.status, Status::completed);
  EXPECT_TRUE(j.finished_at.has_value());
  EXPECT_EQ(j.runs[0].generation, 5);
  EXPECT_EQ(j.runs[0].best, 13);
  EXPECT_EQ(j.runs[0].mean, 15.5);
  EXPECT_TRUE(j.runs[1].solved);
  EXPECT_EQ(j.best, 15);
  EXPECT_EQ(j.best_run, 1);

  const auto all = *store().stats(id, std::nullopt, std::nullopt, 100);
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(all[i].same_outcome(stats(0, int(i) + 1)));
  EXPECT_EQ(all[5].run, 1);
  EXPECT_EQ(all[0].elapsed_ms, 1.5);
  const auto page = *store().stats(id, 1, 2, 2);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].generation, 3);
  EXPECT_EQ(page[1].generation, 4);
  EXPECT_FALSE(store().stats(id + 1, std::nullopt, std::nullopt, 10).has_value());

  const auto best = *store().best(id, std::nullopt);
  EXPECT_EQ(best.run, 1);
  EXPECT_EQ(best.fitness, 15);
  EXPECT_EQ(best.genes, (std::vector<double>{0.125}));
  EXPECT_EQ(store().best(id, 0)->genes, (std::vector<double>{0.5, -0.25}));

  const auto events = store().events(id, 0, 1000);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, EventKind::end);
  EXPECT_EQ(nlohmann::json::parse(events.back().data)["status"], "completed");
  int generation_events = 0;
  for (const JobEvent& e : events) {
    if (e.kind != EventKind::generation) continue;
    ++generation_events;
    // Stored once, as the stats row: the event is rebuilt from it, byte for byte.
    ASSERT_TRUE(e.run && e.generation);
    EXPECT_EQ(e.data, to_json(stats(*e.run, *e.generation)).dump());
  }
  EXPECT_EQ(generation_events, 10);
  EXPECT_EQ(store().events(id, events[3].id, 2).front().id, events[4].id);
}

TEST_F(server_store, BestGenomeTiesGoToTheLowerRun) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  RunProgress p1 = generations(1, 1, 1);
  p1.best = BestGenome{{1.0}, 20, 1};
  RunProgress p0 = generations(0, 1, 1);
  p0.best = BestGenome{{2.0}, 20, 1};
  store().record(unit(id), std::vector<RunProgress>{p1, p0});
  EXPECT_EQ(store().best(id, std::nullopt)->run, 0);
  EXPECT_EQ(store().job(id)->best_run, 0);
}

TEST_F(server_store, CheckpointAndRewindForgetWhatCameAfter) {
  const auto id = store().submit(small_config(1), std::nullopt).job.id;
  store().claim();
  RunProgress p = generations(0, 1, 3);
  p.checkpoint = std::vector<std::uint8_t>{1, 2, 3};
  p.best = BestGenome{{0.75}, 13, 3};
  store().record(unit(id), std::vector<RunProgress>{p});
  RunProgress later = generations(0, 4, 6);
  later.best = BestGenome{{0.5}, 16, 6};
  store().record(unit(id), std::vector<RunProgress>{later});

  const auto cp = *store().checkpoint(unit(id), 0);
  EXPECT_EQ(cp.generation, 3);
  EXPECT_EQ(cp.data, (std::vector<std::uint8_t>{1, 2, 3}));

  store().rewind(unit(id), 0, 3, BestGenome{{0.75}, 13, 3});
  EXPECT_EQ(store().stats(id, std::nullopt, std::nullopt, 100)->size(), 3u);
  const JobSummary j = *store().job(id);
  EXPECT_EQ(j.runs[0].generation, 3);
  EXPECT_EQ(j.runs[0].best, 13);
  EXPECT_EQ(j.runs[0].mean, 13.5);
  EXPECT_EQ(store().best(id, 0)->genes, (std::vector<double>{0.75}));
  int generation_events = 0;
  for (const JobEvent& e : store().events(id, 0, 1000))
    generation_events += e.kind == EventKind::generation;
  EXPECT_EQ(generation_events, 3);
  // The regenerated generations go in again, once.
  store().record(unit(id), std::vector<RunProgress>{generations(0, 4, 6)});
  EXPECT_EQ(store().stats(id, std::nullopt, std::nullopt, 100)->size(), 6u);

  store().rewind(unit(id), 0, 0, BestGenome{});
  EXPECT_TRUE(store().stats(id, std::nullopt, std::nullopt, 100)->empty());
  EXPECT_FALSE(store().best(id, 0).has_value());
}

TEST_F(server_store, InterruptedRunsGoBackToTheQueue) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  store().claim();
  EXPECT_EQ(store().requeue_interrupted(), 1);
  auto again = store().claim();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->runs, std::vector<int>{0});
  EXPECT_EQ(store().job(id)->status, Status::running);
}

TEST_F(server_store, CancelStopsQueuedRunsAndWaitsForRunningOnes) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  store().claim();  // run 0 running, run 1 queued
  EXPECT_EQ(store().cancel(id), CancelResult::cancelled);
  JobSummary j = *store().job(id);
  EXPECT_EQ(j.status, Status::cancelled);
  EXPECT_EQ(j.runs[1].status, Status::cancelled);
  EXPECT_FALSE(j.finished_at.has_value());  // run 0 still to let go
  EXPECT_EQ(store().remove(id), DeleteResult::running);
  EXPECT_FALSE(store().claim());

  RunProgress p = generations(0, 1, 2);
  p.release_as = Status::queued;  // a shutdown racing the cancel: the run is cancelled anyway
  EXPECT_TRUE(store().record(unit(id), std::vector<RunProgress>{p}));
  j = *store().job(id);
  EXPECT_EQ(j.runs[0].status, Status::cancelled);
  EXPECT_TRUE(j.finished_at.has_value());
  EXPECT_EQ(store().stats(id, std::nullopt, std::nullopt, 10)->size(), 2u);
  EXPECT_EQ(store().events(id, 0, 1000).back().kind, EventKind::end);
  EXPECT_EQ(store().cancel(id), CancelResult::already_cancelled);
  EXPECT_EQ(store().remove(id), DeleteResult::deleted);
  EXPECT_FALSE(store().job(id).has_value());
  EXPECT_EQ(store().remove(id), DeleteResult::not_found);
  EXPECT_EQ(store().cancel(id), CancelResult::not_found);
}

TEST_F(server_store, CancellingAQueuedJobEndsItAtOnce) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  EXPECT_EQ(store().cancel(id), CancelResult::cancelled);
  EXPECT_TRUE(store().job(id)->finished_at.has_value());
  EXPECT_EQ(store().events(id, 0, 100).back().kind, EventKind::end);
  EXPECT_EQ(store().remove(id), DeleteResult::deleted);
}

TEST_F(server_store, FinishedJobsCannotBeCancelled) {
  const auto id = store().submit(small_config(1), std::nullopt).job.id;
  store().claim();
  RunProgress p = generations(0, 1, 5);
  p.release_as = Status::completed;
  store().record(unit(id), std::vector<RunProgress>{p});
  EXPECT_EQ(store().cancel(id), CancelResult::finished);
  EXPECT_FALSE(store().checkpoint(unit(id), 0).has_value());
}

TEST_F(server_store, FailedRunsFailTheJobWithTheReason) {
  const auto id = store().submit(small_config(1), std::nullopt).job.id;
  store().claim();
  store().fail(unit(id), "checkpoint unreadable");
  const JobSummary j = *store().job(id);
  EXPECT_EQ(j.status, Status::failed);
  EXPECT_EQ(j.error, "checkpoint unreadable");
}

TEST_F(server_store, JobsListNewestFirstByPages) {
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(store().submit(small_config(1), std::nullopt).job.id);
  const auto page1 = store().jobs(std::nullopt, 2, std::nullopt);
  ASSERT_EQ(page1.size(), 2u);
  EXPECT_EQ(page1[0].id, ids[4]);
  const auto page2 = store().jobs(std::nullopt, 2, page1.back().id);
  EXPECT_EQ(page2[0].id, ids[2]);
  store().cancel(ids[1]);
  const auto cancelled = store().jobs(Status::cancelled, 10, std::nullopt);
  ASSERT_EQ(cancelled.size(), 1u);
  EXPECT_EQ(cancelled[0].id, ids[1]);
  const StoreCounts c = store().counts();
  EXPECT_EQ(c.jobs_by_status[std::size_t(Status::queued)].second, 4);
  EXPECT_EQ(c.runs_queued, 4);
}

TEST_F(server_store, TwoStoresOnOneFileSeeEachOthersWrites) {
  SqliteStore other(path_);
  const auto id = store().submit(small_config(1), std::nullopt).job.id;
  EXPECT_TRUE(other.job_exists(id));
  // A store that did not see the submission parses the stored configuration, once.
  const JobConfigPtr read = other.job(id)->config;
  ASSERT_TRUE(read);
  EXPECT_EQ(job_config_to_json(*read), job_config_to_json(*small_config(1)));
  EXPECT_EQ(other.job(id)->config, read);
  EXPECT_EQ(other.claim()->config, read);
}

TEST_F(server_store, ConnectionsAreSharedBetweenThreads) {
  const auto id = store().submit(small_config(1), std::nullopt).job.id;
  std::vector<std::thread> threads;
  std::atomic<int> seen{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 20; ++i) seen += store().job_exists(id);
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(seen.load(), 80);
}

// Migration 2 stores a generation once: a version 1 database's events read back byte for byte,
// with the same ids, after the upgrade drops their copies of the statistics.
TEST(server_store_migration, GenerationEventsSurviveTheUpgradeUnchanged) {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  prepare_database(path, embedded_migrations().first(1));
  const std::string status_data = R"({"job":1,"status":"queued"})";
  const std::string generation_data = to_json(stats(0, 1)).dump();
  {
    Database db(path, Database::Mode::read_write_create);
    db.configure_for_use();
    db.prepare("INSERT INTO jobs (name, status, config, stop_when_solved) "
               "VALUES ('v1', 'running', ?, 'run')")
        .bind(1, job_config_to_json(*small_config(1)).dump())
        .run();
    db.exec("INSERT INTO runs (job_id, run, seed, status, generation) "
            "VALUES (1, 0, 11, 'running', 1)");
    const GenerationStats g = stats(0, 1);
    db.prepare("INSERT INTO stats VALUES (1, 0, 1, ?, ?, ?, ?, ?, 0, ?, ?)")
        .bind(1, g.best).bind(2, g.mean).bind(3, g.min).bind(4, g.median).bind(5, g.std)
        .bind(6, std::int64_t(g.agent_steps)).bind(7, g.elapsed_ms)
        .run();
    db.prepare("INSERT INTO events (job_id, kind, data) VALUES (1, 'status', ?)")
        .bind(1, status_data)
        .run();
    db.prepare("INSERT INTO events (job_id, kind, run, generation, data) "
               "VALUES (1, 'generation', 0, 1, ?)")
        .bind(1, generation_data)
        .run();
  }
  EXPECT_EQ(prepare_database(path).version, 3);  // the newest migration (0003: idempotency responses)
  EXPECT_EQ(count_rows(path, "SELECT count(*) FROM events WHERE data IS NULL"), 1);
  SqliteStore store(path);
  const auto events = store.events(1, 0, 10);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].id, 1);
  EXPECT_EQ(events[0].data, status_data);
  EXPECT_EQ(events[1].id, 2);
  EXPECT_EQ(events[1].kind, EventKind::generation);
  EXPECT_EQ(events[1].data, generation_data);
}

}  // namespace
}  // namespace ala::daemon

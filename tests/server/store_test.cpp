// What only the SQLite store does: every run left running goes back to the queue at start-up
// (one process owns the file), two stores share one file, sessions are shared between threads,
// and a migrated database reads back unchanged. The answers both stores give are the JobStore
// contract's (job_store_contract_test.cpp).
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

TEST_F(server_store, InterruptedRunsGoBackToTheQueue) {
  const auto id = store().submit(small_config(2), std::nullopt).job.id;
  store().claim();
  EXPECT_EQ(store().requeue_interrupted(), 1);
  auto again = store().claim();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->runs, std::vector<int>{0});
  EXPECT_EQ(store().job(id)->status, Status::running);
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
    db.prepare(
          "INSERT INTO jobs (name, status, config, stop_when_solved) "
          "VALUES ('v1', 'running', ?, 'run')")
        .bind(1, job_config_to_json(*small_config(1)).dump())
        .run();
    db.exec(
        "INSERT INTO runs (job_id, run, seed, status, generation) "
        "VALUES (1, 0, 11, 'running', 1)");
    const GenerationStats g = stats(0, 1);
    db.prepare("INSERT INTO stats VALUES (1, 0, 1, ?, ?, ?, ?, ?, 0, ?, ?)")
        .bind(1, g.best)
        .bind(2, g.mean)
        .bind(3, g.min)
        .bind(4, g.median)
        .bind(5, g.std)
        .bind(6, std::int64_t(g.agent_steps))
        .bind(7, g.elapsed_ms)
        .run();
    db.prepare("INSERT INTO events (job_id, kind, data) VALUES (1, 'status', ?)")
        .bind(1, status_data)
        .run();
    db.prepare(
          "INSERT INTO events (job_id, kind, run, generation, data) "
          "VALUES (1, 'generation', 0, 1, ?)")
        .bind(1, generation_data)
        .run();
  }
  EXPECT_EQ(prepare_database(path).version, int(embedded_migrations().size()));  // the newest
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

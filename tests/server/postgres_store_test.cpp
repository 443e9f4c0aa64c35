// What only the PostgreSQL store does, on a real server (TempPostgres): the schema's preparation
// and refusals, claims that skip what another node holds, leases that expire and are renewed,
// and fencing by attempt. The answers both stores give are the JobStore contract's
// (job_store_contract_test.cpp).
#include "daemon/store/postgres/postgres_store.hpp"

#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

#include "daemon/store/postgres/postgres_schema.hpp"
#include "store_values.hpp"
#include "temp_dir.hpp"
#include "temp_postgres.hpp"

namespace ala::daemon {
namespace {

using namespace std::chrono_literals;
using testing::PostgresTest;

JobConfigPtr small_config(int runs = 2, StopWhenSolved mode = StopWhenSolved::run) {
  nlohmann::json j = {{"runs", runs},
                      {"seed", 11},
                      {"stop_when_solved", mode == StopWhenSolved::run ? "run" : "job"},
                      {"ga", {{"population", 10}, {"max_generations", 5}}}};
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

using testing::generations;
using testing::stats;

std::vector<std::uint8_t> checkpoint_bytes(int seed) {
  std::vector<std::uint8_t> data(300000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::uint8_t(i * 31 + std::size_t(seed));
  return data;
}

class PostgresStoreTest : public PostgresTest {
 protected:
  void SetUp() override {
    PostgresTest::SetUp();
    if (IsSkipped()) return;
    prepare_postgres(url());
  }
  PostgresNode node(const std::string& id, std::chrono::milliseconds lease = 30s) {
    return PostgresNode{url(), id, lease};
  }
  void sql(const std::string& statement) {
    pqxx::connection c(url());
    pqxx::nontransaction tx(c);
    tx.exec(statement);
  }
};

using server_postgres_store = PostgresStoreTest;

TEST_F(server_postgres_store, PreparesOnceAndRefusesOtherDatabases) {
  const PreparedDatabase again = prepare_postgres(url());
  const int newest = int(embedded_postgres_migrations().size());  // 0004: test-world statistics
  EXPECT_EQ(newest, 4);
  EXPECT_EQ(again.version_before, newest);
  EXPECT_EQ(again.version, newest);

  const std::string other = server_->create_database("pg_other_app");
  {
    pqxx::connection c(other);
    pqxx::nontransaction tx(c);
    tx.exec("CREATE TABLE customers (id int)");
  }
  try {
    prepare_postgres(other);
    FAIL() << "a foreign database was accepted";
  } catch (const SchemaRefused& e) {
    EXPECT_NE(std::string(e.what()).find("not an ALA database"), std::string::npos) << e.what();
  }

  sql("UPDATE ala_schema SET version = 99");
  try {
    prepare_postgres(url());
    FAIL() << "a newer schema was accepted";
  } catch (const SchemaRefused& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST_F(server_postgres_store, NodesStartingTogetherMigrateOnce) {
  const std::string fresh = server_->create_database("pg_fresh");
  std::vector<std::thread> nodes;
  std::atomic<int> migrated{0}, failed{0};
  for (int i = 0; i < 4; ++i)
    nodes.emplace_back([&] {
      try {
        if (prepare_postgres(fresh).version_before == 0) ++migrated;
      } catch (const std::exception&) {
        ++failed;
      }
    });
  for (auto& t : nodes) t.join();
  EXPECT_EQ(migrated.load(), 1);
  EXPECT_EQ(failed.load(), 0);
}

TEST_F(server_postgres_store, RedactsPasswords) {
  EXPECT_EQ(redacted_url("postgresql://ala:secret@db:5432/ala"),
            "postgresql://ala:***@db:5432/ala");
  EXPECT_EQ(redacted_url("postgresql://ala@db/ala"), "postgresql://ala@db/ala");
  EXPECT_TRUE(is_postgres_url("postgres://x"));
  EXPECT_FALSE(is_postgres_url("./ala.db"));
}

TEST_F(server_postgres_store, CheckpointsRoundTrip) {
  PostgresStore pg(node("n1"));
  pg.submit(small_config(1), std::nullopt);
  auto unit = pg.claim();
  ASSERT_TRUE(unit);
  RunProgress p = generations(0, 1, 4);
  p.checkpoint = checkpoint_bytes(7);
  std::vector<RunProgress> batch{p};
  pg.record(*unit, batch);
  auto c = pg.checkpoint(*unit, 0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->generation, 4);
  EXPECT_EQ(c->data, checkpoint_bytes(7));
}

// While one node's claim holds a run (its transaction still open), another node's claim
// takes the next one instead of waiting.
TEST_F(server_postgres_store, ClaimsSkipWhatAnotherNodeHolds) {
  PostgresStore a(node("a")), b(node("b"));
  a.submit(small_config(3), std::nullopt);
  pqxx::connection c(url());
  pqxx::work holder(c);
  holder.exec("SELECT * FROM runs WHERE job_id = 1 AND run = 0 FOR UPDATE");
  auto first = a.claim();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->runs, std::vector<int>{1});
  holder.abort();
  auto second = b.claim();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->runs, std::vector<int>{0});
  auto third = b.claim();
  ASSERT_TRUE(third);
  EXPECT_EQ(third->runs, std::vector<int>{2});
  EXPECT_FALSE(a.claim().has_value());
}

TEST_F(server_postgres_store, ManyNodesClaimEachRunOnce) {
  PostgresStore setup(node("setup"));
  for (int j = 0; j < 5; ++j) setup.submit(small_config(8), std::nullopt);
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, int>> claimed;
  std::vector<std::thread> nodes;
  for (int n = 0; n < 4; ++n)
    nodes.emplace_back([&, n] {
      PostgresStore s(node("node" + std::to_string(n)));
      while (auto u = s.claim()) {
        std::lock_guard lock(mutex);
        claimed.emplace_back(u->job_id, u->runs.front());
      }
    });
  for (auto& t : nodes) t.join();
  std::sort(claimed.begin(), claimed.end());
  ASSERT_EQ(claimed.size(), 40u);
  EXPECT_EQ(std::adjacent_find(claimed.begin(), claimed.end()), claimed.end());
}

// A node that stalls past its lease loses the run: another node claims it (attempt 2), and the
// stalled node's writes are refused, whatever they are.
TEST_F(server_postgres_store, AnExpiredLeaseIsTakenOverAndTheOldAttemptFenced) {
  PostgresStore a(node("a", 300ms)), b(node("b", 30s));
  a.submit(small_config(1), std::nullopt);
  auto old = a.claim();
  ASSERT_TRUE(old);
  std::vector<RunProgress> batch{generations(0, 1, 2)};
  a.record(*old, batch);
  EXPECT_FALSE(b.claim().has_value()) << "a live lease was taken";
  std::this_thread::sleep_for(500ms);
  auto taken = b.claim();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->attempt, 2);
  b.rewind(*taken, 0, 0, BestGenome{});

  std::vector<RunProgress> late{generations(0, 1, 3)};
  late[0].checkpoint = checkpoint_bytes(3);
  late[0].release_as = Status::completed;
  EXPECT_THROW(a.record(*old, late), LeaseLost);
  EXPECT_THROW(a.rewind(*old, 0, 0, BestGenome{}), LeaseLost);
  EXPECT_THROW(a.fail(*old, "stale"), LeaseLost);
  EXPECT_EQ(b.stats(1, std::nullopt, std::nullopt, 100)->size(), 0u);
  EXPECT_FALSE(b.checkpoint(*taken, 0).has_value());
  EXPECT_EQ(b.job(1)->runs[0].status, Status::running);

  std::vector<RunProgress> fresh{generations(0, 1, 5)};
  fresh[0].release_as = Status::completed;
  EXPECT_TRUE(b.record(*taken, fresh));
  EXPECT_EQ(b.stats(1, std::nullopt, std::nullopt, 100)->size(), 5u);
  EXPECT_EQ(b.job(1)->status, Status::completed);
}

TEST_F(server_postgres_store, RenewedLeasesAreNotTaken) {
  PostgresStore a(node("a", 400ms)), b(node("b"));
  a.submit(small_config(1), std::nullopt);
  auto unit = a.claim();
  ASSERT_TRUE(unit);
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(150ms);
    EXPECT_EQ(a.renew_leases(), 1);
    EXPECT_FALSE(b.claim().has_value()) << "after " << (i + 1) * 150 << " ms";
  }
  EXPECT_EQ(b.requeue_interrupted(), 0);
  std::this_thread::sleep_for(600ms);
  EXPECT_EQ(b.requeue_interrupted(), 1);
  EXPECT_EQ(a.renew_leases(), 0);
  std::vector<RunProgress> batch{generations(0, 1, 1)};
  EXPECT_THROW(a.record(*unit, batch), LeaseLost);
}

// Issue 24: a worker drops its unit when a call of it fails (the server restarted); the node
// must stop renewing that unit's runs, or their lease never expires and no node takes them.
TEST_F(server_postgres_store, AUnitWhoseCallFailedIsNoLongerRenewed) {
  PostgresStore a(node("a", 400ms)), b(node("b"));
  a.submit(small_config(1), std::nullopt);
  auto unit = a.claim();
  ASSERT_TRUE(unit);
  EXPECT_EQ(a.renew_leases(), 1);
  // A call of the unit that fails: a rewind of a run the unit does not hold.
  EXPECT_THROW(a.rewind(*unit, 7, 0, BestGenome{}), LeaseLost);
  EXPECT_EQ(a.renew_leases(), 0);
  std::this_thread::sleep_for(600ms);
  auto taken = b.claim();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->attempt, unit->attempt + 1);
}

TEST_F(server_postgres_store, LockstepJobIsClaimedWholeOrNotAtAll) {
  PostgresStore a(node("a", 300ms)), b(node("b"));
  a.submit(small_config(3, StopWhenSolved::job), std::nullopt);
  auto unit = a.claim();
  ASSERT_TRUE(unit);
  EXPECT_EQ(unit->runs, (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(b.claim().has_value());
  std::this_thread::sleep_for(500ms);
  auto taken = b.claim();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->runs, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(taken->attempt, 2);
}

// Events of one job committed by two nodes at once come out in id order, each once.
TEST_F(server_postgres_store, EventIdsOfAJobAreCommittedInOrder) {
  PostgresStore setup(node("setup"));
  setup.submit(small_config(2), std::nullopt);
  std::vector<WorkUnit> units{*setup.claim(), *setup.claim()};
  std::atomic<bool> done{false};
  std::vector<std::int64_t> seen;
  std::thread reader([&] {
    PostgresStore r(node("reader"));
    std::int64_t last = 0;
    while (!done) {
      for (const JobEvent& e : r.events(1, last, 1000)) {
        seen.push_back(e.id);
        last = e.id;
      }
    }
    for (const JobEvent& e : r.events(1, last, 100000)) seen.push_back(e.id);
  });
  std::vector<std::thread> writers;
  for (int w = 0; w < 2; ++w)
    writers.emplace_back([&, w] {
      PostgresStore s(node("w" + std::to_string(w)));
      for (int g = 1; g <= 60; ++g) {
        std::vector<RunProgress> batch{generations(w, g, g)};
        s.record(units[std::size_t(w)], batch);
      }
    });
  for (auto& t : writers) t.join();
  done = true;
  reader.join();
  const auto all = setup.events(1, 0, 100000);
  ASSERT_EQ(seen.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(seen[i], all[i].id);
}

}  // namespace
}  // namespace ala::daemon

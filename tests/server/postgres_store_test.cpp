// PostgresStore on a real PostgreSQL server (TempPostgres): the schema's preparation and
// refusals, the same answers as the SQLite store for the same calls, claims that skip what
// another node holds, leases that expire and are renewed, and fencing by attempt.
#include "daemon/store/postgres/postgres_store.hpp"

#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

#include "daemon/http/views.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "daemon/store/postgres/postgres_schema.hpp"
#include "temp_dir.hpp"
#include "temp_postgres.hpp"

namespace ala::daemon {
namespace {

using namespace std::chrono_literals;
using testing::PostgresTest;
using testing::TempDir;

JobConfigPtr small_config(int runs = 2, StopWhenSolved mode = StopWhenSolved::run) {
  nlohmann::json j = {{"runs", runs},
                      {"seed", 11},
                      {"stop_when_solved", mode == StopWhenSolved::run ? "run" : "job"},
                      {"ga", {{"population", 10}, {"max_generations", 5}}}};
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

// Values that only survive a round trip bit for bit if nothing rounds them.
GenerationStats stats(int run, int generation) {
  GenerationStats s;
  s.run = run;
  s.generation = generation;
  s.best = 10 + generation + (generation % 2 ? 0.5 : 0.0);  // a mean over lives need not be whole
  s.mean = 10.0 / 3.0 + generation;
  s.min = 10.25;
  s.median = 0.1 + 0.2;
  s.std = 1e-300 * generation;
  s.solved = generation % 2;
  s.agent_steps = 5'000'000'000ull + std::uint64_t(generation);
  s.elapsed_ms = 1.0 / 7.0;
  if (generation % 2) {  // test-world figures, and generations without them
    s.test_mean = 1.0 / 3.0 + generation;
    s.test_survived = 0.1 * generation;
  }
  return s;
}

RunProgress generations(int run, int from, int to) {
  RunProgress p;
  p.run = run;
  for (int g = from; g <= to; ++g) p.stats.push_back(stats(run, g));
  return p;
}

BestGenome genome(int fitness, int generation) {
  BestGenome b;
  b.fitness = fitness;
  b.generation = generation;
  for (int i = 0; i < 40; ++i) b.genes.push_back(std::sin(i + fitness) / 3.0);
  return b;
}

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
  EXPECT_EQ(redacted_url("postgresql://ala:secret@db:5432/ala"), "postgresql://ala:***@db:5432/ala");
  EXPECT_EQ(redacted_url("postgresql://ala@db/ala"), "postgresql://ala@db/ala");
  EXPECT_TRUE(is_postgres_url("postgres://x"));
  EXPECT_FALSE(is_postgres_url("./ala.db"));
}

// The same calls on the SQLite store and on this one give the same answers (timestamps and
// wall times aside, which depend on the clock).
TEST_F(server_postgres_store, AnswersAsTheSqliteStoreDoes) {
  TempDir dir;
  const std::string path = dir.file("twin.db");
  prepare_database(path);
  SqliteStore lite(path);
  PostgresStore pg(node("n1"));

  auto same_job = [&](std::int64_t id) {
    auto a = lite.job(id);
    auto b = pg.job(id);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) return;
    nlohmann::json ja = to_json(*a), jb = to_json(*b);
    for (auto* j : {&ja, &jb}) {
      for (const char* k : {"created_at", "started_at", "finished_at"}) (*j)[k] = j->contains(k) && !(*j)[k].is_null();
      for (auto& r : (*j)["runs"])
        for (const char* k : {"started_at", "finished_at", "wall_ms"}) r[k] = !r[k].is_null();
    }
    EXPECT_EQ(ja.dump(), jb.dump());
  };
  auto same_events = [&](std::int64_t id) {
    auto a = lite.events(id, 0, 10000);
    auto b = pg.events(id, 0, 10000);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].kind, b[i].kind);
      EXPECT_EQ(a[i].run, b[i].run);
      EXPECT_EQ(a[i].generation, b[i].generation);
      EXPECT_EQ(a[i].data, b[i].data);
    }
  };

  const std::vector<std::pair<JobConfigPtr, std::optional<std::string>>> submissions = {
      {small_config(3), "key"}, {small_config(2, StopWhenSolved::job), std::nullopt}};
  for (const auto& [config, key] : submissions) {
    const auto ra = lite.submit(config, key);
    const auto rb = pg.submit(config, key);
    EXPECT_EQ(ra.job.id, rb.job.id);
  }
  EXPECT_THROW(pg.submit(small_config(5), std::string("key")), IdempotencyConflict);
  EXPECT_FALSE(pg.submit(small_config(3), std::string("key")).created);

  // Job 1: run 0 improves and checkpoints, run 1 completes, run 2 is cancelled while queued.
  auto ua = lite.claim();
  auto ub = pg.claim();
  ASSERT_TRUE(ua && ub);
  EXPECT_EQ(ua->runs, ub->runs);
  EXPECT_EQ(ub->attempt, 1);
  EXPECT_EQ(job_config_to_json(*ub->config), job_config_to_json(*ua->config));
  RunProgress p0 = generations(0, 1, 3);
  p0.best = genome(14, 2);
  p0.checkpoint = checkpoint_bytes(1);
  std::vector<RunProgress> batch{p0};
  EXPECT_FALSE(lite.record(*ua, batch));
  EXPECT_FALSE(pg.record(*ub, batch));
  auto ua1 = lite.claim();
  auto ub1 = pg.claim();
  ASSERT_TRUE(ua1 && ub1);
  EXPECT_EQ(ua1->runs, ub1->runs);
  RunProgress p1 = generations(1, 1, 5);
  p1.best = genome(20, 5);
  p1.solved = true;
  p1.release_as = Status::completed;
  batch = {p1};
  lite.record(*ua1, batch);
  pg.record(*ub1, batch);
  same_job(1);
  EXPECT_EQ(lite.cancel(1), CancelResult::cancelled);
  EXPECT_EQ(pg.cancel(1), CancelResult::cancelled);
  EXPECT_EQ(pg.cancel(1), CancelResult::already_cancelled);
  same_job(1);
  // Run 0 rewinds to generation 2, then lets go: the job ends cancelled.
  lite.rewind(*ua, 0, 2, genome(14, 2));
  pg.rewind(*ub, 0, 2, genome(14, 2));
  RunProgress release;
  release.run = 0;
  release.release_as = Status::queued;
  batch = {release};
  EXPECT_TRUE(lite.record(*ua, batch));
  EXPECT_TRUE(pg.record(*ub, batch));
  same_job(1);
  same_events(1);
  EXPECT_EQ(lite.stats(1, std::nullopt, std::nullopt, 100)->size(), 7u);
  auto sa = *lite.stats(1, std::nullopt, std::nullopt, 100);
  auto sb = *pg.stats(1, std::nullopt, std::nullopt, 100);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(to_json(sa[i]).dump(), to_json(sb[i]).dump());
  EXPECT_EQ(sb[0].std, stats(0, 1).std);
  EXPECT_EQ(sb[0].best, 11.5);
  EXPECT_EQ(sb[0].test_mean, stats(0, 1).test_mean);
  EXPECT_FALSE(sb[1].test_mean.has_value());
  EXPECT_EQ(sb[0].agent_steps, stats(0, 1).agent_steps);
  EXPECT_EQ(pg.stats(1, 1, 3, 10)->size(), 2u);
  EXPECT_FALSE(pg.stats(42, std::nullopt, std::nullopt, 10).has_value());
  auto ba = lite.best(1, std::nullopt);
  auto bb = pg.best(1, std::nullopt);
  ASSERT_TRUE(ba && bb);
  EXPECT_EQ(bb->genes, ba->genes);
  EXPECT_EQ(bb->run, 1);
  EXPECT_EQ(pg.best(1, 0)->generation, 2);

  // Job 2, lockstep: claimed whole; a failure fails it.
  auto la = lite.claim();
  auto lb = pg.claim();
  ASSERT_TRUE(la && lb);
  EXPECT_EQ(lb->runs, (std::vector<int>{0, 1}));
  lite.fail(*la, "boom");
  pg.fail(*lb, "boom");
  same_job(2);
  same_events(2);
  EXPECT_FALSE(pg.claim().has_value());

  EXPECT_EQ(lite.remove(2), DeleteResult::deleted);
  EXPECT_EQ(pg.remove(2), DeleteResult::deleted);
  EXPECT_EQ(pg.remove(2), DeleteResult::not_found);
  EXPECT_FALSE(pg.job_exists(2));
  const StoreCounts ca = lite.counts(), cb = pg.counts();
  EXPECT_EQ(ca.jobs_by_status, cb.jobs_by_status);
  EXPECT_EQ(pg.jobs(std::nullopt, 10, std::nullopt).size(), 1u);
  EXPECT_EQ(pg.jobs(Status::cancelled, 10, std::nullopt).size(), 1u);
  EXPECT_EQ(pg.jobs(std::nullopt, 10, 1).size(), 0u);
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

// The PostgreSQL store's studies on a real server (TempPostgres): the same answers as the SQLite
// store for the same calls (the study, its jobs' tags, idempotency, outcomes, cancel and
// delete), and a study shared by two nodes: a run claimed on one node is seen running by the
// other, a cancel on one node reaches the runs of the other (its job is cancelled, the NOTIFY
// is sent, and the unit's release ends the study), and a delete waits for the other node's run.
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>

#include "daemon/http/study_views.hpp"
#include "daemon/http/views.hpp"
#include "daemon/store/postgres/postgres_notifications.hpp"
#include "daemon/store/postgres/postgres_schema.hpp"
#include "daemon/store/postgres/postgres_store.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "temp_dir.hpp"
#include "temp_postgres.hpp"

namespace ala::daemon {
namespace {

using namespace std::chrono_literals;
using testing::PostgresTest;
using testing::TempDir;

StudyPtr small_study(int seeds = 3) {
  const auto j = nlohmann::ordered_json::parse(R"({
    "name": "s", "seed": 5, "seeds": )" + std::to_string(seeds) +
                                               R"(, "runs_per_job": 2,
    "base": {"ga": {"population": 10, "max_generations": 4}},
    "variants": {"zeta": {}, "alpha": {"world": {"topology": "bounded"}}}})");
  return std::make_shared<const study::Study>(study::parse_study(j));
}

GenerationStats stats(int run, int generation, int solved) {
  GenerationStats s;
  s.run = run;
  s.generation = generation;
  s.best = 20 + generation;
  s.mean = 12.5 + 1.0 / 3.0;
  s.solved = solved;
  s.agent_steps = 100 + std::uint64_t(generation);
  s.elapsed_ms = 2.0;
  s.test_mean = 10.25 + generation;  // the outcome takes the last generation's
  s.test_survived = 0.25 * generation;
  return s;
}

// Run `unit`'s first run solves at generation 2 and completes.
std::vector<RunProgress> solved_at_2(const WorkUnit& unit) {
  RunProgress p;
  p.run = unit.runs[0];
  p.stats = {stats(p.run, 1, 0), stats(p.run, 2, 1)};
  p.solved = true;
  p.release_as = Status::completed;
  return {p};
}

// A study's view without the times the two stores wrote with their own clocks.
nlohmann::ordered_json timeless(nlohmann::ordered_json v) {
  v.erase("created_at");
  return v;
}

class PostgresStudyTest : public PostgresTest {
 protected:
  void SetUp() override {
    PostgresTest::SetUp();
    if (IsSkipped()) return;
    prepare_postgres(url());
  }
  PostgresNode node(const std::string& id) { return PostgresNode{url(), id, 30s}; }
  std::int64_t count(const std::string& query) {
    pqxx::connection c(url());
    pqxx::nontransaction tx(c);
    return tx.exec(query)[0][0].as<std::int64_t>();
  }
};

using server_postgres_study_store = PostgresStudyTest;

TEST_F(server_postgres_study_store, AnswersAsTheSqliteStoreDoes) {
  TempDir dir;
  const std::string path = dir.file("lite.db");
  prepare_database(path);
  SqliteStore lite(path);
  PostgresStore pg(node("n1"));

  const StudySubmitResult a = lite.submit_study(small_study(), std::string("k1"));
  const StudySubmitResult b = pg.submit_study(small_study(), std::string("k1"));
  EXPECT_TRUE(b.created);
  ASSERT_EQ(b.study.jobs.size(), 4u);
  EXPECT_EQ(timeless(study_summary_view(b.study)).dump(),
            timeless(study_summary_view(a.study)).dump());
  // Every job tagged, with the same name, runs and seeds.
  for (const StudyJobState& j : b.study.jobs) {
    nlohmann::json ja = to_json(*lite.job(j.job_id)), jb = to_json(*pg.job(j.job_id));
    for (auto* v : {&ja, &jb}) v->erase("created_at");
    EXPECT_EQ(ja.dump(), jb.dump());
    ASSERT_TRUE(jb.contains("study"));
  }
  EXPECT_EQ(pg.job(b.study.jobs[3].job_id)->study->job, 3);
  EXPECT_EQ(pg.job(b.study.jobs[3].job_id)->name, "s/alpha");
  EXPECT_EQ(count("SELECT count(*) FROM runs"), 6);

  // Idempotency: the same study again is the first one; another definition is refused.
  const StudySubmitResult replay = pg.submit_study(small_study(), std::string("k1"));
  EXPECT_FALSE(replay.created);
  EXPECT_EQ(replay.study.id, b.study.id);
  EXPECT_THROW(pg.submit_study(small_study(4), std::string("k1")), IdempotencyConflict);
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 4);

  // A fresh node (its cache empty) reads the definition back in its order.
  PostgresStore other(node("n2"));
  const auto read = other.study(b.study.id);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->study->variants[0].name, "zeta");
  EXPECT_EQ(study::study_to_json(*read->study), study::study_to_json(*small_study()));
  EXPECT_EQ(other.job(b.study.jobs[0].job_id)->study->study->name, "s");

  // Outcomes: from completed runs only, with the same figures.
  EXPECT_EQ(pg.study_outcomes(b.study.id)->size(), 0u);
  EXPECT_FALSE(pg.study_outcomes(b.study.id + 1));
  const auto ua = lite.claim();
  const auto ub = pg.claim();
  ASSERT_TRUE(ua && ub);
  ASSERT_EQ(ub->job_id, b.study.jobs[0].job_id);
  lite.record(*ua, solved_at_2(*ua));
  pg.record(*ub, solved_at_2(*ub));
  const auto oa = *lite.study_outcomes(a.study.id);
  const auto ob = *pg.study_outcomes(b.study.id);
  ASSERT_EQ(ob.size(), 1u);
  ASSERT_EQ(oa.size(), 1u);
  EXPECT_EQ(ob[0].job, oa[0].job);
  EXPECT_EQ(ob[0].run, oa[0].run);
  EXPECT_EQ(ob[0].seed, 5u);
  EXPECT_EQ(ob[0].solved, true);
  EXPECT_EQ(ob[0].generations, 2);
  EXPECT_EQ(ob[0].best_score, oa[0].best_score);
  EXPECT_EQ(ob[0].test_mean, oa[0].test_mean);
  EXPECT_EQ(ob[0].test_mean, 12.25);
  EXPECT_EQ(ob[0].test_survived, 0.5);
  EXPECT_EQ(ob[0].test_survived, oa[0].test_survived);
  EXPECT_EQ(ob[0].mean, oa[0].mean);
  EXPECT_EQ(ob[0].mean, 12.5 + 1.0 / 3.0);
  EXPECT_EQ(ob[0].agent_steps, 101u + 102u);
  EXPECT_EQ(ob[0].wall_ms, 4.0);
  EXPECT_EQ(study_status(*pg.study(b.study.id)), Status::running);

  // Listing, newest first, and before=.
  pg.submit_study(small_study(1), std::nullopt);
  const auto listed = pg.studies({}, 10, std::nullopt);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_GT(listed[0].id, listed[1].id);
  EXPECT_EQ(pg.studies({}, 10, listed[0].id).size(), 1u);
  EXPECT_EQ(pg.studies({}, 1, std::nullopt).size(), 1u);

  // Cancel and delete, as the SQLite store answers them.
  EXPECT_EQ(pg.cancel_study(b.study.id), lite.cancel_study(a.study.id));
  EXPECT_EQ(timeless(study_summary_view(*pg.study(b.study.id))).dump(),
            timeless(study_summary_view(*lite.study(a.study.id))).dump());
  EXPECT_EQ(pg.cancel_study(b.study.id), CancelResult::already_cancelled);
  EXPECT_EQ(pg.delete_study(b.study.id), DeleteResult::deleted);
  EXPECT_EQ(pg.delete_study(b.study.id), DeleteResult::not_found);
  EXPECT_EQ(pg.cancel_study(b.study.id), CancelResult::not_found);
  EXPECT_FALSE(pg.study(b.study.id));
  EXPECT_FALSE(pg.job(b.study.jobs[0].job_id));
  // Only the second study's 2 jobs are left.
  EXPECT_EQ(count("SELECT count(*) FROM jobs WHERE study_id IS NOT NULL"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM stats"), 0);
}

TEST_F(server_postgres_study_store, TwoNodesShareAStudy) {
  PostgresStore a(node("a")), b(node("b"));
  std::atomic<int> cancels{0};
  std::atomic<std::int64_t> cancelled_job{0};
  PostgresNotifications ear(url(), {[](std::int64_t) {}, [] {},
                                    [&](std::int64_t job) {
                                      cancelled_job = job;
                                      ++cancels;
                                    }});
  ear.start();
  const StudySubmitResult s = a.submit_study(small_study(), std::nullopt);
  // Node B claims the first job's runs one by one: the study's jobs are B's to work on too.
  const auto u0 = b.claim();
  const auto u1 = b.claim();
  ASSERT_TRUE(u0 && u1);
  EXPECT_EQ(u0->job_id, s.study.jobs[0].job_id);
  EXPECT_EQ(u1->job_id, s.study.jobs[0].job_id);
  b.record(*u0, solved_at_2(*u0));
  // A sees what B did.
  EXPECT_EQ(study_status(*a.study(s.study.id)), Status::running);
  EXPECT_EQ(a.study_outcomes(s.study.id)->size(), 1u);
  // A cannot delete the study while B's run runs.
  EXPECT_EQ(a.delete_study(s.study.id), DeleteResult::running);
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 4);
  // A cancels: every unfinished job is cancelled, each cancel is announced to every node.
  EXPECT_EQ(a.cancel_study(s.study.id), CancelResult::cancelled);
  const auto after = b.study(s.study.id);
  EXPECT_TRUE(after->cancelled);
  for (const StudyJobState& j : after->jobs) EXPECT_EQ(j.status, Status::cancelled) << j.job;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (cancels < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(cancels, 4);  // the 4 jobs
  // B's running run lets go as it would on hearing the cancel; the study then ends cancelled.
  RunProgress release;
  release.run = u1->runs[0];
  release.release_as = Status::queued;  // turned into cancelled: the job was cancelled
  EXPECT_TRUE(b.record(*u1, std::vector<RunProgress>{release}));
  EXPECT_EQ(study_status(*a.study(s.study.id)), Status::cancelled);
  EXPECT_EQ(b.job(s.study.jobs[0].job_id)->runs[1].status, Status::cancelled);
  EXPECT_FALSE(b.claim().has_value());
  // The completed run's outcome survives the cancel; B deletes what A made.
  EXPECT_EQ(a.study_outcomes(s.study.id)->size(), 1u);
  EXPECT_EQ(b.delete_study(s.study.id), DeleteResult::deleted);
  EXPECT_FALSE(a.study(s.study.id));
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM runs"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM events"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM studies"), 0);
  ear.stop();
}

// A delete that comes while another node's claim holds a run of the study waits for the claim
// and then refuses; it never deletes a run that a node has just taken.
TEST_F(server_postgres_study_store, DeleteWaitsForAClaimInFlight) {
  PostgresStore a(node("a"));
  const StudySubmitResult s = a.submit_study(small_study(), std::nullopt);
  pqxx::connection c(url());
  pqxx::work claim(c);  // a claim on another node, not yet committed
  claim.exec("SELECT * FROM runs WHERE job_id = 1 AND run = 0 FOR UPDATE");
  claim.exec(
      "UPDATE runs SET status = 'running', attempt = 1, lease_owner = 'other', "
      "lease_expires_at = now() + interval '1 minute' WHERE job_id = 1 AND run = 0");
  std::atomic<bool> done{false};
  DeleteResult result = DeleteResult::deleted;
  std::thread deleter([&] {
    result = a.delete_study(s.study.id);
    done = true;
  });
  std::this_thread::sleep_for(300ms);
  EXPECT_FALSE(done) << "the delete should wait for the claim's lock";
  claim.commit();
  deleter.join();
  EXPECT_EQ(result, DeleteResult::running);
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 4);
}

}  // namespace
}  // namespace ala::daemon

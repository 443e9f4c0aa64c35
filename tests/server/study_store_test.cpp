// The SQLite store's studies on real files: one transaction for the study and its jobs, the tag
// on each job, outcomes from the runs' stored figures, idempotency, cancel and delete.
#include "daemon/store/sqlite/sqlite_store.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

using testing::TempDir;

StudyPtr small_study(int seeds = 3) {
  const auto j = nlohmann::ordered_json::parse(R"({
    "name": "s", "seed": 5, "seeds": )" + std::to_string(seeds) + R"(, "runs_per_job": 2,
    "base": {"ga": {"population": 10, "max_generations": 4}},
    "variants": {"zeta": {}, "alpha": {"world": {"topology": "bounded"}}}})");
  return std::make_shared<const study::Study>(study::parse_study(j));
}

GenerationStats stats(int run, int generation, int solved) {
  GenerationStats s;
  s.run = run;
  s.generation = generation;
  s.best = 20 + generation;
  s.mean = 12.5;
  s.solved = solved;
  s.agent_steps = 100 + std::uint64_t(generation);
  s.elapsed_ms = 2.0;
  return s;
}

class StudyStoreTest : public ::testing::Test {
 protected:
  StudyStoreTest() : path_(dir_.file("store.db")) {
    prepare_database(path_);
    store_.emplace(path_);
  }
  SqliteStore& store() { return *store_; }
  std::int64_t count(const std::string& sql) {
    Database db(path_, Database::Mode::read_write_create);
    Statement s = db.prepare(sql);
    s.step();
    return s.int64(0);
  }

  TempDir dir_;
  std::string path_;
  std::optional<SqliteStore> store_;
};

using server_study_store = StudyStoreTest;

TEST_F(server_study_store, SubmitWritesTheStudyAndItsJobsInPlanOrder) {
  const StudySubmitResult r = store().submit_study(small_study(), std::nullopt);
  EXPECT_TRUE(r.created);
  // 2 variants x 3 seeds, 2 runs a job: jobs of 2 and 1 runs per variant, in the variants' order
  // as written (zeta before alpha, not sorted).
  ASSERT_EQ(r.study.jobs.size(), 4u);
  EXPECT_EQ(study_status(r.study), Status::queued);
  const int runs[] = {2, 1, 2, 1};
  const std::uint64_t seeds[] = {5, 7, 8, 10};
  for (int k = 0; k < 4; ++k) {
    const auto job = store().job(r.study.jobs[std::size_t(k)].job_id);
    ASSERT_TRUE(job);
    ASSERT_TRUE(job->study);
    EXPECT_EQ(job->study->id, r.study.id);
    EXPECT_EQ(job->study->job, k);
    EXPECT_EQ(job->config->runs, runs[k]);
    EXPECT_EQ(job->runs[0].seed, seeds[k]);
    EXPECT_EQ(job->name, k < 2 ? "s/zeta" : "s/alpha");
  }
  EXPECT_EQ(count("SELECT count(*) FROM runs"), 6);
  // The definition comes back in its order, from a fresh process's cache too.
  store_.reset();
  store_.emplace(path_);
  const auto again = store().study(r.study.id);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->study->variants[0].name, "zeta");
  EXPECT_EQ(study::study_to_json(*again->study), study::study_to_json(*small_study()));
}

TEST_F(server_study_store, IdempotencyKeyReplaysOrConflicts) {
  const auto first = store().submit_study(small_study(), std::string("k1"));
  const auto replay = store().submit_study(small_study(), std::string("k1"));
  EXPECT_FALSE(replay.created);
  EXPECT_EQ(replay.study.id, first.study.id);
  EXPECT_THROW(store().submit_study(small_study(4), std::string("k1")), IdempotencyConflict);
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 4);
}

TEST_F(server_study_store, OutcomesComeFromCompletedRunsOnly) {
  const auto r = store().submit_study(small_study(), std::nullopt);
  EXPECT_EQ(store().study_outcomes(r.study.id)->size(), 0u);
  EXPECT_FALSE(store().study_outcomes(r.study.id + 1));
  // The first job's run 0 solves at generation 2; run 1 is still running.
  const auto unit = store().claim();
  ASSERT_TRUE(unit);
  ASSERT_EQ(unit->job_id, r.study.jobs[0].job_id);
  RunProgress p;
  p.run = unit->runs[0];
  p.stats = {stats(p.run, 1, 0), stats(p.run, 2, 1)};
  p.solved = true;
  p.release_as = Status::completed;
  store().record(*unit, std::vector<RunProgress>{p});
  const auto outcomes = store().study_outcomes(r.study.id);
  ASSERT_EQ(outcomes->size(), 1u);
  const study::RunOutcome& o = (*outcomes)[0];
  EXPECT_EQ(o.job, 0);
  EXPECT_EQ(o.run, 0);
  EXPECT_EQ(o.seed, 5u);
  EXPECT_TRUE(o.solved);
  EXPECT_EQ(o.generations, 2);
  EXPECT_EQ(o.mean, 12.5);
  EXPECT_EQ(o.agent_steps, 101u + 102u);
  EXPECT_EQ(o.wall_ms, 4.0);
  EXPECT_EQ(study_status(*store().study(r.study.id)), Status::running);
}

TEST_F(server_study_store, CancelThenDeleteRemovesEveryJob) {
  const auto r = store().submit_study(small_study(), std::nullopt);
  const auto unit = store().claim();  // one run of the first job runs
  ASSERT_TRUE(unit);
  EXPECT_EQ(store().delete_study(r.study.id), DeleteResult::running);
  EXPECT_EQ(store().cancel_study(r.study.id), CancelResult::cancelled);
  auto s = store().study(r.study.id);
  EXPECT_TRUE(s->cancelled);
  for (std::size_t k = 1; k < s->jobs.size(); ++k) EXPECT_EQ(s->jobs[k].status, Status::cancelled);
  EXPECT_EQ(store().delete_study(r.study.id), DeleteResult::running);  // still running
  RunProgress p;
  p.run = unit->runs[0];
  p.release_as = Status::cancelled;
  store().record(*unit, std::vector<RunProgress>{p});
  EXPECT_EQ(study_status(*store().study(r.study.id)), Status::cancelled);
  EXPECT_EQ(store().cancel_study(r.study.id), CancelResult::already_cancelled);
  EXPECT_EQ(store().delete_study(r.study.id), DeleteResult::deleted);
  EXPECT_FALSE(store().study(r.study.id));
  EXPECT_EQ(count("SELECT count(*) FROM jobs"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM runs"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM events"), 0);
  EXPECT_EQ(store().delete_study(r.study.id), DeleteResult::not_found);
}

}  // namespace
}  // namespace ala::daemon

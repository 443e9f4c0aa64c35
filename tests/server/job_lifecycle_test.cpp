// The life cycle's decisions, without a store: a job's end from its runs, the status a released
// run is stored with, the refusals of cancel and delete, the events of each transition, and the
// best score shown as a mean age.
#include "daemon/store/job_lifecycle.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace ala::daemon {
namespace {

using namespace lifecycle;

TEST(server_job_lifecycle, AJobEndsOnceNoRunIsOpenWithTheWorstOutcome) {
  EXPECT_EQ(job_end(Status::running, false, {1, 0, 0}), std::nullopt);
  EXPECT_EQ(job_end(Status::running, true, {0, 0, 0}), std::nullopt);  // ended already
  EXPECT_EQ(job_end(Status::running, false, {0, 0, 0}), Status::completed);
  EXPECT_EQ(job_end(Status::running, false, {0, 0, 2}), Status::failed);
  EXPECT_EQ(job_end(Status::running, false, {0, 1, 2}), Status::cancelled);
  EXPECT_EQ(job_end(Status::cancelled, false, {0, 0, 0}), Status::cancelled);
}

TEST(server_job_lifecycle, ACancelledJobKeepsNoQueuedRuns) {
  EXPECT_EQ(released_as(Status::queued, Status::cancelled), Status::cancelled);
  EXPECT_EQ(released_as(Status::queued, Status::running), Status::queued);
  EXPECT_EQ(released_as(Status::completed, Status::cancelled), Status::completed);
  EXPECT_TRUE(keeps_checkpoint(Status::queued));
  EXPECT_FALSE(keeps_checkpoint(Status::completed));
  EXPECT_FALSE(keeps_checkpoint(Status::failed));
}

TEST(server_job_lifecycle, CancelAndDeleteRefuseByStatus) {
  EXPECT_EQ(cancel_refused(std::nullopt), CancelResult::not_found);
  EXPECT_EQ(cancel_refused(Status::cancelled), CancelResult::already_cancelled);
  EXPECT_EQ(cancel_refused(Status::completed), CancelResult::finished);
  EXPECT_EQ(cancel_refused(Status::failed), CancelResult::finished);
  EXPECT_EQ(cancel_refused(Status::running), std::nullopt);
  EXPECT_EQ(delete_refused(std::nullopt, 0), DeleteResult::not_found);
  EXPECT_EQ(delete_refused(Status::running, 0), DeleteResult::running);
  EXPECT_EQ(delete_refused(Status::cancelled, 1), DeleteResult::running);  // a run still let go
  EXPECT_EQ(delete_refused(Status::cancelled, 0), std::nullopt);
}

TEST(server_job_lifecycle, TheEventsOfEachTransitionInOrder) {
  const std::vector<RunAt> runs = {{0, 0}, {2, 7}};
  const auto claim = claimed(5, true, runs);
  ASSERT_EQ(claim.size(), 3u);
  EXPECT_EQ(claim[1].data, R"({"generation":7,"job":5,"run":2,"status":"running"})");
  EXPECT_EQ(claim[2].data, R"({"job":5,"status":"running"})");
  EXPECT_EQ(claimed(5, false, runs).size(), 2u);
  EXPECT_EQ(submitted(5).at(0).data, R"({"job":5,"status":"queued"})");
  EXPECT_EQ(cancelled(5, runs).at(0).data,
            R"({"generation":0,"job":5,"run":0,"status":"cancelled"})");
}

TEST(server_job_lifecycle, TheBestIsShownAsAMeanAgeOverTheLives) {
  JobConfig c = parse_job_config(nlohmann::json::parse(
      R"({"episodes": 3, "worlds": [{"layout": ["H000E000000"]}, {"layout": ["H000000E000"]}]})"));
  EXPECT_EQ(shown_best(45, c), 7.5);
  EXPECT_EQ(shown_best(std::nullopt, c), std::nullopt);
  const auto end = ended(9, Status::completed, 45, c);
  ASSERT_EQ(end.size(), 2u);
  EXPECT_EQ(end[0].data, R"({"job":9,"status":"completed"})");
  EXPECT_EQ(end[1].data, R"({"best":7.5,"job":9,"status":"completed"})");
  c.aggregate = Aggregate::min;  // the lowest age: the score is an age already
  EXPECT_EQ(shown_best(45, c), 45.0);
}

TEST(server_job_lifecycle, TheBestRunTiesToTheLowerRun) {
  JobSummary j;
  j.runs.resize(3);
  for (int r = 0; r < 3; ++r) j.runs[std::size_t(r)].run = r;
  summarise_best(j);
  EXPECT_FALSE(j.best || j.best_run);
  j.runs[1].best = 20;
  j.runs[2].best = 20;
  summarise_best(j);
  EXPECT_EQ(j.best, 20);
  EXPECT_EQ(j.best_run, 1);
}

}  // namespace
}  // namespace ala::daemon

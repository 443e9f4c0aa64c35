// The study's result from hand-made run outcomes: every figure computed by hand.
#include "study/study_result.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ala::study {
namespace {

// Two arms of five runs: job 0 is arm a (seeds 1-5), job 1 is arm b (seeds 6-10).
Study two_arms() { return parse_study_text(R"({"seeds": 5, "variants": {"a": {}, "b": {}}})"); }

RunOutcome solved(int job, int run, int generations, double wall_ms, std::uint64_t steps) {
  return {job, run, std::uint64_t(1 + 5 * job + run), true, generations, 500, 300.0, steps, wall_ms,
          {},  {}};
}
RunOutcome failed(int job, int run, int best, std::uint64_t steps) {
  return {job, run, std::uint64_t(1 + 5 * job + run), false, 2000, best, 20.0, steps, 900.0,
          {},  {}};
}

// a: 4 of 5 solved at generations 10, 40, 20, 30 (wall 100, 400, 200, 300 ms), one failed at
// best age 17; b: none solved, best ages 12, 16, 14, 13, 15.
std::vector<RunOutcome> outcomes() {
  return {solved(0, 0, 10, 100, 1000), solved(0, 1, 40, 400, 2000), solved(0, 2, 20, 200, 3000),
          solved(0, 3, 30, 300, 4000), failed(0, 4, 17, 5000),      failed(1, 0, 12, 10),
          failed(1, 1, 16, 10),        failed(1, 2, 14, 10),        failed(1, 3, 13, 10),
          failed(1, 4, 15, 10)};
}

TEST(StudyResult, PerArmFiguresByHand) {
  const Study s = two_arms();
  const auto all = outcomes();
  const StudyResult r = study_result(s, all);
  ASSERT_EQ(r.arms.size(), 2u);
  const ArmResult& a = r.arms[0];
  EXPECT_EQ(a.label, "a");
  EXPECT_EQ(a.planned, 5);
  EXPECT_EQ(a.finished, 5);
  EXPECT_EQ(a.solved, 4);
  EXPECT_DOUBLE_EQ(a.rate, 0.8);
  EXPECT_NEAR(a.wilson.low, 0.37553462976252533, 1e-12);
  EXPECT_NEAR(a.wilson.high, 0.9637758913675698, 1e-12);
  ASSERT_TRUE(a.generations_to_solution);
  EXPECT_DOUBLE_EQ(a.generations_to_solution->min, 10);
  EXPECT_DOUBLE_EQ(a.generations_to_solution->median, 25);  // (20 + 30) / 2
  EXPECT_DOUBLE_EQ(a.generations_to_solution->max, 40);
  EXPECT_DOUBLE_EQ(a.wall_ms_to_solution->min, 100);
  EXPECT_DOUBLE_EQ(a.wall_ms_to_solution->median, 250);
  EXPECT_DOUBLE_EQ(a.wall_ms_to_solution->max, 400);
  EXPECT_DOUBLE_EQ(a.failed_best_age->median, 17);
  EXPECT_EQ(a.agent_steps, 15000u);

  const ArmResult& b = r.arms[1];
  EXPECT_EQ(b.solved, 0);
  EXPECT_DOUBLE_EQ(b.rate, 0);
  EXPECT_DOUBLE_EQ(b.wilson.low, 0);
  EXPECT_NEAR(b.wilson.high, 0.43448246478317476, 1e-12);
  EXPECT_FALSE(b.generations_to_solution);
  EXPECT_FALSE(b.wall_ms_to_solution);
  EXPECT_DOUBLE_EQ(b.failed_best_age->min, 12);
  EXPECT_DOUBLE_EQ(b.failed_best_age->median, 14);
  EXPECT_DOUBLE_EQ(b.failed_best_age->max, 16);
  EXPECT_EQ(b.agent_steps, 50u);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.runs_finished, 10);
}

TEST(StudyResult, FisherBetweenArmsAndAPlainVerdict) {
  const Study s = two_arms();
  const auto all = outcomes();
  const StudyResult r = study_result(s, all);
  ASSERT_EQ(r.comparisons.size(), 1u);
  EXPECT_NEAR(r.comparisons[0].p_value, 10.0 / 210.0, 1e-12);  // see proportions_test
  EXPECT_EQ(r.verdict_pair, (std::pair<int, int>{0, 1}));
  EXPECT_EQ(r.verdict,
            "a solved 4 of 5 runs (80%, 95% interval 38%-96%); b solved 0 of 5 runs (0%, 95% "
            "interval 0%-43%). a solves more often than b: Fisher's exact test gives p = 0.0476 "
            "(two-sided), below 0.05.");
  const StudyResult other = study_result(s, all, std::pair{1, 0});
  EXPECT_NE(other.verdict.find("b solves less often than a"), std::string::npos) << other.verdict;
}

TEST(StudyResult, NotSignificantSaysSo) {
  const Study s = two_arms();
  std::vector<RunOutcome> o = outcomes();
  o[5] = solved(1, 0, 50, 10, 10);  // b: 1 of 5; 4/5 against 1/5 gives p = 0.206
  const StudyResult r = study_result(s, o);
  EXPECT_NEAR(r.comparisons[0].p_value, 0.20634920634920634, 1e-12);
  EXPECT_NE(r.verdict.find("not significant at the 5% level (Fisher's exact test, two-sided p = "
                           "0.206)"),
            std::string::npos)
      << r.verdict;
}

TEST(StudyResult, WhileRunningOnlyFinishedRunsCountAndTheVerdictSaysSo) {
  const Study s = two_arms();
  const auto all = outcomes();
  const std::vector<RunOutcome> some{all[0], all[1], all[5]};
  const StudyResult r = study_result(s, some);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.arms[0].finished, 2);
  EXPECT_EQ(r.arms[0].planned, 5);
  EXPECT_EQ(r.arms[0].solved, 2);
  EXPECT_EQ(r.verdict.rfind("So far (3 of 10 runs finished;", 0), 0u) << r.verdict;
  const std::vector<RunOutcome> only_a{all[0]};
  EXPECT_NE(study_result(s, only_a).verdict.find("b has no finished run yet."), std::string::npos);
  const StudyResult none = study_result(s, {});
  EXPECT_EQ(none.runs_finished, 0);
  EXPECT_NEAR(none.comparisons[0].p_value, 1.0, 0);
}

TEST(StudyResult, OutcomesThatAreNotRunsOfTheStudyThrow) {
  const Study s = two_arms();
  const std::vector<RunOutcome> bad_job{failed(2, 0, 10, 1)}, bad_run{failed(1, 5, 10, 1)},
      twice{failed(1, 1, 10, 1), failed(1, 1, 10, 1)};
  EXPECT_THROW(study_result(s, bad_job), std::invalid_argument);
  EXPECT_THROW(study_result(s, bad_run), std::invalid_argument);
  EXPECT_THROW(study_result(s, twice), std::invalid_argument);
}

TEST(StudyResult, JsonHoldsEveryFigureAndNullsForAbsentOnes) {
  const Study s = two_arms();
  const auto all = outcomes();
  const auto j = to_json(study_result(s, all));
  EXPECT_EQ(j["runs_planned"], 10);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["arms"][0]["solved"], 4);
  EXPECT_EQ(j["arms"][0]["generations_to_solution"]["median"], 25.0);
  EXPECT_TRUE(j["arms"][1]["generations_to_solution"].is_null());
  EXPECT_EQ(j["arms"][1]["failed_best_age"]["max"], 16.0);
  EXPECT_EQ(j["comparisons"][0]["arms"], nlohmann::ordered_json({"a", "b"}));
  EXPECT_EQ(j["verdict"]["arms"], nlohmann::ordered_json({"a", "b"}));
  EXPECT_NEAR(j["verdict"]["p_value"].get<double>(), 10.0 / 210.0, 1e-12);
}

TEST(StudyResult, CsvRowsPerArmPerPairAndPerRun) {
  const Study s = two_arms();
  const auto all = outcomes();
  const StudyResult r = study_result(s, all);
  const std::string arms = arms_csv(s, r);
  EXPECT_EQ(arms.substr(0, arms.find("\r\n")),
            "arm,variant,planned,finished,solved,rate,wilson_low,wilson_high,generations_min,"
            "generations_median,generations_max,wall_ms_min,wall_ms_median,wall_ms_max,"
            "failed_best_min,failed_best_median,failed_best_max,agent_steps");
  EXPECT_NE(arms.find("\r\na,a,5,5,4,0.8,0.3755346"), std::string::npos) << arms;
  EXPECT_NE(arms.find(",10,25,40,100,250,400,17,17,17,15000\r\n"), std::string::npos) << arms;
  EXPECT_NE(arms.find("\r\nb,b,5,5,0,0,0,0.434482"), std::string::npos) << arms;
  EXPECT_NE(arms.find(",,,,,,,12,14,16,50\r\n"), std::string::npos) << arms;
  EXPECT_EQ(comparisons_csv(r),
            "arm_a,arm_b,solved_a,finished_a,solved_b,finished_b,p_value\r\n"
            "a,b,4,5,0,5," +
                nlohmann::json(r.comparisons[0].p_value).dump() + "\r\n");
  const std::string runs = runs_csv(s, all);
  EXPECT_NE(runs.find("\r\na,0,1,2,1,40,500,300,2000,400\r\n"), std::string::npos) << runs;
  EXPECT_NE(runs.find("\r\nb,1,4,10,0,2000,15,20,10,900\r\n"), std::string::npos) << runs;
}

TEST(StudyResult, GridArmsGetOneCsvColumnPerField) {
  const Study s = parse_study_text(
      R"({"seeds": 1, "grid": {"world.topology": ["torus", "bounded"], "ga.elitism": [0, 1]}})");
  const std::string arms = arms_csv(s, study_result(s, {}));
  EXPECT_EQ(arms.substr(0, arms.find(",planned")), "arm,variant,world.topology,ga.elitism");
  EXPECT_NE(arms.find("\r\n\"base/world.topology=bounded,ga.elitism=1\",base,bounded,1,1,0,"),
            std::string::npos)
      << arms;
}

// Issue 16: arm a has 2 test worlds x 2 episodes (4 test lives a run), arm b none.
Study tested_and_untested() {
  return parse_study_text(R"({"seeds": 5, "base": {"episodes": 2}, "variants": {
      "a": {"test_worlds": [{"layout": ["HE"]}, {"layout": ["H0E"]}]}, "b": {}}})");
}

RunOutcome tested(int run, double test_mean, double test_survived) {
  RunOutcome o = failed(0, run, 10, 1);
  o.test_mean = test_mean;
  o.test_survived = test_survived;
  return o;
}

TEST(StudyResult, TestWorldFiguresPerArmByHandAndNoneWithoutTestWorlds) {
  const Study s = tested_and_untested();
  // a: test means 120, 40.5, 500, 75.25 (run 4 unfinished); survived 0.25, 0, 1, 0.5.
  // b: every run finished, none with test figures.
  std::vector<RunOutcome> o{tested(0, 120, 0.25), tested(1, 40.5, 0), tested(2, 500, 1),
                            tested(3, 75.25, 0.5)};
  for (int run = 0; run < 5; ++run) o.push_back(failed(1, run, 12, 1));
  const StudyResult r = study_result(s, o);
  const ArmResult& a = r.arms[0];
  ASSERT_TRUE(a.test);
  EXPECT_EQ(a.test->lives, 4);
  EXPECT_EQ(a.test->runs, 4);
  ASSERT_TRUE(a.test->mean_age);
  EXPECT_DOUBLE_EQ(a.test->mean_age->min, 40.5);
  EXPECT_DOUBLE_EQ(a.test->mean_age->median, 97.625);  // (75.25 + 120) / 2
  EXPECT_DOUBLE_EQ(a.test->mean_age->max, 500);
  ASSERT_TRUE(a.test->survived);
  EXPECT_DOUBLE_EQ(a.test->survived->min, 0);
  EXPECT_DOUBLE_EQ(a.test->survived->median, 0.375);  // (0.25 + 0.5) / 2
  EXPECT_DOUBLE_EQ(a.test->survived->max, 1);
  EXPECT_EQ(a.test->all_survived, 1);
  EXPECT_FALSE(r.arms[1].test);  // no test worlds: no figures at all, not zeros

  const auto j = to_json(r);
  EXPECT_EQ(j["arms"][0]["test"]["lives"], 4);
  EXPECT_EQ(j["arms"][0]["test"]["runs"], 4);
  EXPECT_EQ(j["arms"][0]["test"]["mean_age"]["median"], 97.625);
  EXPECT_EQ(j["arms"][0]["test"]["survived"]["max"], 1.0);
  EXPECT_EQ(j["arms"][0]["test"]["all_survived"], 1);
  ASSERT_TRUE(j["arms"][1].contains("test"));
  EXPECT_TRUE(j["arms"][1]["test"].is_null());

  const std::string arms = arms_csv(s, r);
  EXPECT_EQ(arms.substr(arms.find(",agent_steps"), arms.find("\r\n") - arms.find(",agent_steps")),
            ",agent_steps,test_lives,test_runs,test_mean_min,test_mean_median,test_mean_max,"
            "test_survived_min,test_survived_median,test_survived_max,test_all_survived");
  EXPECT_NE(arms.find(",4,4,4,40.5,97.625,500,0,0.375,1,1\r\nb,"), std::string::npos) << arms;
  EXPECT_NE(arms.find(",5,,,,,,,,,\r\n"), std::string::npos) << arms;  // b: empty test cells
  const std::string runs = runs_csv(s, o);
  EXPECT_EQ(runs.substr(0, runs.find("\r\n")),
            "arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms,test_mean,"
            "test_survived");
  // Two episodes: best scores 10 and 12 are ages 5 and 6.
  EXPECT_NE(runs.find("\r\na,0,1,2,0,2000,5,20,1,900,40.5,0\r\n"), std::string::npos) << runs;
  EXPECT_NE(runs.find("\r\nb,1,0,6,0,2000,6,20,1,900,,\r\n"), std::string::npos) << runs;
}

TEST(StudyResult, AnArmWithTestWorldsButNoFinishedRunHasEmptySpreads) {
  const Study s = tested_and_untested();
  const StudyResult r = study_result(s, {});
  ASSERT_TRUE(r.arms[0].test);
  EXPECT_EQ(r.arms[0].test->lives, 4);
  EXPECT_EQ(r.arms[0].test->runs, 0);
  EXPECT_FALSE(r.arms[0].test->mean_age);
  EXPECT_FALSE(r.arms[0].test->survived);
  EXPECT_TRUE(to_json(r)["arms"][0]["test"]["mean_age"].is_null());
}

TEST(StudyResult, WithoutAnyTestWorldsTheCsvHasNoTestColumns) {
  const Study s = two_arms();
  const auto all = outcomes();
  const StudyResult r = study_result(s, all);
  EXPECT_EQ(arms_csv(s, r).find("test_"), std::string::npos);
  EXPECT_EQ(runs_csv(s, all).find("test_"), std::string::npos);
  EXPECT_TRUE(to_json(r)["arms"][0]["test"].is_null());
}

TEST(StudyResult, TestFiguresFromAJobWithoutTestWorldsOrHalfOfThemThrow) {
  const Study s = tested_and_untested();
  RunOutcome stray = failed(1, 0, 10, 1);  // arm b has no test worlds
  stray.test_mean = 3;
  stray.test_survived = 0;
  RunOutcome half = tested(0, 3, 0);
  half.test_survived.reset();
  const std::vector<RunOutcome> one{stray}, other{half};
  EXPECT_THROW(study_result(s, one), std::invalid_argument);
  EXPECT_THROW(study_result(s, other), std::invalid_argument);
}

// A run's best is a fitness score (the sum of its lives' ages); the result reports ages, as
// the job's statistics do: 2 worlds x 2 episodes make 4 lives per genome.
TEST(StudyResult, BestOfSeveralLivesIsReportedAsAnAge) {
  const Study s = parse_study_text(R"({"seeds": 2, "base": {"episodes": 2, "worlds": [
      {"layout": ["HE"]}, {"layout": ["H0E"]}]}, "variants": {"a": {}}})");
  const std::vector<RunOutcome> o{failed(0, 0, 50, 1), failed(0, 1, 70, 1)};
  const StudyResult r = study_result(s, o);
  ASSERT_TRUE(r.arms[0].failed_best_age);
  EXPECT_DOUBLE_EQ(r.arms[0].failed_best_age->min, 12.5);
  EXPECT_DOUBLE_EQ(r.arms[0].failed_best_age->median, 15);
  EXPECT_DOUBLE_EQ(r.arms[0].failed_best_age->max, 17.5);
  const std::string csv = runs_csv(s, o);
  EXPECT_NE(csv.find(",2000,12.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",2000,17.5,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace ala::study

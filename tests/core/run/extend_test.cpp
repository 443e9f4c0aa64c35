// Extending a job: a run that finished at its generation limit, continued from its continuation()
// under a higher limit, equals bit for bit the run that had the higher limit from the start
// (statistics of every generation, best genome), for the paper's GA, an optimiser with state of
// its own, stochastic lives and worlds redrawn every few generations.
#include <algorithm>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "job_outcome.hpp"

namespace ala {
namespace {

using testing::expect_same;
using testing::JobOutcome;
using testing::run_job;

std::shared_ptr<const JobConfig> with_limit(nlohmann::json j, int max_generations) {
  j["ga"]["max_generations"] = max_generations;
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

void sort_by_run(JobOutcome& o) {
  std::stable_sort(o.stats.begin(), o.stats.end(), [](const auto& a, const auto& b) {
    return a.run != b.run ? a.run < b.run : a.generation < b.generation;
  });
}

// The job to `from` generations, then each run's continuation restored under `to`.
JobOutcome extended_job(const nlohmann::json& j, int from, int to) {
  ThreadPool pool(2);
  JobOutcome out;
  const auto first = with_limit(j, from);
  std::vector<std::vector<std::uint8_t>> saved;
  {
    Job job(first);
    job.run_to_end(pool, out);
    for (const ala::Run& r : job.runs()) {
      EXPECT_TRUE(r.at_limit());
      saved.push_back(r.continuation());
    }
  }
  const auto second = with_limit(j, to);
  std::vector<ala::Run> runs;
  for (int i = 0; i < second->runs; ++i)
    runs.push_back(ala::Run::restore(second, i, saved[std::size_t(i)]));
  Job resumed(second, std::move(runs));
  resumed.run_to_end(pool, out);
  out.take_best(resumed);
  sort_by_run(out);
  return out;
}

class job_extension : public ::testing::TestWithParam<const char*> {};

TEST_P(job_extension, equals_the_job_that_had_the_higher_limit_from_the_start) {
  const auto j = nlohmann::json::parse(GetParam());
  JobOutcome whole = run_job(with_limit(j, 45), 2);
  sort_by_run(whole);
  ASSERT_EQ(whole.stats.size(), std::size_t(j.value("runs", 10)) * 45);
  expect_same(whole, extended_job(j, 15, 45));
}

// The paper's GA, a lockstep job, two optimisers with state of their own, stochastic lives (a
// random start, three episodes), and worlds redrawn every four generations.
const char* const kConfigurations[] = {
    R"({"runs": 3, "seed": 4, "ga": {"population": 60}})",
    R"({"runs": 2, "seed": 5, "stop_when_solved": "job", "ga": {"population": 60}})",
    R"({"runs": 2, "seed": 6, "optimiser": {"kind": "ga_plus"}, "ga": {"population": 60}})",
    R"({"runs": 2, "seed": 7, "optimiser": {"kind": "cma_es"}, "ga": {"population": 30}})",
    R"({"runs": 2, "seed": 8, "episodes": 3, "agent": {"start": "random"},
        "ga": {"population": 40}})",
    R"({"runs": 2, "seed": 9, "stop_when_solved": "never", "agent": {"senses": ["cell", "drive"]},
        "ga": {"population": 40}, "worlds": [{"resample_every": 4, "generate":
        {"rows": 6, "cols": 6, "homes": 1, "energy": 2, "count": 4, "seed": 66}}]})",
};
const char* const kNames[] = {"paper_ga", "lockstep",   "ga_plus",
                              "cma_es",   "stochastic", "resampled"};

INSTANTIATE_TEST_SUITE_P(configurations, job_extension, ::testing::ValuesIn(kConfigurations),
                         [](const auto& test) { return std::string(kNames[test.index]); });

TEST(job_extension_limits, a_solved_or_stopped_run_is_not_at_its_limit) {
  auto j = nlohmann::json::parse(R"({"runs": 2, "seed": 9, "agent": {"max_age": 40},
                                     "ga": {"population": 120, "max_generations": 60}})");
  const auto config = std::make_shared<const JobConfig>(parse_job_config(j));
  ThreadPool pool(1);
  Job job(config);
  JobOutcome out;
  job.run_to_end(pool, out);
  for (const ala::Run& r : job.runs()) EXPECT_EQ(r.at_limit(), !r.solved()) << "run " << r.index();
  ala::Run fresh(config, 0);
  EXPECT_FALSE(fresh.at_limit());
}

}  // namespace
}  // namespace ala

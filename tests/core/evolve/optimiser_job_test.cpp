// Every optimiser preset inside a job: the same results at 1, 2 and 8 threads, and a job
// stopped and resumed from its checkpoints ends exactly as one never stopped; checkpoints of
// one optimiser are refused by a job of another.
#include <gtest/gtest.h>

#include <cstring>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "job_outcome.hpp"

namespace ala {
namespace {

using nlohmann::json;
using testing::expect_same;
using testing::JobOutcome;
using testing::run_job;

struct Preset {
  const char* name;
  const char* optimiser;
  bool small_network;  // hidden 6, context 3: 92 genes, so that full CMA-ES stays quick
};

constexpr Preset kPresets[] = {
    {"ga_plus_gaussian", R"({"kind": "ga_plus"})", false},
    {"ga_plus_replace", R"({"kind": "ga_plus", "mutation": "replace"})", false},
    // 60 samples: three evaluation chunks, so that threads really share the work.
    {"cma_es", R"({"kind": "cma_es", "population": 60})", true},
    {"sep_cma_es", R"({"kind": "sep_cma_es", "population": 60})", false},
    {"snes", R"({"kind": "snes", "population": 60})", false},
    {"snes_default_lambda", R"({"kind": "snes"})", false},
};

// small_job() of job_outcome.hpp with this optimiser: 4 runs, population 120, 60 generations,
// max_age 40.
std::shared_ptr<const JobConfig> preset_job(const Preset& p, std::uint64_t seed,
                                            StopWhenSolved stop = StopWhenSolved::run) {
  json j = json::parse(R"({"runs": 4, "ga": {"population": 120, "max_generations": 60},
                          "agent": {"max_age": 40}})");
  if (p.small_network) j["network"] = {{"hidden", 6}, {"context", 3}};
  j["seed"] = seed;
  j["stop_when_solved"] = to_string(stop);
  j["optimiser"] = json::parse(p.optimiser);
  return std::make_shared<const JobConfig>(parse_job_config(j));
}

JobOutcome interrupted_job(std::shared_ptr<const JobConfig> config, int k, int threads) {
  ThreadPool pool(threads);
  JobOutcome out;
  std::vector<std::vector<std::uint8_t>> saved;
  {
    Job job(config);
    for (int g = 0; g < k && job.step(pool, out); ++g) {
    }
    for (const ala::Run& r : job.runs()) saved.push_back(r.checkpoint());
  }
  std::vector<ala::Run> runs;
  for (int i = 0; i < config->runs; ++i) runs.push_back(ala::Run::restore(config, i, saved[i]));
  Job resumed(config, std::move(runs));
  resumed.run_to_end(pool, out);
  out.take_best(resumed);
  return out;
}

class optimiser_preset : public ::testing::TestWithParam<Preset> {};

TEST_P(optimiser_preset, bit_identical_at_1_2_and_8_threads) {
  for (std::uint64_t seed : {1u, 5u}) {
    const auto config = preset_job(GetParam(), seed);
    const JobOutcome one = run_job(config, 1);
    ASSERT_FALSE(one.stats.empty());
    expect_same(one, run_job(config, 2));
    expect_same(one, run_job(config, 8));
  }
}

TEST_P(optimiser_preset, resumed_job_equals_the_uninterrupted_one) {
  const auto config = preset_job(GetParam(), 3, StopWhenSolved::job);
  const JobOutcome whole = run_job(config, 2);
  for (int k : {1, 7, 30}) expect_same(whole, interrupted_job(config, k, 2));
}

TEST_P(optimiser_preset, checkpoint_restores_byte_for_byte) {
  const auto config = preset_job(GetParam(), 6);
  ThreadPool pool(1);
  ala::Run run(config, 2);
  for (int g = 0; g < 5; ++g) run.step(pool);
  const auto bytes = run.checkpoint();
  const ala::Run back = ala::Run::restore(config, 2, bytes);
  EXPECT_EQ(back.population().genes, run.population().genes);
  EXPECT_EQ(back.checkpoint(), bytes);
}

TEST_P(optimiser_preset, learns_more_than_a_random_population) {
  // Not a race (docs/optimisers.md has that): the best age after 60 generations must beat the
  // first generation's in some run, or the optimiser is not optimising at all.
  const JobOutcome out = run_job(preset_job(GetParam(), 1), 2);
  double first = 0, later = 0;
  for (const GenerationStats& s : out.stats) {
    if (s.generation == 1) first = std::max(first, s.best);
    later = std::max(later, s.best);
  }
  EXPECT_GT(later, first);
}

INSTANTIATE_TEST_SUITE_P(presets, optimiser_preset, ::testing::ValuesIn(kPresets),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(optimiser_checkpoint, is_refused_by_a_job_of_another_optimiser) {
  const auto cma = preset_job(kPresets[2], 6);
  const auto paper = testing::small_job(6, StopWhenSolved::run);
  const auto sep = preset_job({"sep", R"({"kind": "sep_cma_es", "population": 60})", true}, 6);
  ThreadPool pool(1);
  ala::Run a(cma, 0), b(paper, 0);
  a.step(pool);
  b.step(pool);
  EXPECT_THROW(ala::Run::restore(paper, 0, a.checkpoint()), InputError);
  EXPECT_THROW(ala::Run::restore(cma, 0, b.checkpoint()), InputError);
  EXPECT_THROW(ala::Run::restore(sep, 0, a.checkpoint()), InputError);  // same size, other kind
  try {
    ala::Run::restore(cma, 0, b.checkpoint());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper's GA"), std::string::npos) << e.what();
  }
}

TEST(optimiser_checkpoint, the_paper_ga_still_writes_version_1) {
  const auto paper = testing::small_job(6, StopWhenSolved::run);
  ThreadPool pool(1);
  ala::Run r(paper, 0);
  r.step(pool);
  const auto bytes = r.checkpoint();
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 8, sizeof version);
  EXPECT_EQ(version, 1u);
}

}  // namespace
}  // namespace ala

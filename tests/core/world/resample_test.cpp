// Fresh training worlds (world_resample.hpp): generator entries with "resample_every" are drawn
// anew, each draw a pure function of (generator, run seed, draw); a draw never repeats a held-out
// task; and a job that redraws its worlds is exactly reproducible at any thread count and after a
// checkpoint and resume.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

#include "ala/config/training_worlds.hpp"
#include "ala/input/input_error.hpp"
#include "ala/world/world_resample.hpp"
#include "job_outcome.hpp"

namespace ala {
namespace {

using nlohmann::json;
using testing::expect_same;
using testing::JobOutcome;
using testing::run_job;

json resampled_job(int every) {
  return {{"runs", 2},
          {"worlds",
           {{{"generate", {{"rows", 4}, {"cols", 4}, {"count", 3}, {"seed", 5}}},
             {"resample_every", every}},
            {{"layout", {"H0E0"}}}}},
          {"test_worlds", {{{"generate", {{"rows", 4}, {"cols", 4}, {"count", 40}, {"seed", 6}}}}}},
          {"agent", {{"senses", {"cell", "smell"}}, {"max_age", 80}}},
          {"network", {{"hidden", 6}, {"context", 3}, {"activation", "tanh"}}},
          {"ga", {{"population", 40}, {"max_generations", 12}}}};
}

TEST(resample, draws_change_every_n_generations_and_differ_between_runs) {
  const JobConfig c = parse_job_config(resampled_job(3));
  ASSERT_TRUE(resamples(c));
  EXPECT_FALSE(redraws_at(c, 1));
  EXPECT_FALSE(redraws_at(c, 3));
  EXPECT_TRUE(redraws_at(c, 4));
  EXPECT_TRUE(redraws_at(c, 7));
  const auto first = training_worlds_at(c, 11, 1);
  // Draw 0 is the configuration's own list, for every run.
  EXPECT_EQ(first[0].layout, c.worlds[0].layout);
  EXPECT_EQ(training_worlds_at(c, 12, 3)[0].layout, c.worlds[0].layout);
  // Draw 1 (generations 4-6) is new, the same within the draw, and another for another run.
  const auto second = training_worlds_at(c, 11, 4);
  EXPECT_NE(second[0].layout, first[0].layout);
  EXPECT_EQ(training_worlds_at(c, 11, 6)[0].layout, second[0].layout);
  EXPECT_NE(training_worlds_at(c, 12, 4)[0].layout, second[0].layout);
  // The listed world is never redrawn; a redrawn world starts on its first home.
  EXPECT_EQ(second[3].layout, c.worlds[3].layout);
  const auto& w = second[1];
  EXPECT_EQ(w.layout[std::size_t(w.start->first)][std::size_t(w.start->second)], 'H');
}

TEST(resample, no_draw_repeats_a_held_out_task) {
  const JobConfig c = parse_job_config(resampled_job(1));
  const std::set<std::string> held_out = held_out_tasks(c);
  // 4x4 worlds of one home and two energy cells are only C(15, 2) = 105 tasks on a torus, so
  // 40 held-out worlds cover many: over 300 draws of 3 worlds, plain draws meet them often.
  int met = 0;
  for (int g = 1; g <= 300; ++g)
    for (const WorldConfig& w : training_worlds_at(c, 3, g)) {
      EXPECT_FALSE(held_out.count(task_key(w))) << "generation " << g;
    }
  JobConfig plain = c;
  plain.test_worlds.clear();
  for (int g = 1; g <= 300; ++g)
    for (const WorldConfig& w : training_worlds_at(plain, 3, g)) met += held_out.count(task_key(w));
  EXPECT_GT(met, 50);
}

TEST(resample, task_keys_see_a_torus_from_its_start) {
  WorldConfig a, b;
  a.layout = {"H0E", "000"};
  a.start = std::pair{0, 0};
  b.layout = {"000", "EH0"};  // the same task shifted by one row and one column
  b.start = std::pair{1, 1};
  EXPECT_EQ(task_key(a), task_key(b));
  a.topology = b.topology = Topology::bounded;
  EXPECT_NE(task_key(a), task_key(b));
}

TEST(resample, the_canonical_form_is_the_entry_and_reads_back_the_same) {
  const JobConfig c = parse_job_config(resampled_job(2));
  const json j = job_config_to_json(c);
  ASSERT_EQ(j["worlds"].size(), 2u);
  EXPECT_EQ(j["worlds"][0]["resample_every"], 2);
  EXPECT_EQ(j["worlds"][0]["generate"]["count"], 3);
  EXPECT_FALSE(j["agent"].contains("start"));  // each world says where it starts
  const JobConfig again = parse_job_config(j);
  ASSERT_EQ(again.worlds.size(), c.worlds.size());
  for (std::size_t i = 0; i < c.worlds.size(); ++i) {
    EXPECT_EQ(again.worlds[i].layout, c.worlds[i].layout);
    EXPECT_EQ(again.worlds[i].start, c.worlds[i].start);
  }
  EXPECT_EQ(job_config_to_json(again), j);
}

TEST(resample, only_training_generator_entries_are_redrawn) {
  auto refused = [](json j, const std::string& field) {
    try {
      parse_job_config(j);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  json test = resampled_job(1);
  test["test_worlds"][0]["resample_every"] = 1;
  refused(test, "test_worlds[0].resample_every");
  json zero = resampled_job(0);
  refused(zero, "worlds[0].resample_every");
  json layout = resampled_job(1);
  layout["worlds"][1]["resample_every"] = 1;
  refused(layout, "worlds[1].resample_every");
}

TEST(resample, bit_identical_at_1_and_2_threads_and_after_a_resume) {
  for (const char* stop : {"run", "job", "never"}) {
    json j = resampled_job(2);
    j["stop_when_solved"] = stop;
    const auto config = std::make_shared<const JobConfig>(parse_job_config(j));
    const JobOutcome one = run_job(config, 1);
    ASSERT_EQ(one.stats.size(), 24u) << stop;
    expect_same(one, run_job(config, 2));
    for (int k : {1, 4, 7}) {
      ThreadPool pool(2);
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
      expect_same(one, out);
    }
  }
}

// Solving a draw does not end a run that never stops: it lives every generation.
TEST(resample, a_run_that_never_stops_lives_its_max_generations) {
  // Costs so low that every genome lives to max_age.
  json j = {{"stop_when_solved", "never"},
            {"runs", 1},
            {"agent", {{"energy_cost", 0.001}, {"maintenance_cost", 0.001}, {"max_age", 30}}},
            {"ga", {{"population", 20}, {"max_generations", 200}}}};
  const auto config = std::make_shared<const JobConfig>(parse_job_config(j));
  const JobOutcome out = run_job(config, 2);
  ASSERT_EQ(out.stats.size(), 200u);
  for (const GenerationStats& s : out.stats) EXPECT_EQ(s.solved, 20);
}

}  // namespace
}  // namespace ala

// Stochastic lives (slips, random starts) and lives in several worlds, computed by hand and
// checked on the reference evaluator and on the fast population evaluator; the draws behind
// them (common random numbers: one set per generation, the same for every genome).
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "ala/life/trial.hpp"
#include "genome_builder.hpp"

namespace ala {
namespace {

using testing::GenomeBuilder;

constexpr int kStay = 0, kNorth = 1, kEast = 2;

std::vector<double> always(int action) { return GenomeBuilder().b_out(action, 1.0).genes(); }

// The reference's record, checked against the fast evaluator's life and actions.
LifeRecord both(const Environment& env, const std::vector<double>& genes, const Trial& trial) {
  LifeRecord r = live_recorded(env, genes, trial);
  EXPECT_EQ(live(env, genes, trial), r.life);
  PopulationEvaluator fast(env);
  const double* g = genes.data();
  Life lives[1];
  std::vector<Action> actions[1];
  fast.evaluate_traced(std::span<const double* const>(&g, 1), std::span<const Trial>(&trial, 1),
                       lives, actions);
  EXPECT_EQ(lives[0], r.life) << "the fast evaluator disagrees with the reference";
  EXPECT_EQ(actions[0].size(), r.steps.size());
  for (std::size_t k = 0; k < r.steps.size() && k < actions[0].size(); ++k)
    EXPECT_EQ(actions[0][k], r.steps[k].action) << "step " << k + 1;
  return r;
}

JobConfig one_world(std::vector<std::string> layout) {
  JobConfig c;
  c.world.layout = std::move(layout);
  return c;
}

TEST(slip_draws, follow_the_probability_and_are_uniform_over_actions) {
  EXPECT_EQ(slip_action(1, 1, 0.0), -1);
  int slipped = 0, total = 0;
  int by_action[5] = {};
  for (std::uint64_t key = 0; key < 400; ++key)
    for (int t = 1; t <= 500; ++t) {
      EXPECT_GE(slip_action(key, t, 1.0), 0);
      const int a = slip_action(key, t, 0.3);
      ++total;
      if (a < 0) continue;
      ASSERT_LT(a, 5);
      ++slipped;
      ++by_action[a];
      EXPECT_EQ(slip_action(key, t, 0.6), a);  // the same draw, a higher probability: still slips
    }
  EXPECT_NEAR(double(slipped) / total, 0.3, 0.005);
  for (int a = 0; a < 5; ++a) EXPECT_NEAR(double(by_action[a]) / slipped, 0.2, 0.006) << a;
}

// Every step slips (p = 1) in a 1x5 torus with a home at column 0 and no energy: the agent that
// wants to stay walks where the draws send it. By hand: east +1, west -1 (mod 5), north and south
// land on the same row of a one-row torus; maintenance refills only on a stay at home; energy runs
// out at step 10.
TEST(life_with_slips, every_step_slipping_follows_the_draws) {
  JobConfig c = one_world({"H0000"});
  c.agent.slip_probability = 1.0;
  const Environment env(c);
  for (std::uint64_t key : {1u, 2u, 77u, 123456789u}) {
    const Trial trial{0, 0, 0, key};
    const LifeRecord r = both(env, always(kStay), trial);
    ASSERT_EQ(r.life.age, 10);
    EXPECT_EQ(r.life.cause, DeathCause::energy);
    int col = 0;
    double maintenance = 1.0;
    for (int t = 1; t <= 10; ++t) {
      const auto a = Action(slip_action(key, t, 1.0));
      const LifeStep& s = r.steps[std::size_t(t - 1)];
      EXPECT_EQ(s.action, a) << "key " << key << " step " << t;
      const bool at_home = col == 0;
      if (a == Action::east) col = (col + 1) % 5;
      if (a == Action::west) col = (col + 4) % 5;
      maintenance -= 0.1;
      if (a == Action::stay && at_home) maintenance = 1.0;
      EXPECT_EQ(s.row, 0);
      EXPECT_EQ(s.col, col) << "key " << key << " step " << t;
      EXPECT_NEAR(s.maintenance, maintenance, 1e-12);
      EXPECT_NEAR(s.energy, 1.0 - 0.1 * t, 1e-12);
    }
  }
}

// With p = 0.5 an agent that always goes east keeps going east except where a draw slips it.
TEST(life_with_slips, half_the_steps_slip) {
  JobConfig c = one_world({"H0000"});
  c.agent.slip_probability = 0.5;
  const Environment env(c);
  int slips = 0;
  for (std::uint64_t key = 10; key < 30; ++key) {
    const LifeRecord r = both(env, always(kEast), Trial{0, 0, 0, key});
    int col = 0;
    for (int t = 1; t <= r.life.age; ++t) {
      const int forced = slip_action(key, t, 0.5);
      const Action a = forced >= 0 ? Action(forced) : Action::east;
      slips += forced >= 0;
      EXPECT_EQ(r.steps[std::size_t(t - 1)].action, a);
      if (a == Action::east) col = (col + 1) % 5;
      if (a == Action::west) col = (col + 4) % 5;
      EXPECT_EQ(r.steps[std::size_t(t - 1)].col, col);
    }
  }
  EXPECT_GT(slips, 40);  // about 100 of the 200 steps
}

// A slip onto a stay at the home refills maintenance, as the agent's own stay would; a slip on the
// step that would have been the stay on an energy cell makes it miss the meal. Layout "HE": an
// agent that always stays on the energy cell (start [0, 1]).
TEST(life_with_slips, a_slip_off_the_energy_cell_misses_the_meal) {
  JobConfig c = one_world({"HE"});
  c.agent.start_col = 1;
  c.world.energy_regrowth_delay = 0;  // without slips it would eat every step
  const Environment still(c);
  const LifeRecord never = both(still, always(kStay), Trial{0, 0, 1, 5});
  EXPECT_EQ(never.life.age, 10);  // energy is full but maintenance runs out: no home
  EXPECT_EQ(never.life.cause, DeathCause::maintenance);
  c.agent.slip_probability = 0.4;
  const Environment env(c);
  for (std::uint64_t key = 0; key < 20; ++key) {
    const LifeRecord r = both(env, always(kStay), Trial{0, 0, 1, key});
    int col = 1;
    double energy = 1.0, maintenance = 1.0;
    for (int t = 1; t <= r.life.age; ++t) {
      const int forced = slip_action(key, t, 0.4);
      const Action a = forced >= 0 ? Action(forced) : Action::stay;
      const int here = col;
      if (a == Action::east || a == Action::west) col = 1 - col;
      energy -= 0.1;
      maintenance -= 0.1;
      if (a == Action::stay && here == 0) maintenance = 1.0;
      if (a == Action::stay && here == 1) energy = 1.0;
      const LifeStep& s = r.steps[std::size_t(t - 1)];
      ASSERT_EQ(s.action, a);
      ASSERT_EQ(s.col, col);
      ASSERT_NEAR(s.energy, energy, 1e-12);
      ASSERT_NEAR(s.maintenance, maintenance, 1e-12);
    }
    const bool energy_out = energy <= kEmptyLevel;
    EXPECT_EQ(r.life.cause, energy_out                   ? DeathCause::energy
                            : maintenance <= kEmptyLevel ? DeathCause::maintenance
                                                         : DeathCause::max_age);
  }
}

TEST(random_start, draws_every_empty_cell_and_nothing_else) {
  JobConfig c = one_world({"HE0", "0E0"});
  c.agent.random_start = true;
  const Environment env(c);
  std::map<std::pair<int, int>, int> seen;
  for (int g = 1; g <= 300; ++g) {
    const auto trials = draw_trials(env, 3, g, TrialStream::training);
    ASSERT_EQ(trials.size(), 1u);
    ++seen[{trials[0].start_row, trials[0].start_col}];
  }
  ASSERT_EQ(seen.size(), 3u);
  for (const auto& [cell, n] : seen) {
    EXPECT_EQ(c.world.layout[std::size_t(cell.first)][std::size_t(cell.second)], '0');
    EXPECT_GT(n, 60);  // about 100 each
  }
}

// The only empty cell of "HE", "E0" is [1, 1]: a random start always lands there. An agent that
// always goes north then alternates between [0, 1] (energy, never eaten) and [1, 1].
TEST(random_start, the_life_starts_on_the_drawn_cell) {
  JobConfig c = one_world({"HE", "E0"});
  c.agent.random_start = true;
  const Environment env(c);
  const Trial t = draw_trials(env, 1, 1, TrialStream::training)[0];
  EXPECT_EQ(t.start_row, 1);
  EXPECT_EQ(t.start_col, 1);
  const LifeRecord r = both(env, always(kNorth), t);
  ASSERT_EQ(r.life.age, 10);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.steps[std::size_t(k)].row, k % 2 == 0 ? 0 : 1);
    EXPECT_EQ(r.steps[std::size_t(k)].col, 1);
  }
}

TEST(trials, are_common_to_a_generation_and_new_in_the_next) {
  JobConfig c = one_world({"H000", "0000", "000E", "0E00"});
  c.agent.slip_probability = 0.1;
  c.agent.random_start = true;
  c.episodes = 3;
  const Environment env(c);
  const auto a = draw_trials(env, 7, 4, TrialStream::training);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a, draw_trials(env, 7, 4, TrialStream::training));  // a pure function
  EXPECT_NE(a, draw_trials(env, 7, 5, TrialStream::training));  // the next generation
  EXPECT_NE(a, draw_trials(env, 8, 4, TrialStream::training));  // another run
  EXPECT_NE(a, draw_trials(env, 7, 4, TrialStream::test));      // the test lives
  EXPECT_NE(a[0].slip_key, a[1].slip_key);                      // episodes differ

  // Deterministic lives: the trials are the worlds' fixed starts, whatever seed or generation.
  JobConfig d;
  d.worlds = {d.world, d.world};
  d.worlds[1].start = std::pair{2, 1};
  d.episodes = 2;
  const Environment fixed(d);
  const auto f = draw_trials(fixed, 1, 1, TrialStream::training);
  EXPECT_EQ(f, draw_trials(fixed, 99, 1234, TrialStream::training));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], (Trial{0, 0, 0, 0}));
  EXPECT_EQ(f[1], (Trial{0, 0, 0, 0}));
  EXPECT_EQ(f[2], (Trial{1, 2, 1, 0}));
  EXPECT_EQ(f[3], (Trial{1, 2, 1, 0}));
}

// Two worlds, 2 episodes each: the score is the sum of the four ages ("mean") or the lowest.
// Energy 0.5 lasts 5 steps; an agent that always stays lives 5 steps at home ("H0") and 5 on
// the empty cell of "E0", but on the energy cell of "E0" it eats at steps 1 and 9 (regrowth 7)
// and reaches max_age 7 before its maintenance (no home) runs out at step 10.
TEST(several_worlds, the_score_sums_or_takes_the_lowest_age) {
  JobConfig c;
  WorldConfig home, food;
  home.layout = {"H0"};
  home.start = std::pair{0, 0};
  food.layout = {"E0"};
  food.start = std::pair{0, 1};
  c.worlds = {home, food};
  c.world = home;
  c.episodes = 2;
  c.agent.max_age = 7;
  c.agent.initial_energy = 0.5;
  Population p(2, genome_length(c.network));
  const auto genes = always(kStay);
  for (std::size_t i = 0; i < 2; ++i) std::copy(genes.begin(), genes.end(), p.genome(i).begin());

  auto scores = [&](const JobConfig& config, PopulationEvaluator::Path path, std::uint64_t steps) {
    const Environment env(config);
    PopulationEvaluator evaluator(env, path);
    p.fitness.assign(2, kUnknownFitness);
    EXPECT_EQ(evaluator.evaluate(p, 0, 2, draw_trials(env, 1, 1, TrialStream::training)), steps);
    EXPECT_EQ(p.fitness[0], p.fitness[1]);
    return p.fitness[0];
  };
  for (auto path : {PopulationEvaluator::Path::fast, PopulationEvaluator::Path::reference}) {
    c.worlds[1].start = std::pair{0, 1};
    c.aggregate = Aggregate::mean;
    EXPECT_EQ(scores(c, path, 2 * 20), 5 + 5 + 5 + 5);
    c.worlds[1].start = std::pair{0, 0};
    EXPECT_EQ(scores(c, path, 2 * 24), 5 + 5 + 7 + 7);
    c.aggregate = Aggregate::min;
    EXPECT_EQ(scores(c, path, 2 * 24), 5);
  }
}

}  // namespace
}  // namespace ala

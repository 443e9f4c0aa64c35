// Lives computed by hand (SPEC section 2), each checked on the reference evaluator and on the
// fast population evaluator.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "ala/life/life.hpp"
#include "ala/life/population_evaluator.hpp"
#include "genome_builder.hpp"

namespace ala {
namespace {

using testing::GenomeBuilder;

constexpr int kStay = 0, kNorth = 1, kEast = 2;
constexpr int kFullEnergyInput = 2;

LifeRecord both(const JobConfig& c, const std::vector<double>& genes) {
  const Environment env(c);
  LifeRecord r = live_recorded(env, genes);
  EXPECT_EQ(live(env, genes), r.life);
  PopulationEvaluator fast(env);
  const double* g = genes.data();
  Life lives[1];
  fast.evaluate(std::span<const double* const>(&g, 1), lives);
  EXPECT_EQ(lives[0], r.life) << "the fast evaluator disagrees with the reference";
  EXPECT_EQ(r.steps.size(), std::size_t(r.life.age));
  return r;
}

std::vector<double> always(int action) { return GenomeBuilder().b_out(action, 1.0).genes(); }

TEST(life_hand_computed, always_staying_at_home_dies_of_energy_at_age_10) {
  const JobConfig c;  // starts on the home cell at [0, 0]
  const LifeRecord r = both(c, always(kStay));
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.life.cause, DeathCause::energy);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.steps[k].action, Action::stay);
    EXPECT_EQ(r.steps[k].row, 0);
    EXPECT_EQ(r.steps[k].col, 0);
    EXPECT_NEAR(r.steps[k].energy, 1.0 - 0.1 * (k + 1), 1e-12);
    // Home refills maintenance every stay, capped at max_maintenance.
    EXPECT_EQ(r.steps[k].maintenance, 1.0);
  }
}

TEST(life_hand_computed, maintenance_refill_is_capped) {
  JobConfig c;
  c.agent.initial_maintenance = 0.5;  // 0.5 - 0.1 + 1.0 = 1.4, capped to 1.0
  c.agent.max_maintenance = 1.0;
  const LifeRecord r = both(c, always(kStay));
  EXPECT_EQ(r.steps[0].maintenance, 1.0);
  c.world.maintenance_per_home = 0.25;  // 0.5 - 0.1 + 0.25 = 0.65, under the cap
  const LifeRecord smaller = both(c, always(kStay));
  EXPECT_NEAR(smaller.steps[0].maintenance, 0.65, 1e-12);
}

// Stays on a full energy cell, walks east otherwise: o_stay = 2 x2, o_east = 1.
std::vector<double> stay_on_full_energy_else_east() {
  return GenomeBuilder()
      .w_in(0, kFullEnergyInput, 1.0)
      .w_out(kStay, 0, 2.0)
      .b_out(kEast, 1.0)
      .genes();
}

TEST(life_hand_computed, walks_to_an_energy_cell_and_refills) {
  JobConfig c;
  c.world.layout = {"HE00"};  // torus, 1 x 4
  const LifeRecord r = both(c, stay_on_full_energy_else_east());
  // t1 east to the energy cell; t2 stay and refill; then the cell is empty for 7 steps, so the
  // agent walks round the ring (passing it at t7) until maintenance runs out at t10.
  const Action expected[] = {Action::east, Action::stay, Action::east, Action::east, Action::east,
                             Action::east, Action::east, Action::east, Action::east, Action::east};
  const int cols[] = {1, 1, 2, 3, 0, 1, 2, 3, 0, 1};
  ASSERT_EQ(r.life.age, 10);
  EXPECT_EQ(r.life.cause, DeathCause::maintenance);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.steps[k].action, expected[k]) << "step " << k + 1;
    EXPECT_EQ(r.steps[k].col, cols[k]) << "step " << k + 1;
  }
  EXPECT_NEAR(r.steps[0].energy, 0.9, 1e-12);
  EXPECT_EQ(r.steps[1].energy, 1.0);  // 0.9 - 0.1 + 1.0, capped
  EXPECT_NEAR(r.steps[9].energy, 0.2, 1e-12);
  EXPECT_NEAR(r.steps[9].maintenance, 0.0, 1e-12);
}

TEST(life_hand_computed, energy_cell_is_empty_for_exactly_the_regrowth_delay) {
  JobConfig c;
  c.world.layout = {"E"};  // always on the one energy cell
  c.agent.initial_maintenance = 1.0;
  c.agent.maintenance_cost = 0.05;  // lives long enough to see two regrowths
  const LifeRecord r = both(c, always(kStay));
  // Taken at t1: empty during t2..t8, full again at t9; taken at t9: full again at t17.
  std::vector<int> refills;
  double before = c.agent.initial_energy;
  for (const LifeStep& s : r.steps) {
    if (s.energy > before - 0.1 + 1e-12) refills.push_back(s.t);
    before = s.energy;
  }
  EXPECT_EQ(refills, (std::vector<int>{1, 9, 17}));
  EXPECT_NEAR(r.steps[7].energy, 0.3, 1e-12);  // t8: seven steps without food
  EXPECT_EQ(r.life.cause, DeathCause::maintenance);
  EXPECT_EQ(r.life.age, 20);
}

TEST(life_hand_computed, regrowth_delay_zero_refills_every_step) {
  JobConfig c;
  c.world.layout = {"E"};
  c.world.energy_regrowth_delay = 0;
  const LifeRecord r = both(c, always(kStay));
  for (const LifeStep& s : r.steps) EXPECT_EQ(s.energy, 1.0);
  EXPECT_EQ(r.life.cause, DeathCause::maintenance);
}

TEST(life_hand_computed, torus_wraps_where_a_bounded_edge_stops) {
  JobConfig c;  // 4 x 4, start [0, 0]
  const LifeRecord torus = both(c, always(kNorth));
  EXPECT_EQ(torus.steps[0].row, 3);
  EXPECT_EQ(torus.steps[1].row, 2);
  EXPECT_EQ(torus.steps[3].row, 0);
  c.world.topology = Topology::bounded;
  const LifeRecord bounded = both(c, always(kNorth));
  for (const LifeStep& s : bounded.steps) {
    EXPECT_EQ(s.action, Action::north);
    EXPECT_EQ(s.row, 0);
  }
  // A move into the edge still costs: same death as any other life without food.
  EXPECT_EQ(bounded.life.age, 10);
  EXPECT_EQ(bounded.life.cause, DeathCause::energy);
  EXPECT_NEAR(bounded.steps[0].energy, 0.9, 1e-12);
}

TEST(life_hand_computed, non_finite_network_dies_of_brain_without_counting_the_step) {
  // h0 = 1e100 * c: 1e100, 1e200, 1e300, then inf at the fourth step.
  const auto genes = GenomeBuilder().w_ctx(0, 0, 1e100).c0(0, 1.0).w_out(kEast, 0, 1.0).genes();
  JobConfig c;
  const LifeRecord r = both(c, genes);
  EXPECT_EQ(r.life.cause, DeathCause::brain);
  EXPECT_EQ(r.life.age, 3);
  EXPECT_EQ(r.steps.back().col, 3);
  for (Activation a : {Activation::tanh, Activation::sigmoid, Activation::relu}) {
    c.network.activation = a;
    // A NaN input weight poisons every step at once (relu maps NaN to 0, so it lives on).
    auto nan_genes = GenomeBuilder(c.network).b_hidden(0, std::nan("")).genes();
    const LifeRecord n = both(c, nan_genes);
    if (a == Activation::relu) {
      EXPECT_NE(n.life.cause, DeathCause::brain);
    } else {
      EXPECT_EQ(n.life.cause, DeathCause::brain) << to_string(a);
      EXPECT_EQ(n.life.age, 0);
    }
  }
}

TEST(life_hand_computed, argmax_ties_go_to_the_lowest_index) {
  JobConfig c;
  const LifeRecord zeros = both(c, GenomeBuilder().genes());  // all outputs 0: stay
  EXPECT_EQ(zeros.steps[0].action, Action::stay);
  const LifeRecord tie = both(c, GenomeBuilder().b_out(kNorth, 0.5).b_out(kEast, 0.5).genes());
  for (const LifeStep& s : tie.steps) EXPECT_EQ(s.action, Action::north);
}

TEST(life_hand_computed, survives_to_max_age) {
  JobConfig c;
  c.agent.max_age = 5;
  const LifeRecord short_life = both(c, always(kStay));
  EXPECT_EQ(short_life.life.age, 5);
  EXPECT_EQ(short_life.life.cause, DeathCause::max_age);

  // A life that keeps itself: on the ring "HE", a context node toggles h0 = 1 - c between 1 and
  // 0, so the agent stays (o_stay = h0 = 1 > o_east = 0.5), moves east, stays, moves east...:
  // a stay at home at t1, 5, 9, ... and on the energy cell at t3, 7, 11, ...
  c.agent.max_age = 500;
  c.world.layout = {"HE"};
  c.world.energy_regrowth_delay = 3;  // taken at t3, empty t4..t6, full again at t7
  const auto genes = GenomeBuilder()
                         .b_hidden(0, 1.0)
                         .w_ctx(0, 0, -1.0)
                         .c0(0, 0.0)
                         .w_out(kStay, 0, 1.0)
                         .b_out(kEast, 0.5)
                         .genes();
  const LifeRecord r = both(c, genes);
  EXPECT_EQ(r.life.age, 500);
  EXPECT_EQ(r.life.cause, DeathCause::max_age);
  const Action cycle[] = {Action::stay, Action::east, Action::stay, Action::east};
  for (int k = 0; k < 500; ++k) ASSERT_EQ(r.steps[k].action, cycle[k % 4]) << "step " << k + 1;
  EXPECT_EQ(r.steps[2].energy, 1.0);
  EXPECT_EQ(r.steps[6].energy, 1.0);  // full again at t7, exactly after the delay

  c.world.energy_regrowth_delay = 4;  // still empty at t7: no refill then, only at t11
  const LifeRecord slower = both(c, genes);
  EXPECT_NEAR(slower.steps[6].energy, 0.6, 1e-12);
  EXPECT_EQ(slower.steps[10].energy, 1.0);
}

TEST(life_hand_computed, energy_is_checked_before_maintenance) {
  JobConfig c;
  c.world.layout = {"00", "00"};  // no food, no home: both levels reach 0 at step 10
  const LifeRecord r = both(c, always(kEast));
  EXPECT_EQ(r.life.age, 10);
  EXPECT_EQ(r.life.cause, DeathCause::energy);
}

}  // namespace
}  // namespace ala

// The reference evaluator: SPEC section 2, one step after the other, as plainly as it reads.
#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "ala/life/life.hpp"
#include "ala/network/network_shape.hpp"
#include "network/activation.hpp"

namespace ala {
namespace {

// The distance from (row, col) to the nearest cell of the world for which `is` holds, or -1:
// every cell looked at, as plainly as the sense reads.
template <class Is>
int nearest(const World& world, int row, int col, Is is) {
  int best = -1;
  for (int r = 0; r < world.rows(); ++r)
    for (int c = 0; c < world.cols(); ++c)
      if (is(r, c)) {
        const int d = world.distance(row, col, r, c);
        if (best < 0 || d < best) best = d;
      }
  return best;
}

// The further senses (senses.hpp), from input j on. `full(e)` says whether energy cell e is full
// now; `last` is the previous step's action, or -1 on the first step; `drive` the level that
// drives the agent (driving_level).
template <class Full>
void sense_further(const World& world, const Senses& senses, int row, int col, int last, int drive,
                   Full full, std::vector<double>& x, int j) {
  // Here, then north, east, south, west: the cells a move would reach (a wall: here).
  int probe_row[5], probe_col[5];
  for (int d = 0; d < 5; ++d) {
    probe_row[d] = row;
    probe_col[d] = col;
    world.move(Action(d), probe_row[d], probe_col[d]);
  }
  auto full_energy = [&](int r, int c) {
    return world.cell(r, c) == Cell::energy && full(world.energy_index(r, c));
  };
  if (senses.neighbours)
    for (int d = 1; d < 5; ++d) {
      const int r = probe_row[d], c = probe_col[d];
      x[j++] = world.cell(r, c) == Cell::home ? 1.0 : 0.0;
      x[j++] = world.cell(r, c) == Cell::energy ? 1.0 : 0.0;
      x[j++] = full_energy(r, c) ? 1.0 : 0.0;
    }
  if (senses.smell) {
    auto any_energy = [&](int r, int c) { return world.cell(r, c) == Cell::energy; };
    auto home = [&](int r, int c) { return world.cell(r, c) == Cell::home; };
    for (int d = 0; d < 5; ++d)
      x[j++] = scent(nearest(world, probe_row[d], probe_col[d], full_energy), world.rows(),
                     world.cols());
    for (int d = 0; d < 5; ++d)
      x[j++] =
          scent(nearest(world, probe_row[d], probe_col[d], any_energy), world.rows(), world.cols());
    for (int d = 0; d < 5; ++d)
      x[j++] = scent(nearest(world, probe_row[d], probe_col[d], home), world.rows(), world.cols());
  }
  if (senses.drive) {
    auto needed = [&](int r, int c) {
      return drive == 0   ? world.cell(r, c) == Cell::energy
             : drive == 1 ? world.cell(r, c) == Cell::home
                          : world.variable(r, c) == drive - 2;
    };
    int distance[5], least = -1;
    for (int d = 0; d < 5; ++d) {
      distance[d] = nearest(world, probe_row[d], probe_col[d], needed);
      if (distance[d] >= 0 && (least < 0 || distance[d] < least)) least = distance[d];
    }
    for (int d = 0; d < 5; ++d) x[j++] = least >= 0 && distance[d] == least ? 1.0 : 0.0;
  }
  if (senses.last_action)
    for (int k = 0; k < 5; ++k) x[j++] = last == k ? 1.0 : 0.0;
}

template <bool kRecord>
LifeRecord live_impl(const Environment& env, std::span<const double> g, const Trial& trial) {
  const NetworkShape n = NetworkShape::from(env.network);
  const AgentConfig& a = env.agent;
  const World& world = env.worlds[std::size_t(trial.world)];
  const WorldConfig& wc = env.world_configs[std::size_t(trial.world)];

  int row = trial.start_row, col = trial.start_col;
  double energy = a.initial_energy, maintenance = a.initial_maintenance;
  std::vector<double> context(g.begin() + n.context_init(), g.begin() + n.genome_length());
  std::vector<int> empty_for(world.energy_cells(), 0);  // steps left until a cell is full
  // The further variables: their levels, and the timers of their cells.
  const std::vector<VariableConfig>& vars = a.variables;
  std::vector<double> level(vars.size());
  for (std::size_t v = 0; v < vars.size(); ++v) level[v] = vars[v].initial;
  std::vector<int> var_empty_for(world.variable_cells(), 0);
  std::vector<double> x(n.inputs), o(n.outputs);
  // h[k]: the values of hidden layer k; layer 0 holds the context nodes.
  std::vector<std::vector<double>> h(std::size_t(n.layers()));
  for (int k = 0; k < n.layers(); ++k) h[std::size_t(k)].resize(std::size_t(n.layer_size(k)));

  LifeRecord record;
  int age = 0;
  int last_action = -1;  // the previous step's action (the last_action sense)
  while (true) {
    // 1. Sense.
    const Cell here = world.cell(row, col);
    const int e = world.energy_index(row, col);
    x[0] = here == Cell::home ? 1.0 : 0.0;
    x[1] = here == Cell::energy ? 1.0 : 0.0;
    x[2] = here == Cell::energy && empty_for[e] == 0 ? 1.0 : 0.0;
    x[3] = energy;
    x[4] = maintenance;
    // Then each further variable: on its cell, its cell full here (if it regrows), its level.
    const int here_var = world.variable(row, col);
    const int slot = world.variable_slot(row, col);
    const bool on_full_var = here_var >= 0 && var_empty_for[slot] == 0;
    int j = kInputs;
    for (int v = 0; v < int(vars.size()); ++v) {
      x[j++] = here_var == v ? 1.0 : 0.0;
      if (vars[v].regrowth_delay > 0) x[j++] = here_var == v && on_full_var ? 1.0 : 0.0;
      x[j++] = level[v];
    }
    // Then the further senses.
    if (!a.senses.paper()) {
      int drive = 0;
      if (a.senses.drive) {
        std::vector<double> maxima;
        for (const VariableConfig& v : vars) maxima.push_back(v.max);
        drive = driving_level(energy, a.max_energy, maintenance, a.max_maintenance, level.data(),
                              maxima.data(), int(vars.size()));
      }
      sense_further(
          world, a.senses, row, col, last_action, drive,
          [&](int cell) { return empty_for[std::size_t(cell)] == 0; }, x, j);
    }

    // 2. Think: bias, then inputs, then context, in index order.
    bool finite = true;
    std::vector<double>& h1 = h[0];
    for (int i = 0; i < n.hidden; ++i) {
      double s = g[n.b_hidden() + i];
      for (int in = 0; in < n.inputs; ++in) s += g[n.w_in() + i * n.inputs + in] * x[in];
      for (int k = 0; k < n.context; ++k) s += g[n.w_ctx() + i * n.context + k] * context[k];
      h1[i] = activate(n.activation_of(0), s);
      finite = finite && std::isfinite(h1[i]);
    }
    // Further hidden layers: bias, then the layer before, in index order.
    for (int layer = 1; layer < n.layers(); ++layer) {
      const std::vector<double>& in = h[std::size_t(layer - 1)];
      std::vector<double>& out = h[std::size_t(layer)];
      const int from = int(in.size());
      for (int i = 0; i < int(out.size()); ++i) {
        double s = g[n.b_layer(layer) + i];
        for (int k = 0; k < from; ++k) s += g[n.w_layer(layer) + i * from + k] * in[k];
        out[i] = activate(n.activation_of(layer), s);
        finite = finite && std::isfinite(out[i]);
      }
    }
    const std::vector<double>& last = h.back();
    const int H = n.last_hidden();
    for (int k = 0; k < n.outputs; ++k) {
      double s = g[n.b_out() + k];
      for (int i = 0; i < H; ++i) s += g[n.w_out() + k * H + i] * last[i];
      o[k] = activate(n.activation_of(n.layers()), s);
      finite = finite && std::isfinite(o[k]);
    }
    if (!finite) {
      record.life = {age, DeathCause::brain};
      return record;
    }

    // 3. Act: the largest output, ties to the lowest index; the context is kept for next step.
    // A slip replaces the chosen action by a random one (drawn whether or not it is needed).
    int best = 0;
    for (int k = 1; k < n.outputs; ++k)
      if (o[k] > o[best]) best = k;
    if (a.slip_probability > 0.0) {
      const int forced = slip_action(trial.slip_key, age + 1, a.slip_probability);
      if (forced >= 0) best = forced;
    }
    const auto action = Action(best);
    last_action = best;
    for (int k = 0; k < n.context; ++k) context[k] = h1[k];

    // 4. Move.
    world.move(action, row, col);

    // 5. Pay.
    energy -= a.energy_cost;
    maintenance -= a.maintenance_cost;
    for (std::size_t v = 0; v < vars.size(); ++v) level[v] -= vars[v].cost;

    // 6. Refill, on a stay only.
    int emptied = -1;
    if (action == Action::stay) {
      if (here == Cell::home)
        maintenance = std::min(a.max_maintenance, maintenance + wc.maintenance_per_home);
      if (here == Cell::energy && empty_for[e] == 0) {
        energy = std::min(a.max_energy, energy + wc.energy_per_cell);
        empty_for[e] = wc.energy_regrowth_delay;
        emptied = e;
      }
    }
    int var_emptied = -1;
    if (action == Action::stay && on_full_var) {
      const VariableConfig& v = vars[std::size_t(here_var)];
      level[here_var] = std::min(v.max, level[here_var] + v.refill);
      var_empty_for[slot] = v.regrowth_delay;
      var_emptied = slot;
    }

    // 7. Timers of the cells emptied before this step advance.
    for (int c = 0; c < world.energy_cells(); ++c)
      if (c != emptied && empty_for[c] > 0) --empty_for[c];
    for (int c = 0; c < world.variable_cells(); ++c)
      if (c != var_emptied && var_empty_for[c] > 0) --var_empty_for[c];

    // 8. Age.
    ++age;
    if constexpr (kRecord)
      record.steps.push_back({age, action, row, col, energy, maintenance, level, x});

    // 9. Death.
    if (energy <= kEmptyLevel) {
      record.life = {age, DeathCause::energy};
      return record;
    }
    if (maintenance <= kEmptyLevel) {
      record.life = {age, DeathCause::maintenance};
      return record;
    }
    for (std::size_t v = 0; v < vars.size(); ++v)
      if (level[v] <= kEmptyLevel) {
        record.life = {age, DeathCause::variable, int(v)};
        return record;
      }
    if (age == a.max_age) {
      record.life = {age, DeathCause::max_age};
      return record;
    }
  }
}

Trial fixed_trial(const Environment& env) {
  Trial t;
  std::tie(t.start_row, t.start_col) = env.start(0);
  return t;
}

}  // namespace

Life live(const Environment& env, std::span<const double> genes, const Trial& trial) {
  return live_impl<false>(env, genes, trial).life;
}

LifeRecord live_recorded(const Environment& env, std::span<const double> genes,
                         const Trial& trial) {
  LifeRecord r = live_impl<true>(env, genes, trial);
  r.cause = cause_name(r.life, env.agent);
  for (const VariableConfig& v : env.agent.variables) r.variable_names.push_back(v.name);
  if (!env.agent.senses.paper()) r.input_names = input_names(env.agent.variables, env.agent.senses);
  return r;
}

Life live(const Environment& env, std::span<const double> genes) {
  return live(env, genes, fixed_trial(env));
}

LifeRecord live_recorded(const Environment& env, std::span<const double> genes) {
  return live_recorded(env, genes, fixed_trial(env));
}

const char* to_string(DeathCause c) {
  static constexpr const char* kNames[] = {"energy", "maintenance", "brain", "max_age", "variable"};
  return kNames[int(c)];
}

std::string cause_name(const Life& life, const AgentConfig& agent) {
  if (life.cause == DeathCause::variable) return agent.variables[std::size_t(life.variable)].name;
  return to_string(life.cause);
}

}  // namespace ala

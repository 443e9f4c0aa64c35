// The fast evaluator: four agents per step, one per lane of a four-double vector.
//
// Genome weights are interleaved gene by gene (gene g of lane l at weights[4 g + l]), so the
// reference's scalar sum for one neuron becomes the same sum over vectors: each lane sees exactly
// the reference's operations in the reference's order. The world step (sensing, argmax, moving,
// paying, refilling) stays scalar per lane. When a lane's agent dies the next unevaluated genome
// is loaded into it, so the vectors stay full until the last few genomes.
#include "ala/population_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "activation.hpp"
#include "ala/network_shape.hpp"

namespace ala {
namespace {

constexpr int kLanes = 4;
using Vec = double __attribute__((vector_size(kLanes * sizeof(double))));

// Network sizes known at compile time (the defaults) or only at run time.
struct DefaultDims {
  static constexpr int hidden = 20;
  static constexpr int context = 15;
};
struct RuntimeDims {
  int hidden;
  int context;
};

struct Lane {
  std::size_t genome = 0;
  bool busy = false;
  int row = 0, col = 0;
  int age = 0;
  double energy = 0, maintenance = 0;
};

}  // namespace

struct PopulationEvaluator::Impl {
  explicit Impl(const Environment& e)
      : env(e),
        shape(NetworkShape::from(e.network)),
        weights(shape.genome_length()),
        context(std::max(shape.context, 1)),
        hidden(shape.hidden),
        full_from(std::size_t(kLanes) * std::max(e.world.energy_cells(), 1)) {}

  const Environment& env;
  NetworkShape shape;
  std::vector<Vec> weights;  // one Vec per gene
  std::vector<Vec> context;
  std::vector<Vec> hidden;
  // full_from[lane * cells + e]: the first step number at which energy cell e is full again.
  std::vector<int> full_from;
  Lane lanes[kLanes];

  void load(int l, const double* genes, std::size_t genome) {
    const std::size_t length = shape.genome_length();
    for (std::size_t g = 0; g < length; ++g) weights[g][l] = genes[g];
    for (int k = 0; k < shape.context; ++k) context[k][l] = genes[shape.context_init() + k];
    const int cells = env.world.energy_cells();
    std::fill_n(full_from.begin() + std::ptrdiff_t(l) * cells, cells, 0);
    lanes[l] = Lane{genome, true, env.agent.start_row, env.agent.start_col, 0,
                    env.agent.initial_energy, env.agent.initial_maintenance};
  }

  void clear(int l) {
    for (auto& w : weights) w[l] = 0.0;
    for (auto& c : context) c[l] = 0.0;
    lanes[l].busy = false;
  }

  // Lives genomes[i] for each i, writing ages[i] and causes[i]. Returns the agent-steps.
  template <class Dims, Activation F, bool kTrace>
  std::uint64_t run(Dims dims, const double* const* genomes, std::size_t count, Life* lives,
                    std::vector<Action>* trace);

  template <bool kTrace>
  std::uint64_t dispatch(const double* const* genomes, std::size_t count, Life* lives,
                         std::vector<Action>* trace) {
    const bool fixed = shape.hidden == DefaultDims::hidden && shape.context == DefaultDims::context;
    const RuntimeDims dyn{shape.hidden, shape.context};
    auto with = [&]<Activation F>() {
      return fixed ? run<DefaultDims, F, kTrace>({}, genomes, count, lives, trace)
                   : run<RuntimeDims, F, kTrace>(dyn, genomes, count, lives, trace);
    };
    switch (shape.activation) {
      case Activation::linear: return with.template operator()<Activation::linear>();
      case Activation::tanh: return with.template operator()<Activation::tanh>();
      case Activation::sigmoid: return with.template operator()<Activation::sigmoid>();
      case Activation::relu: return with.template operator()<Activation::relu>();
    }
    return 0;
  }
};

template <class Dims, Activation F, bool kTrace>
std::uint64_t PopulationEvaluator::Impl::run(Dims dims, const double* const* genomes,
                                             std::size_t count, Life* lives,
                                             std::vector<Action>* trace) {
  const int H = dims.hidden, C = dims.context;
  constexpr int I = kInputs, O = kOutputs;
  const World& world = env.world;
  const AgentConfig& agent = env.agent;
  const WorldConfig& wc = env.world_config;
  const int cells = world.energy_cells();
  const Vec* w_in = weights.data() + shape.w_in();
  const Vec* w_ctx = weights.data() + shape.w_ctx();
  const Vec* b_h = weights.data() + shape.b_hidden();
  const Vec* w_out = weights.data() + shape.w_out();
  const Vec* b_o = weights.data() + shape.b_out();
  Vec* ctx = context.data();
  Vec* h = hidden.data();

  std::size_t next = 0;
  int busy = 0;
  for (int l = 0; l < kLanes; ++l) {
    if (next < count) {
      load(l, genomes[next], next);
      ++next;
      ++busy;
    } else {
      clear(l);
    }
  }

  std::uint64_t steps = 0;
  while (busy > 0) {
    // 1. Sense, every lane.
    Vec x[I];
    bool on_full_energy[kLanes];
    Cell here[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const Lane& a = lanes[l];
      here[l] = world.cell(a.row, a.col);
      const int e = world.energy_index(a.row, a.col);
      on_full_energy[l] = e >= 0 && a.age + 1 >= full_from[std::size_t(l) * cells + e];
      x[0][l] = here[l] == Cell::home ? 1.0 : 0.0;
      x[1][l] = here[l] == Cell::energy ? 1.0 : 0.0;
      x[2][l] = on_full_energy[l] ? 1.0 : 0.0;
      x[3][l] = a.energy;
      x[4][l] = a.maintenance;
    }

    // 2. Think: the same sums as the reference, lane by lane.
    Vec bad{};
    for (int i = 0; i < H; ++i) {
      Vec s = b_h[i];
      for (int j = 0; j < I; ++j) s += w_in[i * I + j] * x[j];
      for (int k = 0; k < C; ++k) s += w_ctx[i * C + k] * ctx[k];
      if constexpr (F != Activation::linear) {
        for (int l = 0; l < kLanes; ++l) s[l] = activate<F>(s[l]);
        bad += s - s;  // 0 where finite, NaN otherwise
      }
      h[i] = s;
    }
    Vec o[O];
    for (int k = 0; k < O; ++k) {
      Vec s = b_o[k];
      for (int i = 0; i < H; ++i) s += w_out[k * H + i] * h[i];
      if constexpr (F != Activation::linear)
        for (int l = 0; l < kLanes; ++l) s[l] = activate<F>(s[l]);
      // With the identity, a non-finite hidden value makes every output sum non-finite, so
      // checking the outputs checks the hidden layer too.
      bad += s - s;
      o[k] = s;
    }
    for (int k = 0; k < C; ++k) ctx[k] = h[k];

    // 3-9, lane by lane.
    for (int l = 0; l < kLanes; ++l) {
      Lane& a = lanes[l];
      if (!a.busy) continue;
      DeathCause cause;
      bool dead = false;
      if (bad[l] != 0.0) {  // NaN compares unequal too
        cause = DeathCause::brain;
        dead = true;
      } else {
        int best = 0;
        for (int k = 1; k < O; ++k)
          if (o[k][l] > o[best][l]) best = k;
        const auto action = Action(best);
        if constexpr (kTrace) trace[a.genome].push_back(action);
        world.move(action, a.row, a.col);
        a.energy -= agent.energy_cost;
        a.maintenance -= agent.maintenance_cost;
        ++a.age;  // a.age is now this step's number
        if (action == Action::stay) {
          if (here[l] == Cell::home)
            a.maintenance = std::min(agent.max_maintenance, a.maintenance + wc.maintenance_per_home);
          if (on_full_energy[l]) {
            a.energy = std::min(agent.max_energy, a.energy + wc.energy_per_cell);
            full_from[std::size_t(l) * cells + world.energy_index(a.row, a.col)] =
                a.age + wc.energy_regrowth_delay + 1;
          }
        }
        if (a.energy <= kEmptyLevel) {
          cause = DeathCause::energy;
          dead = true;
        } else if (a.maintenance <= kEmptyLevel) {
          cause = DeathCause::maintenance;
          dead = true;
        } else if (a.age == agent.max_age) {
          cause = DeathCause::max_age;
          dead = true;
        }
      }
      if (!dead) continue;
      lives[a.genome] = Life{a.age, cause};
      steps += std::uint64_t(a.age);
      if (next < count) {
        load(l, genomes[next], next);
        ++next;
      } else {
        clear(l);
        --busy;
      }
    }
  }
  return steps;
}

PopulationEvaluator::PopulationEvaluator(const Environment& env)
    : impl_(std::make_unique<Impl>(env)) {}
PopulationEvaluator::~PopulationEvaluator() = default;

std::uint64_t PopulationEvaluator::evaluate(Population& p, std::size_t begin, std::size_t end) {
  std::vector<const double*> genomes;
  std::vector<std::size_t> which;
  for (std::size_t i = begin; i < end; ++i) {
    if (p.fitness[i] != kUnknownFitness) continue;
    genomes.push_back(p.genome(i).data());
    which.push_back(i);
  }
  std::vector<Life> lives(genomes.size());
  const std::uint64_t steps =
      impl_->dispatch<false>(genomes.data(), genomes.size(), lives.data(), nullptr);
  for (std::size_t k = 0; k < which.size(); ++k) p.fitness[which[k]] = lives[k].age;
  return steps;
}

void PopulationEvaluator::evaluate(std::span<const double* const> genomes, std::span<Life> lives) {
  impl_->dispatch<false>(genomes.data(), genomes.size(), lives.data(), nullptr);
}

void PopulationEvaluator::evaluate_traced(std::span<const double* const> genomes,
                                          std::span<Life> lives,
                                          std::span<std::vector<Action>> actions) {
  for (auto& a : actions) a.clear();
  impl_->dispatch<true>(genomes.data(), genomes.size(), lives.data(), actions.data());
}

}  // namespace ala

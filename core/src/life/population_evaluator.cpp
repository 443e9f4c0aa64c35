// The fast evaluator: buffers, and the choice of the widest instruction set this processor has.
// The step loop itself is in lane_kernel.inc, compiled once per instruction set.
#include "ala/life/population_evaluator.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <tuple>
#include <utility>
#include <vector>

#include "ala/agent/senses.hpp"
#include "ala/network/network_shape.hpp"
#include "network/activation.hpp"

namespace ala {
namespace {

// Network sizes known at compile time (the defaults) or only at run time; `body`: the agent has
// further variables (agent.variables) or senses (agent.senses), and so more inputs than the
// paper's five. Without them the kernel compiles exactly as it did before they existed.
struct DefaultDims {
  static constexpr int hidden = 20;
  static constexpr int context = 15;
  static constexpr int layers = 1;
  static constexpr bool body = false;
  static constexpr int inputs = kInputs;
  static constexpr int variables = 0;
};
struct RuntimeDims {
  int hidden;
  int context;
  int layers;
  static constexpr bool body = false;
  static constexpr int inputs = kInputs;
  static constexpr int variables = 0;
};
struct BodyDims {
  int hidden;
  int context;
  int layers;
  static constexpr bool body = true;
  int inputs;
  int variables;
};
// The paper's network sizes with further variables or senses: sizes known at compile time,
// inputs at run time.
struct DefaultBodyDims {
  static constexpr int hidden = 20;
  static constexpr int context = 15;
  static constexpr int layers = 1;
  static constexpr bool body = true;
  int inputs;
  int variables;
};

// One further variable, as plain data; `input` is the index of its first input.
struct KernelVariable {
  double initial, max, cost, refill;
  int regrowth_delay;
  int input;
};

// One world, as plain data.
struct KernelWorld {
  int rows, cols;
  bool torus;
  const Cell* cells;
  const int* energy_index;
  double energy_per_cell, maintenance_per_home;
  int regrowth_delay;
  const int* variable;       // per cell: its further variable, or -1
  const int* variable_slot;  // per cell: its index among the variables' cells, or -1
  // With further senses only (else null): per cell, the cells a move north, east, south, west
  // reaches (probe[cell * 4 + d]); the scents of all energy cells and of home on each cell; and
  // the cell of each energy cell, in energy_index order.
  const int* probe = nullptr;
  const double* energy_scent = nullptr;
  const double* home_scent = nullptr;
  const int* energy_cell = nullptr;
  int energy_count = 0;
  // energy_cell_distance[cell * energy_count + e]: the distance to energy cell e; scent_of[d]:
  // the scent at distance d (SenseTables).
  const int* energy_cell_distance = nullptr;
  const double* scent_of = nullptr;
  const unsigned char* drive_flags = nullptr;
  const double* full_scent = nullptr;  // null with more than kMaskedEnergyCells energy cells
  const unsigned short* neighbour_bits = nullptr;
  const double* static_scent = nullptr;
  // For the drive sense: per cell the distance to the nearest energy cell, home, cell of
  // variable v ([v * cells + cell]); -1 for none.
  const int* energy_distance = nullptr;
  const int* home_distance = nullptr;
  const int* variable_distance = nullptr;
};

// Everything the step loop reads, as plain data.
struct KernelArgs {
  // The worlds, and the most energy cells any of them has.
  const KernelWorld* worlds;
  int energy_cells;
  // The agent.
  double initial_energy, initial_maintenance, max_energy, max_maintenance;
  double energy_cost, maintenance_cost;
  int max_age;
  double slip_probability;
  // The network and where its blocks sit in a genome.
  int hidden, context;
  Activation activation;
  std::size_t length, w_in, w_ctx, b_hidden, w_out, b_out, context_init;
  // Hidden layers; for layer k >= 1 its size and where its W_k and b_k start.
  int layers;
  const int* layer_size;
  const std::size_t* layer_w;
  const std::size_t* layer_b;
  // The lives: life j is genome j / trial_count in trials[j % trial_count]; it goes to lives[j].
  const double* const* genomes;
  const Trial* trials;
  std::size_t trial_count;
  std::size_t count;
  Life* lives;
  std::vector<Action>* trace;
  // Scratch, aligned for the widest vectors.
  double* weights;
  double* context_buffer;
  double* hidden_buffer;
  int* full_from;
  // The further variables (none: `variables` is 0 and the rest unused), and the most cells of
  // them any world has. Per lane: levels[lane * kMaxVariables + v], and the first step number
  // each variable cell is full again, var_full_from[lane * variable_cells + slot].
  int inputs;
  int variables;
  const KernelVariable* vars;
  int variable_cells;
  double* levels;
  int* var_full_from;
  // With `mixed`, each layer's own activation: layer_activation[k] for hidden layer k, [layers]
  // for the outputs (filled in either case). Last, so that the fields before keep their places.
  bool mixed;
  const Activation* layer_activation;
  // The further senses (agent.senses; senses.hpp), their inputs from sense_input on.
  bool sensing;
  Senses senses;
  int sense_input;
};

namespace baseline {
#define ALA_LANES 2
#define ALA_TARGET
#include "lane_kernel.inc"
#undef ALA_TARGET
#undef ALA_LANES
}  // namespace baseline

namespace avx2 {
#define ALA_LANES 4
#define ALA_TARGET __attribute__((target("avx2")))
#include "lane_kernel.inc"
#undef ALA_TARGET
#undef ALA_LANES
}  // namespace avx2

namespace avx512 {
#define ALA_LANES 8
#define ALA_TARGET __attribute__((target("avx512f")))
#include "lane_kernel.inc"
#undef ALA_TARGET
#undef ALA_LANES
}  // namespace avx512

constexpr int kMaxLanes = 8;
constexpr std::size_t kAlignment = 64;

struct AlignedFree {
  void operator()(double* p) const { ::operator delete[](p, std::align_val_t(kAlignment)); }
};
using AlignedBuffer = std::unique_ptr<double[], AlignedFree>;

// Not initialised: the kernel loads or clears every lane before it reads one.
AlignedBuffer aligned_doubles(std::size_t n) {
  return AlignedBuffer(
      static_cast<double*>(::operator new[](n * sizeof(double), std::align_val_t(kAlignment))));
}

PopulationEvaluator::InstructionSet detect() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return PopulationEvaluator::InstructionSet::avx512;
  if (__builtin_cpu_supports("avx2")) return PopulationEvaluator::InstructionSet::avx2;
  return PopulationEvaluator::InstructionSet::baseline;
}

}  // namespace

struct PopulationEvaluator::Impl {
  Impl(const Environment& e, InstructionSet set)
      : env(e),
        shape(NetworkShape::from(e.network)),
        isa(set),
        weights(aligned_doubles(shape.genome_length() * kMaxLanes)),
        context(aligned_doubles(std::size_t(std::max(shape.context, 1)) * kMaxLanes)),
        hidden(aligned_doubles(std::size_t(shape.hidden_total()) * kMaxLanes)) {
    for (int k = 0; k <= shape.layers(); ++k) layer_activation.push_back(shape.activation_of(k));
    for (int k = 0; k < shape.layers(); ++k) {
      layer_size.push_back(shape.layer_size(k));
      layer_w.push_back(k == 0 ? shape.w_in() : shape.w_layer(k));
      layer_b.push_back(k == 0 ? shape.b_hidden() : shape.b_layer(k));
    }
    int cells = 1;
    const bool sensing = !e.agent.senses.paper();
    // The Environment's tables, or (for an Environment whose worlds or senses were changed
    // after it was built) tables of the evaluator's own.
    const bool own = sensing && e.sense_tables.size() != e.worlds.size();
    if (own) {
      for (const World& w : e.worlds) own_tables.emplace_back(w, int(e.agent.variables.size()));
    }
    const std::vector<SenseTables>& tables = own ? own_tables : e.sense_tables;
    for (std::size_t i = 0; i < e.worlds.size(); ++i) {
      const World& w = e.worlds[i];
      const WorldConfig& wc = e.world_configs[i];
      KernelWorld k{w.rows(),
                    w.cols(),
                    w.topology() == Topology::torus,
                    w.cells(),
                    w.energy_indices(),
                    wc.energy_per_cell,
                    wc.maintenance_per_home,
                    wc.energy_regrowth_delay,
                    w.variables(),
                    w.variable_slots()};
      if (sensing) {
        const SenseTables& t = tables[i];
        k.probe = t.probe.data();
        k.energy_scent = t.energy_scent.data();
        k.home_scent = t.home_scent.data();
        k.energy_cell = t.energy_cell.data();
        k.energy_distance = t.energy_distance.data();
        k.home_distance = t.home_distance.data();
        k.variable_distance = t.variable_distance.data();
        k.energy_count = int(t.energy_cell.size());
        k.energy_cell_distance = t.energy_cell_distance.data();
        k.scent_of = t.scent_of.data();
        k.drive_flags = t.drive_flags.data();
        k.full_scent = t.full_scent.empty() ? nullptr : t.full_scent.data();
        k.neighbour_bits = t.neighbour_bits.data();
        k.static_scent = t.static_scent.data();
      }
      worlds.push_back(k);
      cells = std::max(cells, w.energy_cells());
      variable_cells = std::max(variable_cells, w.variable_cells());
    }
    energy_cells = cells;
    full_from.resize(std::size_t(kMaxLanes) * std::size_t(cells));
    for (int v = 0, input = kInputs; v < int(e.agent.variables.size()); ++v) {
      const VariableConfig& c = e.agent.variables[std::size_t(v)];
      vars.push_back({c.initial, c.max, c.cost, c.refill, c.regrowth_delay, input});
      input += variable_inputs(c);
    }
    levels.resize(std::size_t(kMaxLanes) * kMaxVariables);
    var_full_from.resize(std::size_t(kMaxLanes) * std::size_t(variable_cells));
    first.world = 0;
    std::tie(first.start_row, first.start_col) = e.start(0);
  }

  KernelArgs args(const double* const* genomes, std::span<const Trial> trials, std::size_t count,
                  Life* lives, std::vector<Action>* trace) {
    const AgentConfig& a = env.agent;
    return KernelArgs{worlds.data(),
                      energy_cells,
                      a.initial_energy,
                      a.initial_maintenance,
                      a.max_energy,
                      a.max_maintenance,
                      a.energy_cost,
                      a.maintenance_cost,
                      a.max_age,
                      a.slip_probability,
                      shape.hidden,
                      shape.context,
                      shape.activation,
                      shape.genome_length(),
                      shape.w_in(),
                      shape.w_ctx(),
                      shape.b_hidden(),
                      shape.w_out(),
                      shape.b_out(),
                      shape.context_init(),
                      shape.layers(),
                      layer_size.data(),
                      layer_w.data(),
                      layer_b.data(),
                      genomes,
                      trials.data(),
                      trials.size(),
                      count,
                      lives,
                      trace,
                      weights.get(),
                      context.get(),
                      hidden.get(),
                      full_from.data(),
                      shape.inputs,
                      int(vars.size()),
                      vars.data(),
                      variable_cells,
                      levels.data(),
                      var_full_from.data(),
                      !shape.activations.empty(),
                      layer_activation.data(),
                      !a.senses.paper(),
                      a.senses,
                      kInputs + variable_inputs(a.variables)};
  }

  // Lives every genome in every trial: lives[g * trials.size() + t].
  template <bool kTrace>
  std::uint64_t live(const double* const* genomes, std::size_t genome_count,
                     std::span<const Trial> trials, Life* lives, std::vector<Action>* trace) {
    if (genome_count == 0 || trials.empty()) return 0;
    const KernelArgs a = args(genomes, trials, genome_count * trials.size(), lives, trace);
    switch (isa) {
      case InstructionSet::avx512:
        return avx512::live_all<kTrace>(a);
      case InstructionSet::avx2:
        return avx2::live_all<kTrace>(a);
      case InstructionSet::baseline:
        return baseline::live_all<kTrace>(a);
    }
    return 0;
  }

  const Environment& env;
  NetworkShape shape;
  InstructionSet isa;
  AlignedBuffer weights;
  AlignedBuffer context;
  AlignedBuffer hidden;
  std::vector<int> layer_size;
  std::vector<std::size_t> layer_w, layer_b;
  std::vector<Activation> layer_activation;
  std::vector<KernelWorld> worlds;
  std::vector<SenseTables> own_tables;  // see the constructor; mostly empty
  int energy_cells = 1;
  std::vector<int> full_from;
  std::vector<KernelVariable> vars;
  int variable_cells = 1;
  std::vector<double> levels;
  std::vector<int> var_full_from;
  Trial first;  // the first world from its fixed start, slip key 0
};

PopulationEvaluator::InstructionSet PopulationEvaluator::best_instruction_set() {
  static const InstructionSet best = detect();
  return best;
}

const char* to_string(PopulationEvaluator::InstructionSet s) {
  switch (s) {
    case PopulationEvaluator::InstructionSet::baseline:
      return "baseline (SSE2, 2 lanes)";
    case PopulationEvaluator::InstructionSet::avx2:
      return "AVX2 (4 lanes)";
    case PopulationEvaluator::InstructionSet::avx512:
      return "AVX-512 (8 lanes)";
  }
  return "?";
}

PopulationEvaluator::PopulationEvaluator(const Environment& env, Path path)
    : PopulationEvaluator(env, path, best_instruction_set()) {}

PopulationEvaluator::PopulationEvaluator(const Environment& env, Path path, InstructionSet set)
    : impl_(std::make_unique<Impl>(env, std::min(set, best_instruction_set()))), path_(path) {}

PopulationEvaluator::~PopulationEvaluator() = default;

std::uint64_t PopulationEvaluator::evaluate(Population& p, std::size_t begin, std::size_t end) {
  const std::vector<Trial> trials = draw_trials(impl_->env, 0, 0, TrialStream::training);
  return evaluate(p, begin, end, trials);
}

std::uint64_t PopulationEvaluator::evaluate(Population& p, std::size_t begin, std::size_t end,
                                            std::span<const Trial> trials) {
  const std::size_t T = trials.size();
  const bool mean = impl_->env.aggregate == Aggregate::mean;
  // The score: the sum of the ages ("mean") or the lowest age ("min").
  auto score = [&](const Life* lives) {
    int s = mean ? 0 : lives[0].age;
    for (std::size_t t = 0; t < T; ++t) s = mean ? s + lives[t].age : std::min(s, lives[t].age);
    return s;
  };
  std::uint64_t steps = 0;
  std::vector<Life> lives;
  if (path_ == Path::reference) {
    lives.resize(T);
    for (std::size_t i = begin; i < end; ++i) {
      for (std::size_t t = 0; t < T; ++t) {
        lives[t] = ala::live(impl_->env, p.genome(i), trials[t]);
        steps += std::uint64_t(lives[t].age);
      }
      p.fitness[i] = score(lives.data());
    }
    return steps;
  }
  std::vector<const double*> genomes;
  std::vector<std::size_t> which;
  for (std::size_t i = begin; i < end; ++i) {
    if (p.fitness[i] != kUnknownFitness) continue;
    genomes.push_back(p.genome(i).data());
    which.push_back(i);
  }
  lives.resize(genomes.size() * T);
  steps = impl_->live<false>(genomes.data(), genomes.size(), trials, lives.data(), nullptr);
  for (std::size_t k = 0; k < which.size(); ++k) p.fitness[which[k]] = score(&lives[k * T]);
  return steps;
}

void PopulationEvaluator::evaluate(std::span<const double* const> genomes, std::span<Life> lives) {
  evaluate(genomes, std::span<const Trial>(&impl_->first, 1), lives);
}

void PopulationEvaluator::evaluate(std::span<const double* const> genomes,
                                   std::span<const Trial> trials, std::span<Life> lives) {
  if (path_ == Path::reference) {
    const std::size_t L = impl_->shape.genome_length();
    for (std::size_t i = 0; i < genomes.size(); ++i)
      for (std::size_t t = 0; t < trials.size(); ++t)
        lives[i * trials.size() + t] = ala::live(impl_->env, {genomes[i], L}, trials[t]);
    return;
  }
  impl_->live<false>(genomes.data(), genomes.size(), trials, lives.data(), nullptr);
}

void PopulationEvaluator::evaluate_traced(std::span<const double* const> genomes,
                                          std::span<Life> lives,
                                          std::span<std::vector<Action>> actions) {
  evaluate_traced(genomes, std::span<const Trial>(&impl_->first, 1), lives, actions);
}

void PopulationEvaluator::evaluate_traced(std::span<const double* const> genomes,
                                          std::span<const Trial> trials, std::span<Life> lives,
                                          std::span<std::vector<Action>> actions) {
  for (auto& a : actions) a.clear();
  impl_->live<true>(genomes.data(), genomes.size(), trials, lives.data(), actions.data());
}

}  // namespace ala

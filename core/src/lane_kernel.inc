// The fast evaluator's step loop, for one instruction set. population_evaluator.cpp includes this
// file once per instruction set, each time inside a namespace of its own, with
//   ALA_LANES   the agents stepped together (doubles per vector register), and
//   ALA_TARGET  the target attribute of the functions (empty for the baseline).
// Only functions marked ALA_TARGET use the wider instructions, so nothing compiled here for a
// wide instruction set can leak into code that runs on a machine without it.
//
// Genome weights are interleaved gene by gene (gene g of lane l at weights[g * kLanes + l]), so
// the reference's scalar sum for one neuron becomes the same sum over vectors: each lane sees
// exactly the reference's operations in the reference's order, and rounds the same way. The
// world step (sensing, argmax, moving, paying, refilling) stays scalar per lane. When a lane's
// agent dies, the next genome is loaded into it, so the vectors stay full until the last few.

constexpr int kLanes = ALA_LANES;
using Vec = double __attribute__((vector_size(kLanes * sizeof(double))));
constexpr int kBlock = 5;  // neurons whose sums grow side by side, in registers

struct Lane {
  std::size_t genome = 0;
  bool busy = false;
  int row = 0, col = 0;
  int age = 0;
  double energy = 0, maintenance = 0;
};

// Lane loads and clears write through plain double pointers: a store into one element of a
// vector in memory would read and rewrite the whole vector.
ALA_TARGET inline void load_lane(const KernelArgs& a, Lane* lanes, int l, std::size_t genome) {
  const double* genes = a.genomes[genome];
  double* w = a.weights + l;
  for (std::size_t g = 0; g < a.length; ++g) w[g * kLanes] = genes[g];
  double* c = a.context_buffer + l;
  for (int k = 0; k < a.context; ++k) c[k * kLanes] = genes[a.context_init + k];
  int* full = a.full_from + l * a.energy_cells;
  for (int e = 0; e < a.energy_cells; ++e) full[e] = 0;
  lanes[l] = Lane{genome, true, a.start_row, a.start_col, 0, a.initial_energy,
                  a.initial_maintenance};
}

ALA_TARGET inline void clear_lane(const KernelArgs& a, Lane* lanes, int l) {
  double* w = a.weights + l;
  for (std::size_t g = 0; g < a.length; ++g) w[g * kLanes] = 0.0;
  double* c = a.context_buffer + l;
  for (int k = 0; k < a.context; ++k) c[k * kLanes] = 0.0;
  lanes[l].busy = false;
}

// Sums of N hidden neurons from i0: bias, inputs, context, in index order.
template <int N, class Dims, Activation F>
ALA_TARGET inline void think_block(Dims dims, const Vec* w_in, const Vec* w_ctx, const Vec* b_h,
                                   const Vec* x, const Vec* ctx, Vec* h, Vec& bad, int i0) {
  constexpr int I = kInputs;
  const int C = dims.context;
  Vec s[N];
#pragma GCC unroll 16
  for (int q = 0; q < N; ++q) s[q] = b_h[i0 + q];
#pragma GCC unroll 8
  for (int j = 0; j < I; ++j)
#pragma GCC unroll 16
    for (int q = 0; q < N; ++q) s[q] += w_in[(i0 + q) * I + j] * x[j];
  for (int k = 0; k < C; ++k)
#pragma GCC unroll 16
    for (int q = 0; q < N; ++q) s[q] += w_ctx[(i0 + q) * C + k] * ctx[k];
#pragma GCC unroll 16
  for (int q = 0; q < N; ++q) {
    if constexpr (F != Activation::linear) {
      for (int l = 0; l < kLanes; ++l) s[q][l] = activate<F>(s[q][l]);
      bad += s[q] - s[q];  // 0 where finite, NaN otherwise
    }
    h[i0 + q] = s[q];
  }
}

template <class Dims, Activation F, bool kTrace>
ALA_TARGET std::uint64_t live_lanes(const KernelArgs& a, Dims dims) {
  const int H = dims.hidden, C = dims.context;
  constexpr int I = kInputs, O = kOutputs;
  Vec* weights = reinterpret_cast<Vec*>(a.weights);
  Vec* ctx = reinterpret_cast<Vec*>(a.context_buffer);
  Vec* h = reinterpret_cast<Vec*>(a.hidden_buffer);
  const Vec* w_in = weights + a.w_in;
  const Vec* w_ctx = weights + a.w_ctx;
  const Vec* b_h = weights + a.b_hidden;
  const Vec* w_out = weights + a.w_out;
  const Vec* b_o = weights + a.b_out;
  int* full_from = a.full_from;  // [lane * cells + e]: first step number the cell is full again
  const int cells = a.energy_cells;
  Lane lanes[kLanes];

  std::size_t next = 0;
  int busy = 0;
  for (int l = 0; l < kLanes; ++l) {
    if (next < a.count) {
      load_lane(a, lanes, l, next++);
      ++busy;
    } else {
      clear_lane(a, lanes, l);
    }
  }

  std::uint64_t steps = 0;
  while (busy > 0) {
    // 1. Sense, every lane.
    // Zeroed, then filled lane by lane: GCC cannot see that the loop below writes every lane,
    // and a partial write into an uninitialised vector is a read of it (-Wmaybe-uninitialized).
    Vec x[I]{};
    bool on_full_energy[kLanes];
    Cell here[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const Lane& s = lanes[l];
      const int cell = s.row * a.cols + s.col;
      here[l] = a.cells[cell];
      const int e = a.energy_index[cell];
      on_full_energy[l] = e >= 0 && s.age + 1 >= full_from[l * cells + e];
      x[0][l] = here[l] == Cell::home ? 1.0 : 0.0;
      x[1][l] = here[l] == Cell::energy ? 1.0 : 0.0;
      x[2][l] = on_full_energy[l] ? 1.0 : 0.0;
      x[3][l] = s.energy;
      x[4][l] = s.maintenance;
    }

    // 2. Think.
    Vec bad{};
    int i0 = 0;
    for (; i0 + kBlock <= H; i0 += kBlock)
      think_block<kBlock, Dims, F>(dims, w_in, w_ctx, b_h, x, ctx, h, bad, i0);
    for (; i0 < H; ++i0) think_block<1, Dims, F>(dims, w_in, w_ctx, b_h, x, ctx, h, bad, i0);
    Vec o[O];
#pragma GCC unroll 8
    for (int k = 0; k < O; ++k) o[k] = b_o[k];
    for (int i = 0; i < H; ++i)
#pragma GCC unroll 8
      for (int k = 0; k < O; ++k) o[k] += w_out[k * H + i] * h[i];
#pragma GCC unroll 8
    for (int k = 0; k < O; ++k) {
      if constexpr (F != Activation::linear)
        for (int l = 0; l < kLanes; ++l) o[k][l] = activate<F>(o[k][l]);
      // With the identity, a non-finite hidden value makes every output sum non-finite, so
      // checking the outputs checks the hidden layer too.
      bad += o[k] - o[k];
    }
    for (int k = 0; k < C; ++k) ctx[k] = h[k];

    // 3-9, lane by lane.
    for (int l = 0; l < kLanes; ++l) {
      Lane& s = lanes[l];
      if (!s.busy) continue;
      DeathCause cause = DeathCause::brain;
      bool dead = bad[l] != 0.0;  // NaN compares unequal too
      if (!dead) {
        int best = 0;
        for (int k = 1; k < O; ++k)
          if (o[k][l] > o[best][l]) best = k;
        if constexpr (kTrace) a.trace[s.genome].push_back(Action(best));
        switch (Action(best)) {
          case Action::stay: break;
          case Action::north: s.row = s.row > 0 ? s.row - 1 : a.torus ? a.rows - 1 : 0; break;
          case Action::south:
            s.row = s.row + 1 < a.rows ? s.row + 1 : a.torus ? 0 : a.rows - 1;
            break;
          case Action::west: s.col = s.col > 0 ? s.col - 1 : a.torus ? a.cols - 1 : 0; break;
          case Action::east:
            s.col = s.col + 1 < a.cols ? s.col + 1 : a.torus ? 0 : a.cols - 1;
            break;
        }
        s.energy -= a.energy_cost;
        s.maintenance -= a.maintenance_cost;
        ++s.age;  // now this step's number
        if (best == int(Action::stay)) {
          if (here[l] == Cell::home) {
            const double m = s.maintenance + a.maintenance_per_home;
            s.maintenance = m < a.max_maintenance ? m : a.max_maintenance;
          }
          if (on_full_energy[l]) {
            const double e = s.energy + a.energy_per_cell;
            s.energy = e < a.max_energy ? e : a.max_energy;
            full_from[l * cells + a.energy_index[s.row * a.cols + s.col]] =
                s.age + a.regrowth_delay + 1;
          }
        }
        if (s.energy <= kEmptyLevel) {
          cause = DeathCause::energy;
          dead = true;
        } else if (s.maintenance <= kEmptyLevel) {
          cause = DeathCause::maintenance;
          dead = true;
        } else if (s.age == a.max_age) {
          cause = DeathCause::max_age;
          dead = true;
        }
      }
      if (!dead) continue;
      a.lives[s.genome] = Life{s.age, cause};
      steps += std::uint64_t(s.age);
      if (next < a.count) {
        load_lane(a, lanes, l, next++);
      } else {
        clear_lane(a, lanes, l);
        --busy;
      }
    }
  }
  return steps;
}

// Picks the instantiation for the network's sizes and activation.
template <bool kTrace>
ALA_TARGET std::uint64_t live_all(const KernelArgs& a) {
  const bool fixed = a.hidden == DefaultDims::hidden && a.context == DefaultDims::context;
  const RuntimeDims dyn{a.hidden, a.context};
  switch (a.activation) {
#define ALA_CASE(F)                                                            \
  case F:                                                                      \
    return fixed ? live_lanes<DefaultDims, F, kTrace>(a, DefaultDims{})        \
                 : live_lanes<RuntimeDims, F, kTrace>(a, dyn);
    ALA_CASE(Activation::linear)
    ALA_CASE(Activation::tanh)
    ALA_CASE(Activation::sigmoid)
    ALA_CASE(Activation::relu)
#undef ALA_CASE
  }
  return 0;
}

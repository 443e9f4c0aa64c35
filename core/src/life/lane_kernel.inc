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
// world step (sensing, argmax, slipping, moving, paying, refilling) stays scalar per lane, each
// lane in the world of its own trial. When a lane's agent dies, the next life (a genome and a
// trial) is loaded into it, so the vectors stay full until the last few.

constexpr int kLanes = ALA_LANES;
using Vec = double __attribute__((vector_size(kLanes * sizeof(double))));
constexpr int kBlock = 5;  // neurons whose sums grow side by side, in registers

struct Lane {
  std::size_t life = 0;
  std::size_t genome = SIZE_MAX;  // whose weights the lane holds
  const KernelWorld* w = nullptr;
  std::uint64_t slip_key = 0;
  bool busy = false;
  int row = 0, col = 0;
  int age = 0;
  double energy = 0, maintenance = 0;
  int last = -1;  // the previous step's action (the last_action sense), -1 before the first
};

// Which lanes a batched write touches: all ones in a lane's element for the lanes written.
using Mask = long long __attribute__((vector_size(kLanes * sizeof(double))));

// One stage of the transposition of kLanes rows of kLanes doubles: rows i and i + B (i / B even)
// become lo (the first B of each 2B elements from a, the next B from c's first) and hi.
template <int B, std::size_t... P>
ALA_TARGET inline void transpose_stage(Vec* r, std::index_sequence<P...>) {
  for (int i = 0; i < kLanes; ++i) {
    if ((i / B) % 2 != 0) continue;
    const Vec a = r[i], c = r[i + B];
    r[i] = __builtin_shufflevector(a, c, (P % (2 * B) < B ? P : P - B + kLanes)...);
    r[i + B] = __builtin_shufflevector(a, c, (P % (2 * B) < B ? P + B : P + kLanes)...);
  }
}

// r[i][j] = row[j][k + i], for i, j < kLanes. The transposition swaps, bit by bit, the bits of
// an element's row with those of its place in the row; the swaps commute, so the last one is done
// by the loads (halves of two rows, side by side) and the others by shuffles (two for four lanes,
// two of three for eight).
using Half = double __attribute__((vector_size(kLanes * sizeof(double) / 2)));
template <std::size_t... P>
ALA_TARGET inline Vec halves(const double* a, const double* b, std::index_sequence<P...>) {
  Half x, y;
  std::memcpy(&x, a, sizeof x);
  std::memcpy(&y, b, sizeof y);
  return __builtin_shufflevector(x, y, P...);
}
ALA_TARGET inline void load_transposed(const double* const* row, std::size_t k, Vec* r) {
  using Seq = std::make_index_sequence<kLanes>;
  if constexpr (kLanes == 2) {
    for (int l = 0; l < kLanes; ++l) std::memcpy(&r[l], row[l] + k, sizeof(Vec));
    transpose_stage<1>(r, Seq{});
  } else {
    constexpr int h = kLanes / 2;
    for (int i = 0; i < h; ++i) {
      r[i] = halves(row[i] + k, row[i + h] + k, Seq{});
      r[i + h] = halves(row[i] + k + h, row[i + h] + k + h, Seq{});
    }
    transpose_stage<1>(r, Seq{});
    if constexpr (kLanes > 4) transpose_stage<2>(r, Seq{});
  }
}

// Interleaves n genes from `from` of the lanes in `lanes` (src[l]: lane l's genome) into dst:
// dst[k][l] = src[l][from + k]. The other lanes keep their values. kLanes genes at a time, by a
// transposition in registers: a lane at a time, the genes would be n scalar stores a lane (a
// store into one element of a vector in memory would read and rewrite the whole vector).
ALA_TARGET inline void interleave(const double* const* src, unsigned lanes, std::size_t from,
                                  std::size_t n, Vec* dst) {
  if (lanes == 0) return;
  constexpr unsigned kAll = (1u << kLanes) - 1;
  const double* any = src[__builtin_ctz(lanes)];
  const double* row[kLanes];
  Mask m;
  for (int l = 0; l < kLanes; ++l) {
    const bool on = (lanes >> l) & 1u;
    row[l] = (on ? src[l] : any) + from;
    m[l] = on ? -1 : 0;
  }
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    Vec r[kLanes];
    load_transposed(row, k, r);
    if (lanes == kAll) {
      for (int j = 0; j < kLanes; ++j) dst[k + std::size_t(j)] = r[j];
    } else {
      for (int j = 0; j < kLanes; ++j) {
        Vec& d = dst[k + std::size_t(j)];
        d = m ? r[j] : d;
      }
    }
  }
  double* out = reinterpret_cast<double*>(dst);
  for (int l = 0; l < kLanes; ++l) {
    if (!((lanes >> l) & 1u)) continue;
    for (std::size_t g = k; g < n; ++g) out[g * kLanes + std::size_t(l)] = row[l][g];
  }
}

// Zeroes n vectors of dst in the given lanes.
ALA_TARGET inline void clear_lanes(unsigned lanes, std::size_t n, Vec* dst) {
  if (lanes == 0) return;
  Mask m;
  for (int l = 0; l < kLanes; ++l) m[l] = (lanes >> l) & 1u ? -1 : 0;
  const Vec zero{};
  for (std::size_t k = 0; k < n; ++k) dst[k] = m ? zero : dst[k];
}

// The lanes that took a new life (or went idle) during a step, and whose weights and context
// are written, all lanes together, before the next step (interleave above).
struct Pending {
  unsigned genome = 0;   // lanes that need their genome's weights
  unsigned context = 0;  // lanes that start a life: the context takes the genome's c0
  unsigned idle = 0;     // lanes that went idle: weights and context zeroed
  const double* genes[kLanes] = {};
};

// Life j is genome j / trial_count in trial j % trial_count; a lane that already holds the
// genome's weights (its previous life was the same genome's) keeps them. The weights and the
// context are written later, for every pending lane at once (flush).
ALA_TARGET inline void load_lane(const KernelArgs& a, Lane* lanes, int l, std::size_t life,
                                 Pending& p) {
  const std::size_t genome = life / a.trial_count;
  const Trial& trial = a.trials[life % a.trial_count];
  p.genes[l] = a.genomes[genome];
  if (lanes[l].genome != genome) p.genome |= 1u << l;
  p.context |= 1u << l;
  int* full = a.full_from + l * a.energy_cells;
  for (int e = 0; e < a.energy_cells; ++e) full[e] = 0;
  if (a.variables > 0) {
    double* level = a.levels + l * kMaxVariables;
    for (int v = 0; v < a.variables; ++v) level[v] = a.vars[v].initial;
    int* vfull = a.var_full_from + l * a.variable_cells;
    for (int cell = 0; cell < a.variable_cells; ++cell) vfull[cell] = 0;
  }
  lanes[l] = Lane{life, genome, a.worlds + trial.world, trial.slip_key, true, trial.start_row,
                  trial.start_col, 0, a.initial_energy, a.initial_maintenance};
}

// An idle lane senses a valid cell of the first world with zero weights; its values are unused.
ALA_TARGET inline void clear_lane(const KernelArgs& a, Lane* lanes, int l, Pending& p) {
  p.idle |= 1u << l;
  lanes[l] = Lane{};
  lanes[l].w = a.worlds;
}

// Writes the pending lanes' weights and contexts.
ALA_TARGET inline void flush(const KernelArgs& a, Pending& p) {
  Vec* weights = reinterpret_cast<Vec*>(a.weights);
  Vec* ctx = reinterpret_cast<Vec*>(a.context_buffer);
  interleave(p.genes, p.genome, 0, a.length, weights);
  interleave(p.genes, p.context, a.context_init, std::size_t(a.context), ctx);
  clear_lanes(p.idle, a.length, weights);
  clear_lanes(p.idle, std::size_t(a.context), ctx);
  p.genome = p.context = p.idle = 0;
}

// Gives lane l its next life, or returns false when none is left. With many genomes of several
// lives each, a lane lives all of one genome's lives in turn, loading its weights once; with few
// genomes (a test of one genome), lives are dealt in order so that every lane stays busy.
ALA_TARGET inline bool take_next(const KernelArgs& a, Lane* lanes, int l, std::size_t& next,
                                 bool by_genome, Pending& p) {
  if (by_genome && lanes[l].busy && (lanes[l].life + 1) % a.trial_count != 0) {
    load_lane(a, lanes, l, lanes[l].life + 1, p);
    return true;
  }
  if (next >= a.count) return false;
  load_lane(a, lanes, l, next, p);
  next += by_genome ? a.trial_count : 1;
  return true;
}

// One layer's activation, lane by lane. Without mixed activations F is every layer's, compiled
// in; with them (kMixed) f is this layer's, chosen at run time: the branch goes the same way at
// every step, and only networks with mixed activations take this instantiation.
template <Activation F, bool kMixed>
ALA_TARGET inline void activate_lanes(Vec& s, [[maybe_unused]] Activation f) {
  if constexpr (kMixed) {
    switch (f) {
      case Activation::linear: break;
      case Activation::tanh:
        for (int l = 0; l < kLanes; ++l) s[l] = activate<Activation::tanh>(s[l]);
        break;
      case Activation::sigmoid:
        for (int l = 0; l < kLanes; ++l) s[l] = activate<Activation::sigmoid>(s[l]);
        break;
      case Activation::relu:
        for (int l = 0; l < kLanes; ++l) s[l] = activate<Activation::relu>(s[l]);
        break;
    }
  } else if constexpr (F != Activation::linear) {
    for (int l = 0; l < kLanes; ++l) s[l] = activate<F>(s[l]);
  }
}

// Hidden values are checked after the activation where it is not the identity everywhere. With
// the identity in every layer a non-finite hidden value carries through every later sum to the
// outputs (a zero weight times infinity is NaN), which are always checked; with mixed
// activations every layer is checked, as a later tanh or sigmoid can make an infinity finite.
template <Activation F, bool kMixed>
constexpr bool kCheckHidden = kMixed || F != Activation::linear;

// Sums of N hidden neurons from i0: bias, inputs, context, in index order.
template <int N, class Dims, Activation F, bool kMixed>
ALA_TARGET inline void think_block(Dims dims, const Vec* w_in, const Vec* w_ctx, const Vec* b_h,
                                   const Vec* x, const Vec* ctx, Vec* h, Vec& bad, int i0,
                                   Activation f) {
  const int I = dims.inputs;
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
    if constexpr (kCheckHidden<F, kMixed>) {
      activate_lanes<F, kMixed>(s[q], f);
      bad += s[q] - s[q];  // 0 where finite, NaN otherwise
    }
    h[i0 + q] = s[q];
  }
}

// Sums of N neurons from i0 of a further hidden layer, which reads `from` values of the layer
// before: bias, then those values, in index order.
template <int N, Activation F, bool kMixed>
ALA_TARGET inline void feed_block(const Vec* w, const Vec* b, const Vec* in, int from, Vec* out,
                                  Vec& bad, int i0, Activation f) {
  Vec s[N];
#pragma GCC unroll 16
  for (int q = 0; q < N; ++q) s[q] = b[i0 + q];
  for (int j = 0; j < from; ++j)
#pragma GCC unroll 16
    for (int q = 0; q < N; ++q) s[q] += w[(i0 + q) * from + j] * in[j];
#pragma GCC unroll 16
  for (int q = 0; q < N; ++q) {
    if constexpr (kCheckHidden<F, kMixed>) {
      activate_lanes<F, kMixed>(s[q], f);
      bad += s[q] - s[q];
    }
    out[i0 + q] = s[q];
  }
}

// What sense_further leaves for expand_lanes, per lane.
struct SensedLanes {
  long long drive[kLanes];
  long long neighbours[kLanes];
  const double* full_scent[kLanes];
  const double* static_scent[kLanes];
  bool masked[kLanes];
};

// The further senses of lane l (senses.hpp), from input a.sense_input on, as the reference
// senses them. Most are only noted in `out`, for expand_lanes to write for all lanes at once;
// in a world with more energy cells than the per-set tables cover, the lane writes its
// neighbours and smell inputs itself. `drive`: the lane's driving level (driving_levels).
// Inlined into the step: as a call a lane, its arguments cost more than the neighbours' flags.
ALA_TARGET inline __attribute__((always_inline)) void sense_further(
    const KernelArgs& a, const Lane& s, const KernelWorld& w, const int* full_from, int cell,
    Vec* x, int l, int drive, SensedLanes& out) {
  static_assert(kMaxVariables <= 8);
  const int E = w.energy_count;
  out.masked[l] = w.full_scent != nullptr;
  if (a.senses.drive) out.drive[l] = w.drive_flags[cell * (2 + a.variables) + drive];
  if (out.masked[l]) {
    // The tables' row: the cell and which of its world's energy cells are full now (a bit each).
    unsigned full = 0;
    for (int e = 0; e < E; ++e) full |= unsigned(s.age + 1 >= full_from[e]) << e;
    const std::size_t row = (std::size_t(cell) << E) + full;
    if (a.senses.neighbours) out.neighbours[l] = w.neighbour_bits[row];
    if (a.senses.smell) {
      out.full_scent[l] = w.full_scent + row * 8;
      out.static_scent[l] = w.static_scent + std::size_t(cell) * 16;
    }
    return;
  }
  int j = a.sense_input;
  const int* p = w.probe + cell * 4;
  const int probes[5] = {cell, p[0], p[1], p[2], p[3]};
  if (a.senses.neighbours)
    for (int d = 1; d < 5; ++d) {
      const int c = probes[d];
      const int e = w.energy_index[c];
      x[j++][l] = w.cells[c] == Cell::home ? 1.0 : 0.0;
      x[j++][l] = e >= 0 ? 1.0 : 0.0;
      x[j++][l] = e >= 0 && s.age + 1 >= full_from[e] ? 1.0 : 0.0;
    }
  if (a.senses.smell) {
    // The scent of the nearest full energy cell, from the distances to every energy cell and
    // the scent of each distance (tables: no division in the step).
    for (int d = 0; d < 5; ++d) {
      const int* to = w.energy_cell_distance + probes[d] * E;
      int best = -1;
      for (int e = 0; e < E; ++e) {
        if (s.age + 1 < full_from[e]) continue;
        if (best < 0 || to[e] < best) best = to[e];
      }
      x[j++][l] = best < 0 ? 0.0 : w.scent_of[best];
    }
    for (int d = 0; d < 5; ++d) x[j++][l] = w.energy_scent[probes[d]];
    for (int d = 0; d < 5; ++d) x[j++][l] = w.home_scent[probes[d]];
  }
}

// The further senses of every lane from what sense_further noted: whole vectors, so that the
// network's loads of them come straight from these stores (a vector load of eight scalar stores
// waits for them to reach the cache). The neighbours' flags and the drive sense are bits, the
// smell inputs rows of the world's tables, transposed in registers.
ALA_TARGET inline void expand_lanes(const KernelArgs& a, const Lane* lanes,
                                    const SensedLanes& in, Vec* x) {
  int j = a.sense_input;
  const Vec one = Vec{} + 1.0, zero{};
  bool all_masked = true;
  for (int l = 0; l < kLanes; ++l) all_masked = all_masked && in.masked[l];
  if (all_masked) {
    if (a.senses.neighbours) {
      Mask bits;
      std::memcpy(&bits, in.neighbours, sizeof bits);
      for (int k = 0; k < kNeighbourInputs; ++k) x[j++] = ((bits >> k) & 1) != 0 ? one : zero;
    }
    if (a.senses.smell) {
      Vec t[8], u[16];
      for (int k = 0; k < 8; k += kLanes) load_transposed(in.full_scent, std::size_t(k), t + k);
      for (int k = 0; k < 16; k += kLanes)
        load_transposed(in.static_scent, std::size_t(k), u + k);
      for (int k = 0; k < 5; ++k) x[j++] = t[k];
      for (int k = 0; k < 10; ++k) x[j++] = u[k];
    }
  } else {
    // Some lane's world has more energy cells than the tables cover: those lanes wrote their
    // inputs themselves; the others are written here, lane by lane.
    for (int l = 0; l < kLanes; ++l) {
      if (!in.masked[l]) continue;
      int i = j;
      if (a.senses.neighbours)
        for (int k = 0; k < kNeighbourInputs; ++k)
          x[i++][l] = (in.neighbours[l] >> k) & 1 ? 1.0 : 0.0;
      if (a.senses.smell) {
        for (int k = 0; k < 5; ++k) x[i++][l] = in.full_scent[l][k];
        for (int k = 0; k < 10; ++k) x[i++][l] = in.static_scent[l][k];
      }
    }
    j += (a.senses.neighbours ? kNeighbourInputs : 0) + (a.senses.smell ? kSmellInputs : 0);
  }
  if (a.senses.drive) {
    Mask bits;
    std::memcpy(&bits, in.drive, sizeof bits);
    for (int d = 0; d < 5; ++d) x[j++] = ((bits >> d) & 1) != 0 ? one : zero;
  }
  if (a.senses.last_action) {
    Mask last;
    for (int l = 0; l < kLanes; ++l) last[l] = lanes[l].last;
    for (int k = 0; k < 5; ++k) x[j++] = last == k ? one : zero;
  }
}

// driving_level (senses.hpp) of every lane at once: in each lane the same divisions and
// comparisons in the same order, so the same level; a division a lane in scalar code costs
// more than the rest of the drive sense.
ALA_TARGET inline void driving_levels(const KernelArgs& a, const Lane* lanes, int* drive) {
  Vec energy, maintenance;
  for (int l = 0; l < kLanes; ++l) {
    energy[l] = lanes[l].energy;
    maintenance[l] = lanes[l].maintenance;
  }
  Vec low = energy / (Vec{} + a.max_energy);
  Mask which{};
  const Vec m = maintenance / (Vec{} + a.max_maintenance);
  Mask lower = m < low;
  which = lower ? Mask{} + 1 : which;
  low = lower ? m : low;
  for (int v = 0; v < a.variables; ++v) {
    Vec level;
    for (int l = 0; l < kLanes; ++l) level[l] = a.levels[l * kMaxVariables + v];
    const Vec share = level / (Vec{} + a.vars[v].max);
    lower = share < low;
    which = lower ? Mask{} + (2 + v) : which;
    low = lower ? share : low;
  }
  for (int l = 0; l < kLanes; ++l) drive[l] = int(which[l]);
}

// The first further variable that ran out, or -1.
ALA_TARGET inline int ran_out(const double* level, int variables) {
  for (int k = 0; k < variables; ++k)
    if (level[k] <= kEmptyLevel) return k;
  return -1;
}

template <class Dims, Activation F, bool kMixed, bool kTrace>
ALA_TARGET std::uint64_t live_lanes(const KernelArgs& a, Dims dims) {
  const int H = dims.hidden, C = dims.context;
  constexpr int O = kOutputs;
  // Inputs: the paper's five, and with further variables up to the most there can be.
  constexpr int XN = Dims::body ? kMaxInputs : kInputs;
  Vec* weights = reinterpret_cast<Vec*>(a.weights);
  Vec* ctx = reinterpret_cast<Vec*>(a.context_buffer);
  Vec* h = reinterpret_cast<Vec*>(a.hidden_buffer);
  const Vec* w_in = weights + a.w_in;
  const Vec* w_ctx = weights + a.w_ctx;
  const Vec* b_h = weights + a.b_hidden;
  const Vec* w_out = weights + a.w_out;
  const Vec* b_o = weights + a.b_out;
  int* full_from = a.full_from;  // [lane * cells + e]: first step number the cell is full again
  const int cells = a.energy_cells;  // the most energy cells of any world
  const int var_cells = a.variable_cells;
  Lane lanes[kLanes];

  const bool by_genome =
      a.trial_count > 1 && a.count / a.trial_count >= std::size_t(kLanes);
  std::size_t next = 0;
  int busy = 0;
  Pending pending;
  for (int l = 0; l < kLanes; ++l) {
    if (take_next(a, lanes, l, next, by_genome, pending)) {
      ++busy;
    } else {
      clear_lane(a, lanes, l, pending);
    }
  }
  flush(a, pending);

  std::uint64_t steps = 0;
  while (busy > 0) {
    // 1. Sense, every lane.
    // Zeroed, then filled lane by lane: GCC cannot see that the loop below writes every lane,
    // and a partial write into an uninitialised vector is a read of it (-Wmaybe-uninitialized).
    // Only the inputs the network has are cleared (with senses, a few dozen of kMaxInputs).
    Vec x[XN];
    for (int k = 0; k < (Dims::body ? int(dims.inputs) : XN); ++k) x[k] = Vec{};
    bool on_full_energy[kLanes];
    Cell here[kLanes];
    int here_slot[kLanes];  // with further variables: the cell's slot, or -1; and full or not
    bool on_full_var[kLanes];
    int drive[kLanes];
    SensedLanes sensed;
    if (Dims::body && a.senses.drive) driving_levels(a, lanes, drive);
    for (int l = 0; l < kLanes; ++l) {
      const Lane& s = lanes[l];
      const KernelWorld& w = *s.w;
      const int cell = s.row * w.cols + s.col;
      here[l] = w.cells[cell];
      const int e = w.energy_index[cell];
      on_full_energy[l] = e >= 0 && s.age + 1 >= full_from[l * cells + e];
      x[0][l] = here[l] == Cell::home ? 1.0 : 0.0;
      x[1][l] = here[l] == Cell::energy ? 1.0 : 0.0;
      x[2][l] = on_full_energy[l] ? 1.0 : 0.0;
      x[3][l] = s.energy;
      x[4][l] = s.maintenance;
      if constexpr (Dims::body) {
        // As the reference: per variable, on its cell, its cell full (if it regrows), its level.
        const int v = w.variable[cell];
        here_slot[l] = w.variable_slot[cell];
        on_full_var[l] = v >= 0 && s.age + 1 >= a.var_full_from[l * var_cells + here_slot[l]];
        const double* level = a.levels + l * kMaxVariables;
        for (int k = 0; k < dims.variables; ++k) {
          const KernelVariable& kv = a.vars[k];
          int j = kv.input;
          x[j][l] = v == k ? 1.0 : 0.0;
          if (kv.regrowth_delay > 0) x[++j][l] = v == k && on_full_var[l] ? 1.0 : 0.0;
          x[j + 1][l] = level[k];
        }
        if (a.sensing)
          sense_further(a, s, w, full_from + l * cells, cell, x, l, drive[l], sensed);
      }
    }
    if (Dims::body && a.sensing) expand_lanes(a, lanes, sensed, x);

    // 2. Think.
    Vec bad{};
    int i0 = 0;
    const Activation f0 = kMixed ? a.layer_activation[0] : F;
    for (; i0 + kBlock <= H; i0 += kBlock)
      think_block<kBlock, Dims, F, kMixed>(dims, w_in, w_ctx, b_h, x, ctx, h, bad, i0, f0);
    for (; i0 < H; ++i0)
      think_block<1, Dims, F, kMixed>(dims, w_in, w_ctx, b_h, x, ctx, h, bad, i0, f0);
    // Further hidden layers (none in the default network, where this is compiled out), each
    // stored after the one before in the hidden buffer.
    const Vec* last = h;
    int HL = H;
    if (dims.layers > 1) {
      Vec* in = h;
      int from = H;
      for (int k = 1; k < dims.layers; ++k) {
        Vec* out = in + from;
        const int size = a.layer_size[k];
        const Vec* w = weights + a.layer_w[k];
        const Vec* b = weights + a.layer_b[k];
        const Activation fk = kMixed ? a.layer_activation[k] : F;
        int n0 = 0;
        for (; n0 + kBlock <= size; n0 += kBlock)
          feed_block<kBlock, F, kMixed>(w, b, in, from, out, bad, n0, fk);
        for (; n0 < size; ++n0) feed_block<1, F, kMixed>(w, b, in, from, out, bad, n0, fk);
        in = out;
        from = size;
      }
      last = in;
      HL = from;
    }
    Vec o[O];
#pragma GCC unroll 8
    for (int k = 0; k < O; ++k) o[k] = b_o[k];
    for (int i = 0; i < HL; ++i)
#pragma GCC unroll 8
      for (int k = 0; k < O; ++k) o[k] += w_out[k * HL + i] * last[i];
    const Activation f_out = kMixed ? a.layer_activation[dims.layers] : F;
#pragma GCC unroll 8
    for (int k = 0; k < O; ++k) {
      activate_lanes<F, kMixed>(o[k], f_out);
      bad += o[k] - o[k];  // see kCheckHidden
    }
    for (int k = 0; k < C; ++k) ctx[k] = h[k];

    // 3. The action, every lane at once: the index of the largest output, ties to the lowest
    // (a NaN output never wins a comparison, as in the reference; such a lane dies anyway). As
    // branches a lane, random genomes' actions are mispredicted most steps.
    long long chosen[kLanes];
    {
      Vec top = o[0];
      Mask choice{};
#pragma GCC unroll 8
      for (int k = 1; k < O; ++k) {
        const Mask gt = o[k] > top;
        top = gt ? o[k] : top;
        choice = gt ? Mask{} + k : choice;
      }
      std::memcpy(chosen, &choice, sizeof chosen);
    }

    // 4-9, lane by lane.
    for (int l = 0; l < kLanes; ++l) {
      Lane& s = lanes[l];
      if (!s.busy) continue;
      const KernelWorld& w = *s.w;
      DeathCause cause = DeathCause::brain;
      int variable = -1;
      bool dead = bad[l] != 0.0;  // NaN compares unequal too
      if (!dead) {
        int best = int(chosen[l]);
        if (a.slip_probability > 0.0) {
          const int forced = slip_action(s.slip_key, s.age + 1, a.slip_probability);
          if (forced >= 0) best = forced;
        }
        if constexpr (kTrace) a.trace[s.life].push_back(Action(best));
        if constexpr (Dims::body) s.last = best;
        switch (Action(best)) {
          case Action::stay: break;
          case Action::north: s.row = s.row > 0 ? s.row - 1 : w.torus ? w.rows - 1 : 0; break;
          case Action::south:
            s.row = s.row + 1 < w.rows ? s.row + 1 : w.torus ? 0 : w.rows - 1;
            break;
          case Action::west: s.col = s.col > 0 ? s.col - 1 : w.torus ? w.cols - 1 : 0; break;
          case Action::east:
            s.col = s.col + 1 < w.cols ? s.col + 1 : w.torus ? 0 : w.cols - 1;
            break;
        }
        s.energy -= a.energy_cost;
        s.maintenance -= a.maintenance_cost;
        double* level = a.levels + l * kMaxVariables;
        if constexpr (Dims::body)
          for (int k = 0; k < dims.variables; ++k) level[k] -= a.vars[k].cost;
        ++s.age;  // now this step's number
        if (best == int(Action::stay)) {
          if (here[l] == Cell::home) {
            const double m = s.maintenance + w.maintenance_per_home;
            s.maintenance = m < a.max_maintenance ? m : a.max_maintenance;
          }
          if (on_full_energy[l]) {
            const double e = s.energy + w.energy_per_cell;
            s.energy = e < a.max_energy ? e : a.max_energy;
            full_from[l * cells + w.energy_index[s.row * w.cols + s.col]] =
                s.age + w.regrowth_delay + 1;
          }
          if constexpr (Dims::body) {
            if (on_full_var[l]) {
              const int v = w.variable[s.row * w.cols + s.col];
              const KernelVariable& kv = a.vars[v];
              const double m = level[v] + kv.refill;
              level[v] = m < kv.max ? m : kv.max;
              a.var_full_from[l * var_cells + here_slot[l]] = s.age + kv.regrowth_delay + 1;
            }
          }
        }
        if (s.energy <= kEmptyLevel) {
          cause = DeathCause::energy;
          dead = true;
        } else if (s.maintenance <= kEmptyLevel) {
          cause = DeathCause::maintenance;
          dead = true;
        } else if (Dims::body && (variable = ran_out(level, dims.variables)) >= 0) {
          cause = DeathCause::variable;
          dead = true;
        } else if (s.age == a.max_age) {
          cause = DeathCause::max_age;
          dead = true;
        }
      }
      if (!dead) continue;
      a.lives[s.life] = Life{s.age, cause, variable};
      steps += std::uint64_t(s.age);
      if (!take_next(a, lanes, l, next, by_genome, pending)) {
        clear_lane(a, lanes, l, pending);
        --busy;
      }
    }
    // Once every lane is idle nothing reads them again.
    if (busy > 0) flush(a, pending);
  }
  return steps;
}

// Picks the instantiation for the network's sizes and activations. Mixed activations take the
// sizes known at run time only, so that they add no instantiation per activation.
template <bool kTrace>
ALA_TARGET std::uint64_t live_all(const KernelArgs& a) {
  const bool fixed = a.hidden == DefaultDims::hidden && a.context == DefaultDims::context &&
                     a.layers == DefaultDims::layers;
  const RuntimeDims dyn{a.hidden, a.context, a.layers};
  const BodyDims body{a.hidden, a.context, a.layers, a.inputs, a.variables};
  // Further variables or senses take the instantiation with more inputs.
  const bool more = a.variables > 0 || a.sensing;
  if (a.mixed)
    return more ? live_lanes<BodyDims, Activation::linear, true, kTrace>(a, body)
                           : live_lanes<RuntimeDims, Activation::linear, true, kTrace>(a, dyn);
  switch (a.activation) {
#define ALA_CASE(F)                                                                   \
  case F:                                                                             \
    return more && fixed   ? live_lanes<DefaultBodyDims, F, false, kTrace>(            \
                                 a, DefaultBodyDims{a.inputs, a.variables})               \
           : more          ? live_lanes<BodyDims, F, false, kTrace>(a, body)          \
           : fixed         ? live_lanes<DefaultDims, F, false, kTrace>(a, DefaultDims{}) \
                           : live_lanes<RuntimeDims, F, false, kTrace>(a, dyn);
    ALA_CASE(Activation::linear)
    ALA_CASE(Activation::tanh)
    ALA_CASE(Activation::sigmoid)
    ALA_CASE(Activation::relu)
#undef ALA_CASE
  }
  return 0;
}

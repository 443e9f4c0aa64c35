// NetworkShape fixes the sizes of an Elman network (SPEC section 3) and where each of its weight
// blocks sits in a genome (SPEC section 4). A genome is a flat vector of doubles, matrices
// row-major with one row per receiving neuron:
//   W_in (H x I) | W_ctx (H x C) | b_h (H) | W_out (O x H) | b_out (O) | c0 (C)
// NetworkConfig is the network section of a job's configuration (config.hpp holds the whole).
// Plain value types. This header depends on no other of the core: config.hpp builds on it.
#pragma once

#include <cstddef>

namespace ala {

enum class Activation { linear, tanh, sigmoid, relu };

struct NetworkConfig {
  int hidden = 20;
  int context = 15;
  Activation activation = Activation::linear;
};

inline constexpr int kInputs = 5;   // home, energy cell, full energy cell, energy, maintenance
inline constexpr int kOutputs = 5;  // stay, north, east, south, west

struct NetworkShape {
  int inputs = kInputs;
  int hidden = 20;
  int context = 15;
  int outputs = kOutputs;
  Activation activation = Activation::linear;

  static NetworkShape from(const NetworkConfig& n) {
    return NetworkShape{kInputs, n.hidden, n.context, kOutputs, n.activation};
  }

  std::size_t w_in() const { return 0; }
  std::size_t w_ctx() const { return w_in() + std::size_t(hidden) * inputs; }
  std::size_t b_hidden() const { return w_ctx() + std::size_t(hidden) * context; }
  std::size_t w_out() const { return b_hidden() + std::size_t(hidden); }
  std::size_t b_out() const { return w_out() + std::size_t(outputs) * hidden; }
  std::size_t context_init() const { return b_out() + std::size_t(outputs); }
  // L: the number of genes.
  std::size_t genome_length() const { return context_init() + std::size_t(context); }

  bool operator==(const NetworkShape&) const = default;
};

// Genome length for a configured network (540 for the defaults).
std::size_t genome_length(const NetworkConfig& n);

}  // namespace ala

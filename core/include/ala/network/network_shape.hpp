// NetworkShape fixes the sizes of an Elman network (SPEC section 3) and where each of its weight
// blocks sits in a genome (SPEC section 4). A genome is a flat vector of doubles, matrices
// row-major with one row per receiving neuron. With one hidden layer (the paper's network):
//   W_in (H1 x I) | W_ctx (H1 x C) | b_h (H1) | W_out (O x H1) | b_out (O) | c0 (C)
// With further hidden layers 2..n (each fed forward by the layer before it), their blocks sit
// after b_h, layer by layer, and the output layer reads the last hidden layer:
//   W_in | W_ctx | b_h | W_2 (H2 x H1) | b_2 (H2) | ... | W_n | b_n | W_out (O x Hn) | b_out | c0
// so that one layer reduces exactly to the paper's order. The context nodes are always the
// first C neurons of the first hidden layer.
// Each hidden layer and the output layer has an activation: `activation` for every layer, unless
// `activations` lists them one by one (hidden layers first to last, then the output layer).
// `activations` is left empty when every layer has the same function, so that one network has one
// form (and the fast evaluator compiles the one function in).
// NetworkConfig is the network section of a job's configuration (config.hpp holds the whole).
// Plain value types. This header depends on no other of the core but names.hpp: config.hpp
// builds on it.
#pragma once

#include <cstddef>
#include <vector>

#include "ala/input/names.hpp"

namespace ala {

enum class Activation { linear, tanh, sigmoid, relu };
inline constexpr NameTable<Activation, 4> kActivationNames = {{"linear", Activation::linear},
                                                              {"tanh", Activation::tanh},
                                                              {"sigmoid", Activation::sigmoid},
                                                              {"relu", Activation::relu}};
inline const char* to_string(Activation a) { return name_of(a, kActivationNames); }

// network.hidden is an integer (one hidden layer, the paper's) or a list of layer sizes: the
// first is `hidden`, the rest go to `further` (fed forward, one after the other).
struct NetworkConfig {
  int hidden = 20;
  int context = 15;
  Activation activation = Activation::linear;
  std::vector<int> further;  // hidden layers after the first; empty for the paper's network
  std::vector<Activation> activations;  // per layer (hidden..., output); empty: `activation`
  // Not a field of the JSON: the paper's five inputs plus those of the agent's further variables
  // (variable_config.hpp), which parse_job_config() sets from agent.variables.
  int inputs = 5;
};

inline constexpr int kInputs = 5;   // home, energy cell, full energy cell, energy, maintenance
inline constexpr int kOutputs = 5;  // stay, north, east, south, west
// The most inputs: the paper's five, three for each of at most 8 further variables, and the
// 37 of every further sense (senses.hpp).
inline constexpr int kMaxInputs = kInputs + 3 * 8 + 37;

struct NetworkShape {
  int inputs = kInputs;
  int hidden = 20;  // the first hidden layer (the one with the context nodes)
  int context = 15;
  int outputs = kOutputs;
  Activation activation = Activation::linear;
  std::vector<int> further;  // sizes of hidden layers 2..n; empty for the paper's network
  std::vector<Activation> activations;  // per layer (hidden..., output); empty: `activation`

  static NetworkShape from(const NetworkConfig& n) {
    return NetworkShape{n.inputs,     n.hidden,  n.context,    kOutputs,
                        n.activation, n.further, n.activations};
  }

  // The activation of hidden layer k (0-based), or of the output layer for k == layers().
  Activation activation_of(int k) const {
    return activations.empty() ? activation : activations[std::size_t(k)];
  }

  // Hidden layers, and the size of hidden layer k (0-based: layer 0 is the first).
  int layers() const { return 1 + int(further.size()); }
  int layer_size(int k) const { return k == 0 ? hidden : further[std::size_t(k - 1)]; }
  int last_hidden() const { return further.empty() ? hidden : further.back(); }
  // Every hidden neuron of every layer.
  int hidden_total() const {
    int t = hidden;
    for (int s : further) t += s;
    return t;
  }

  std::size_t w_in() const { return 0; }
  std::size_t w_ctx() const { return w_in() + std::size_t(hidden) * inputs; }
  std::size_t b_hidden() const { return w_ctx() + std::size_t(hidden) * context; }
  // W_k and b_k of hidden layer k >= 1 (0-based), which reads layer k - 1.
  std::size_t w_layer(int k) const {
    std::size_t at = b_hidden() + std::size_t(hidden);
    for (int i = 1; i < k; ++i)
      at += std::size_t(layer_size(i)) * std::size_t(layer_size(i - 1) + 1);
    return at;
  }
  std::size_t b_layer(int k) const {
    return w_layer(k) + std::size_t(layer_size(k)) * std::size_t(layer_size(k - 1));
  }
  std::size_t w_out() const { return w_layer(layers()); }
  std::size_t b_out() const { return w_out() + std::size_t(outputs) * last_hidden(); }
  std::size_t context_init() const { return b_out() + std::size_t(outputs); }
  // L: the number of genes.
  std::size_t genome_length() const { return context_init() + std::size_t(context); }

  bool operator==(const NetworkShape&) const = default;
};

// Genome length for a configured network (540 for the defaults).
std::size_t genome_length(const NetworkConfig& n);

}  // namespace ala

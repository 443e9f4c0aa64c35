// The four activation functions, shared by both evaluators so that they round alike.
#pragma once

#include <cmath>

#include "ala/network/network_shape.hpp"

namespace ala {

template <Activation F>
inline double activate(double v) {
  if constexpr (F == Activation::linear) return v;
  if constexpr (F == Activation::tanh) return std::tanh(v);
  if constexpr (F == Activation::sigmoid) return 1.0 / (1.0 + std::exp(-v));
  if constexpr (F == Activation::relu) return v > 0.0 ? v : 0.0;
}

inline double activate(Activation f, double v) {
  switch (f) {
    case Activation::linear:
      return activate<Activation::linear>(v);
    case Activation::tanh:
      return activate<Activation::tanh>(v);
    case Activation::sigmoid:
      return activate<Activation::sigmoid>(v);
    case Activation::relu:
      return activate<Activation::relu>(v);
  }
  return v;
}

}  // namespace ala

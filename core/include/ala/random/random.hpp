// Random is the optimisers' only source of randomness: xoshiro256** (Blackman and Vigna), seeded by
// expanding a 64-bit seed with splitmix64. Its whole state is four words, so a run's checkpoint
// carries it exactly. Not thread-safe: one generator per run.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace ala {

class Random {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Random(std::uint64_t seed) {
    for (auto& word : state_) word = splitmix64(seed);
  }
  static Random from_state(const State& s) {
    Random r(0);
    r.state_ = s;
    return r;
  }
  const State& state() const { return state_; }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform01() { return double(next() >> 11) * 0x1.0p-53; }
  // Uniform in [-1, 1): a fresh gene.
  double gene() { return 2.0 * uniform01() - 1.0; }
  // Uniform integer in [0, n), by multiply-shift of 32 random bits (bias below n / 2^32).
  // REQUIRES: n > 0.
  std::uint32_t below(std::uint32_t n) {
    return std::uint32_t(((next() >> 32) * std::uint64_t(n)) >> 32);
  }
  bool chance(double p) { return uniform01() < p; }
  // Standard normal, by Box-Muller from two uniforms (the second value is not kept, so the
  // state stays the four words above).
  double normal() {
    const double r = std::sqrt(-2.0 * std::log1p(-uniform01()));  // 1 - u is in (0, 1]
    return r * std::cos(6.283185307179586 * uniform01());
  }

  // A well-mixed 64-bit function of two words, for deriving independent seeds (world layouts,
  // the draws of one life) without touching any generator's sequence.
  static std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
    std::uint64_t x = a;
    x = splitmix64(x) ^ b;
    return splitmix64(x);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  State state_;
};

}  // namespace ala

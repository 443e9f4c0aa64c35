// StateWriter and StateReader carry an optimiser's state (beyond its population and random
// generator) into and out of a run's checkpoint, as plain bytes in the machine's byte order.
// A reader refuses to read past its end with an InputError on the field "checkpoint", so a
// truncated or foreign state never yields a half-restored optimiser.
// Not thread-safe; one per checkpoint.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "ala/input/input_error.hpp"

namespace ala {

class StateWriter {
 public:
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void f64(double v) { bytes(&v, sizeof v); }
  void doubles(std::span<const double> v) { bytes(v.data(), v.size_bytes()); }
  void ints(std::span<const int> v) { bytes(v.data(), v.size_bytes()); }
  std::vector<std::uint8_t> out;

 private:
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
};

class StateReader {
 public:
  explicit StateReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint64_t u64() {
    std::uint64_t v;
    bytes(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    bytes(&v, sizeof v);
    return v;
  }
  void doubles(std::span<double> v) { bytes(v.data(), v.size_bytes()); }
  void ints(std::span<int> v) { bytes(v.data(), v.size_bytes()); }
  // Refuses a count that is not the one this configuration expects.
  void expect(std::uint64_t got, std::uint64_t want) const {
    if (got != want) throw InputError("checkpoint", "was made by another optimiser setting");
  }
  void finish() const {
    if (pos_ != in_.size()) throw InputError("checkpoint", "has trailing optimiser state");
  }

 private:
  void bytes(void* p, std::size_t n) {
    if (n > in_.size() - pos_) throw InputError("checkpoint", "has a truncated optimiser state");
    if (n) std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

}  // namespace ala

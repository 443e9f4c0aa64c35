// MutationGapTable draws the gaps between mutated genes, as MutationGaps (breeding.hpp) does and
// with the same law, but by looking the draw up in a table rather than taking a logarithm: each
// of L genes mutates independently with probability p, so the number of genes skipped before the
// next mutation is geometric, P(gap <= k) = 1 - (1 - p)^(k + 1), and a gap of L or more means
// no further mutation in the genome. For u uniform in [0, 1) the gap is the first k with
// u < P(gap <= k) (inverse transform). A guide table (Chen and Asau 1974) maps floor(u * M) to
// the first k that can answer, so a draw costs one uniform and a step or two along the table.
// Used by ga_plus; the paper's GA keeps MutationGaps, whose draws its pinned results depend on.
// Thread-safe: skip() is const.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ala/random/random.hpp"

namespace ala {

class MutationGapTable {
 public:
  // REQUIRES: 0 <= p <= 1, length >= 1.
  MutationGapTable(double p, std::size_t length);

  // Genes skipped before the next mutation: 0 .. length-1, or `length` for none.
  std::size_t skip(Random& rng) const {
    if (never_) return length_;
    if (always_) return 0;
    const double u = rng.uniform01();
    // u * M may round up to M itself when M is not a power of two.
    const std::size_t j = std::min(std::size_t(u * double(guide_.size())), guide_.size() - 1);
    std::size_t k = guide_[j];
    while (k < length_ && cdf_[k] <= u) ++k;
    return k;
  }

 private:
  std::size_t length_;
  bool never_;
  bool always_;
  std::vector<double> cdf_;           // cdf_[k] = P(gap <= k), k < length
  std::vector<std::uint32_t> guide_;  // guide_[j]: the first k with cdf_[k] > j / M, or length
};

}  // namespace ala

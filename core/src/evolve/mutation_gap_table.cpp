#include "ala/evolve/mutation_gap_table.hpp"

#include <cmath>

namespace ala {

MutationGapTable::MutationGapTable(double p, std::size_t length)
    : length_(length), never_(p <= 0.0), always_(p >= 1.0) {
  if (never_ || always_) return;
  // 1 - (1 - p)^(k + 1), without the cancellation of 1 - pow near 0.
  const double log_keep = std::log1p(-p);
  cdf_.resize(length);
  for (std::size_t k = 0; k < length; ++k) cdf_[k] = -std::expm1(double(k + 1) * log_keep);
  // Twice as many guide entries as gaps: about one step along cdf_ a draw.
  guide_.resize(2 * length);
  const double m = double(guide_.size());
  std::size_t k = 0;
  for (std::size_t j = 0; j < guide_.size(); ++j) {
    while (k < length && cdf_[k] <= double(j) / m) ++k;
    guide_[j] = std::uint32_t(k);
  }
}

}  // namespace ala

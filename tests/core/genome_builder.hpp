// GenomeBuilder writes hand-made genomes gene by gene, by the names of SPEC section 4, starting
// from all zeros. Used by the tests whose lives are computed by hand.
#pragma once

#include <vector>

#include "ala/config/config.hpp"
#include "ala/network/network_shape.hpp"

namespace ala::testing {

class GenomeBuilder {
 public:
  explicit GenomeBuilder(const NetworkConfig& n = {})
      : shape_(NetworkShape::from(n)), genes_(shape_.genome_length(), 0.0) {}

  GenomeBuilder& w_in(int hidden, int input, double v) {
    genes_[shape_.w_in() + hidden * shape_.inputs + input] = v;
    return *this;
  }
  GenomeBuilder& w_ctx(int hidden, int context, double v) {
    genes_[shape_.w_ctx() + hidden * shape_.context + context] = v;
    return *this;
  }
  GenomeBuilder& b_hidden(int hidden, double v) {
    genes_[shape_.b_hidden() + hidden] = v;
    return *this;
  }
  GenomeBuilder& w_out(int output, int hidden, double v) {
    genes_[shape_.w_out() + output * shape_.hidden + hidden] = v;
    return *this;
  }
  GenomeBuilder& b_out(int output, double v) {
    genes_[shape_.b_out() + output] = v;
    return *this;
  }
  GenomeBuilder& c0(int context, double v) {
    genes_[shape_.context_init() + context] = v;
    return *this;
  }
  const std::vector<double>& genes() const { return genes_; }

 private:
  NetworkShape shape_;
  std::vector<double> genes_;
};

}  // namespace ala::testing

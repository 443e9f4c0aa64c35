#include "ala/network/network_shape.hpp"

namespace ala {

std::size_t genome_length(const NetworkConfig& n) { return NetworkShape::from(n).genome_length(); }

}  // namespace ala

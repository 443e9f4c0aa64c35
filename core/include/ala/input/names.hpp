// A NameTable lists the names of an enum's values, as the job configuration and the genome file
// spell them: {{"torus", Topology::torus}, {"bounded", Topology::bounded}}. Each enum's table
// sits beside the enum, so that its parser and its to_string() read the same one.
// Plain constant data; thread-safe.
#pragma once

#include <cstddef>
#include <utility>

namespace ala {

template <class E, std::size_t N>
using NameTable = std::pair<const char*, E>[N];

// The name of `value` in `names`, or "?" for a value the table does not hold.
template <class E, std::size_t N>
constexpr const char* name_of(E value, const NameTable<E, N>& names) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return "?";
}

}  // namespace ala

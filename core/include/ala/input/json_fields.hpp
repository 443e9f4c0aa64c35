// The words in which every parser of outside input (the job configuration and its sections, a
// genome file, a study) refuses a JSON value, so that each refusal reads the same: the value as
// a message shows it, and the choice of one name among an enum's NameTable. Every refusal is an
// InputError naming the field. Pure functions; thread-safe.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/input/names.hpp"

namespace ala::input {

// A value as a message quotes it: its JSON text, cut to 57 characters and "..." past 60.
std::string shown(const nlohmann::json& v);
std::string shown(const nlohmann::ordered_json& v);

[[noreturn]] void fail(const std::string& field, const std::string& what);

// The names of a table, quoted and separated by commas: "\"torus\", \"bounded\"".
template <class E, std::size_t N>
std::string quoted_names(const NameTable<E, N>& names) {
  std::string s;
  for (const auto& [name, value] : names)
    s += std::string(s.empty() ? "" : ", ") + "\"" + name + "\"";
  return s;
}

// The value whose name `v` is. Throws InputError(field, "must be one of <names> (got <v>)").
template <class E, std::size_t N>
E choice(const nlohmann::json& v, const std::string& field, const NameTable<E, N>& names) {
  if (v.is_string())
    for (const auto& [name, value] : names)
      if (v.get<std::string>() == name) return value;
  fail(field, "must be one of " + quoted_names(names) + " (got " + shown(v) + ")");
}

}  // namespace ala::input

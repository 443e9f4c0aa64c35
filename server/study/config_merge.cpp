#include "study/config_merge.hpp"

#include "ala/input/input_error.hpp"

namespace ala::study {

using nlohmann::json;

json merge_config(const json& base, const json& patch) {
  if (!base.is_object() || !patch.is_object()) return patch;
  json out = base;
  for (const auto& [key, value] : patch.items()) {
    auto it = out.find(key);
    out[key] = it == out.end() ? value : merge_config(*it, value);
  }
  return out;
}

void set_field(json& j, const std::string& dotted_path, const json& value,
               const std::string& field_for_errors) {
  json* at = &j;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted_path.find('.', start);
    const std::string key = dotted_path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (key.empty())
      throw InputError(field_for_errors, "is not a dotted field path such as ga.population");
    if (!at->is_object())
      throw InputError(field_for_errors, "goes through a value that is not an object");
    if (dot == std::string::npos) {
      (*at)[key] = value;
      return;
    }
    if (!at->contains(key)) (*at)[key] = json::object();
    at = &(*at)[key];
    start = dot + 1;
  }
}

}  // namespace ala::study

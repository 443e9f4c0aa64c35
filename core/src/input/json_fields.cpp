#include "ala/input/json_fields.hpp"

namespace ala::input {
namespace {

template <class Json>
std::string shown_text(const Json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

}  // namespace

std::string shown(const nlohmann::json& v) { return shown_text(v); }
std::string shown(const nlohmann::ordered_json& v) { return shown_text(v); }

void fail(const std::string& field, const std::string& what) { throw InputError(field, what); }

}  // namespace ala::input

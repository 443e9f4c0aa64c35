#include "cli/arguments.hpp"

#include <charconv>

namespace ala::cli {

Arguments Arguments::parse(const std::vector<std::string>& args,
                           const std::vector<OptionSpec>& spec) {
  Arguments out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0 || arg.size() == 2)
      throw UsageError("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* match = nullptr;
    for (const auto& s : spec)
      if (s.name == name) match = &s;
    if (!match) throw UsageError("unknown option '--" + name + "'");
    if (!match->takes_value) {
      if (inline_value) throw UsageError("option '--" + name + "' takes no value");
      out.flags_.insert(name);
      continue;
    }
    if (inline_value) {
      out.values_[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      out.values_[name] = args[++i];
    } else {
      throw UsageError("option '--" + name + "' needs a value");
    }
  }
  return out;
}

bool Arguments::has(const std::string& name) const {
  return flags_.count(name) || values_.count(name);
}

std::optional<std::string> Arguments::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> Arguments::integer(const std::string& name, int lo, int hi) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  int x = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size() || x < lo || x > hi)
    throw UsageError("--" + name + " must be an integer between " + std::to_string(lo) + " and " +
                     std::to_string(hi) + " (got '" + *v + "')");
  return x;
}

}  // namespace ala::cli

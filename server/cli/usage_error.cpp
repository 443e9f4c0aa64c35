#include "cli/usage_error.hpp"

#include <charconv>

namespace ala::cli {

int integer_option(const std::string& option, const std::string& text, int lo, int hi) {
  int x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || x < lo || x > hi)
    throw UsageError(option + ": must be an integer between " + std::to_string(lo) + " and " +
                     std::to_string(hi) + " (got '" + text + "')");
  return x;
}

}  // namespace ala::cli

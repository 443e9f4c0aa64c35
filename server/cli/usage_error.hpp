// UsageError is bad command-line input (an option, a value, an input file): alad exits with code
// 2 and prints its message, which names what was wrong, on one line.
#pragma once

#include <stdexcept>
#include <string>

namespace ala::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `text` as an integer in [lo, hi] (ASCII digits, an optional minus sign, nothing else: CLI11's
// own conversion would take "0x10" or "010" as hex and octal); otherwise a UsageError naming
// `option`.
int integer_option(const std::string& option, const std::string& text, int lo, int hi);

}  // namespace ala::cli

// Arguments holds a subcommand's command-line options, parsed against the options it accepts:
// `--name value`, `--name=value`, or a bare `--flag`. Anything else is a UsageError naming it.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ala::cli {

// Bad command-line input: exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;  // without the leading dashes
  bool takes_value = true;
};

class Arguments {
 public:
  // Throws UsageError for an unknown option, a missing value or a stray argument.
  static Arguments parse(const std::vector<std::string>& args, const std::vector<OptionSpec>& spec);

  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  // The value as an integer in [lo, hi]; throws UsageError otherwise.
  std::optional<int> integer(const std::string& name, int lo, int hi) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};


}  // namespace ala::cli

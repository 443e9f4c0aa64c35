// An InputError reports input that ALA refuses: a job configuration, a genome file or a
// checkpoint that breaks a rule. It names the offending field (dotted path, such as
// "ga.population"; empty when no single field is to blame) and says what was wrong in a message
// that already contains the field and the value received.
#pragma once

#include <stdexcept>
#include <string>

namespace ala {

class InputError : public std::runtime_error {
 public:
  InputError(std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message),
        field_(std::move(field)) {}

  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

}  // namespace ala

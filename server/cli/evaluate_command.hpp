// `alad evaluate`: lives one genome once and prints its life record (SPEC section 11).
#pragma once

#include <string>
#include <vector>

namespace ala::cli {

// Returns the exit code: 0 done, 2 bad input, 1 any other failure.
int evaluate_main(const std::vector<std::string>& args);

}  // namespace ala::cli

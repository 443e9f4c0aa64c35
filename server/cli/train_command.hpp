// `alad train`: runs a job on this machine, without a server, and writes its results (SPEC
// section 12) into a folder.
#pragma once

#include <string>
#include <vector>

namespace ala::cli {

// Returns the exit code: 0 done, 2 bad input, 1 any other failure (or interrupted).
int train_main(const std::vector<std::string>& args);

}  // namespace ala::cli

// `alad study`: runs a study (docs/studies.md: variants x seeds) on this machine, without a
// server, job after job, and writes every job's results and the study's result into a folder.
#pragma once

#include <string>
#include <vector>

namespace ala::cli {

// Returns the exit code: 0 done, 2 bad input (nothing written), 1 any other failure (or
// interrupted: the result so far is written).
int study_main(const std::vector<std::string>& args);

}  // namespace ala::cli

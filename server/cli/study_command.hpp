// `alad study`: runs a study (docs/studies.md: variants x seeds) on this machine, without a
// server, job after job, and writes every job's results and the study's result into a folder.
#pragma once

#include <string>
#include <vector>

namespace ala::cli {

// Returns the exit code: 0 done, 2 bad input (nothing written), 128 + the signal when
// interrupted (130 for Ctrl-C; the result so far is written), 1 any other failure.
int study_main(const std::vector<std::string>& args);

}  // namespace ala::cli

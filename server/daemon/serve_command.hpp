// `alad serve`: the daemon's entry point. Parses the options, prepares the database (refusing
// one that is not a usable ALA database), listens, runs the scheduler, and on SIGTERM or SIGINT
// stops claiming work, checkpoints the running runs and exits.
#pragma once

#include <string>
#include <vector>

namespace ala {

// `args` excludes "alad" and "serve". Returns the exit code: 0 after a clean stop, 2 bad input
// (one line on stderr naming it), 1 any other failure.
int serve_main(const std::vector<std::string>& args);

}  // namespace ala

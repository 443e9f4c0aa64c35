// The generation records of a job (SPEC section 7) as CSV (RFC 4180, CRLF line ends): one
// header line, then a line a record, the columns of the JSON record in its order. Numbers are
// written as in the JSON (ages that are whole as integers, the shortest text that reads back
// the same otherwise). A job with test worlds adds the test_mean and test_survived columns.
// Shared by `alad train --csv` and the daemon's `/stats?format=csv`. Pure functions:
// thread-safe.
#pragma once

#include <string>

#include "ala/run/generation_stats.hpp"

namespace ala {

// The header line: run,generation,best,...; with `tests`, test_mean,test_survived after them.
std::string generation_csv_header(bool tests);
// One record's line. With `tests`, a record without test figures leaves those two cells empty.
std::string generation_csv_row(const GenerationStats& s, bool tests);

}  // namespace ala

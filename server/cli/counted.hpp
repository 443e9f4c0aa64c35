// A count with its noun in the number it needs: counted(1, "thread") is "1 thread",
// counted(2, "thread") "2 threads". English plurals in -s only. Pure: thread-safe.
#pragma once

#include <string>
#include <string_view>

namespace ala::cli {

inline std::string counted(long long n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

}  // namespace ala::cli

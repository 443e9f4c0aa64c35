#include "daemon/model/status.hpp"

namespace ala::daemon {
namespace {

constexpr const char* kStatusNames[] = {"queued", "running", "completed", "cancelled", "failed"};

}  // namespace

const char* to_string(Status s) { return kStatusNames[int(s)]; }

std::optional<Status> status_from_string(std::string_view s) {
  for (int i = 0; i < 5; ++i)
    if (s == kStatusNames[i]) return Status(i);
  return std::nullopt;
}

}  // namespace ala::daemon

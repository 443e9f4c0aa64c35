// Status is the life cycle shared by jobs and runs: queued -> running -> completed, cancelled or
// failed (a running run may also go back to queued when the daemon stops). Plain values.
// The model/ layer (this folder) is the daemon's vocabulary, shared by every layer above it; it
// may use only the core and the standard library.
#pragma once

#include <optional>
#include <string_view>

namespace ala::daemon {

enum class Status { queued, running, completed, cancelled, failed };

const char* to_string(Status s);
std::optional<Status> status_from_string(std::string_view s);

inline bool is_terminal(Status s) {
  return s == Status::completed || s == Status::cancelled || s == Status::failed;
}

}  // namespace ala::daemon

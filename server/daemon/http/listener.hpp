// open_listener() binds the daemon's listening TCP socket itself, rather than through
// cpp-httplib, which sets SO_REUSEPORT: with it a second daemon on a taken port would start and
// the kernel would split the connections between the two. Here a taken port is an error.
// The socket is non-blocking, close-on-exec, SO_REUSEADDR (a restart may bind while old
// connections linger in TIME_WAIT), and listens with a backlog of `backlog`.
#pragma once

#include <string>

namespace ala::daemon {

struct Listener {
  int fd = -1;
  int port = 0;  // the port bound (the one chosen by the system when 0 was asked)
};

// Throws std::runtime_error naming the address and the reason ("address already in use").
Listener open_listener(const std::string& host, int port, int backlog);

}  // namespace ala::daemon

// ConnectionGate is the transport's front door: one thread with epoll that accepts connections
// and holds every connection that is not being answered, until a whole request (head and body)
// has arrived. Only then does the request get a thread, through `dispatch`. So a client that
// sends slowly, or not at all, or keeps an idle keep-alive connection, holds a file descriptor
// and the bytes it sent (within a budget for all, below), never a thread that others need.
//  - A request must arrive whole within `request_timeout` of its first byte (408 after that);
//    an idle connection is closed after `idle_timeout`.
//  - A head the gate refuses (malformed, too long, chunked, a body over the limit) is answered
//    at once, and the connection closed; so is every connection after an error response.
//  - Past `max_connections`, the oldest idle keep-alive connection is closed to make room, then
//    the oldest unfinished request; with none of those, the new connection gets a 503.
//  - Bytes after a request (pipelining) stay buffered: the next request is dispatched when the
//    previous one has been answered, so responses go out in order.
//  - The bytes held for unfinished requests are bounded in total (`max_held_bytes`): once it is
//    spent, a connection that holds more than `always_read` bytes is not read from until others
//    free theirs (their request answered, refused or timed out). Its client waits, held back by
//    TCP's flow control, within its request deadline; heads and small requests are read always.
// Thread-safe: give_back() from the tasks; start() and stop() from one controlling thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/http/request_head.hpp"

namespace ala::daemon {

// One client connection. While it waits it belongs to the gate's thread; from dispatch to
// give_back() it belongs to the task answering it alone.
struct ClientConnection {
  explicit ClientConnection(int socket) : fd(socket) {}
  ~ClientConnection();
  ClientConnection(const ClientConnection&) = delete;
  ClientConnection& operator=(const ClientConnection&) = delete;

  int fd;
  std::string in;    // received bytes, from the start of the current request
  RequestHead head;  // of the current request, when dispatched: in holds all its bytes
  std::chrono::steady_clock::time_point deadline;  // of the current request
};

struct GateOptions {
  std::chrono::milliseconds request_timeout{10000};
  std::chrono::milliseconds idle_timeout{5000};
  std::size_t max_connections = 1024;
  // The memory of request buffers the gate holds, in total (their capacity, not only their
  // bytes), and what any one connection may always hold (a whole head and a small body).
  std::size_t max_held_bytes = std::size_t{64} << 20;
  std::size_t always_read = std::size_t{32} << 10;
  HeadLimits limits;
  // Told of every request the gate answers itself (400, 408, 411, 413, 414, 431), with the
  // request line's method and target as far as they arrived; called on the gate's thread.
  std::function<void(const std::string& method, const std::string& target, int status)> on_refusal;
};

class ConnectionGate {
 public:
  // Called on the gate's thread; must not block.
  using Dispatch = std::function<void(std::shared_ptr<ClientConnection>)>;

  // Takes `listen_fd` (a listening, non-blocking socket).
  ConnectionGate(int listen_fd, GateOptions options, Dispatch dispatch);
  ~ConnectionGate();
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  void start();
  // Stops accepting and closes every connection the gate holds; connections given back later
  // are closed. Joins the gate's thread. Idempotent.
  void stop();

  // The request of `c` has been answered: keep the connection for its next request, or close
  // it (after an error response, a failed write, "Connection: close", shutdown).
  void give_back(std::shared_ptr<ClientConnection> c, bool keep);

  std::size_t connections() const { return held_.load() + busy_.load(); }

 private:
  struct Held;
  void loop();
  void accept_all();
  void on_readable(Held& h);
  void examine(Held& h);  // dispatches, refuses, or waits for more
  // `field`: the header to blame (the problem's `field`), or empty.
  void refuse(Held& h, int status, const std::string& message, const std::string& field = {});
  void start_draining(Held& h);
  void hold(std::shared_ptr<ClientConnection> c, bool idle);
  void forget(int fd);
  bool make_room();
  void sweep();
  void take_returns();
  // The memory budget: `h`'s buffer counted at its capacity now; not counted any more; whether
  // `h` must wait before it reads; waiting and its end.
  void charge(Held& h);
  void uncharge(Held& h);
  bool over_budget(const Held& h) const;
  void pause(Held& h);
  void resume_paused();

  const GateOptions options_;
  const Dispatch dispatch_;
  int listen_fd_;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> held_{0};
  std::atomic<std::size_t> busy_{0};
  std::chrono::steady_clock::time_point accept_paused_until_{};

  std::vector<std::unique_ptr<Held>> by_fd_;  // the gate thread's: index = fd
  std::size_t held_bytes_ = 0;                // the gate thread's: the sum of the charges
  std::deque<int> paused_;                    // the gate thread's: fds, in the order paused

  std::mutex returns_mutex_;
  std::vector<std::pair<std::shared_ptr<ClientConnection>, bool>> returns_;  // guarded
  bool closed_ = false;                                                      // guarded
};

}  // namespace ala::daemon

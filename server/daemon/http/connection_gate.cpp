#include "daemon/http/connection_gate.hpp"

#include <algorithm>
#include <cerrno>

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <spdlog/spdlog.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include "daemon/http/api_error.hpp"

namespace ala::daemon {
namespace {

using Clock = std::chrono::steady_clock;

// Long enough for a client to read an error response before the close; short enough that
// refused clients do not pile up.
constexpr std::chrono::milliseconds kDrainTime{1000};
constexpr std::chrono::milliseconds kSweepEvery{50};
// Read at most this much past a request's limits before deciding: pipelined requests wait in
// the kernel's buffer, not ours.
constexpr std::size_t kReadChunk = 16384;

const char* reason(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 411:
      return "Length Required";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

// The whole response, in the API's error shape, for a request no thread has seen.
std::string error_message(int status, const std::string& message, const std::string& field = {}) {
  const HttpResponse e = error_response({error_code_for_status(status), message, field});
  std::string out = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) + "\r\n";
  out += "Content-Type: " + e.content_type +
         "\r\nContent-Length: " + std::to_string(e.body.size()) + "\r\n";
  if (status == 503) out += "Retry-After: 1\r\n";  // as every 503 of the API carries one
  out += "Connection: close\r\n\r\n";
  out += e.body;
  return out;
}

// Best effort: the socket's buffer takes a small response whole; a client that does not read
// it loses it.
void send_now(int fd, const std::string& data) {
  ::send(fd, data.data(), data.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

void drop_blank_lines(std::string& in) {
  std::size_t n = 0;
  while (n < in.size() && (in[n] == '\r' || in[n] == '\n')) ++n;
  if (n) in.erase(0, n);
}

}  // namespace

ClientConnection::~ClientConnection() {
  if (fd >= 0) ::close(fd);
}

struct ConnectionGate::Held {
  enum class Phase { idle, request, draining };
  std::shared_ptr<ClientConnection> conn;
  Phase phase = Phase::idle;
  Clock::time_point since;     // entered this phase
  Clock::time_point deadline;  // when the phase ends the connection
  std::size_t charged = 0;     // the bytes of conn->in counted in held_bytes_
  bool paused = false;         // not read from (not watched for EPOLLIN) until memory frees
};

void ConnectionGate::charge(Held& h) {
  const std::size_t now = h.conn->in.capacity();
  held_bytes_ = held_bytes_ - h.charged + now;
  h.charged = now;
}

void ConnectionGate::uncharge(Held& h) {
  held_bytes_ -= h.charged;
  h.charged = 0;
}

bool ConnectionGate::over_budget(const Held& h) const {
  return h.phase != Held::Phase::draining && h.conn->in.size() >= options_.always_read &&
         held_bytes_ >= options_.max_held_bytes;
}

void ConnectionGate::pause(Held& h) {
  if (h.paused) return;
  h.paused = true;
  epoll_event ev{};
  ev.events = 0;  // errors and hang-ups are reported all the same
  ev.data.fd = h.conn->fd;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, h.conn->fd, &ev);
  paused_.push_back(h.conn->fd);
}

void ConnectionGate::resume_paused() {
  while (!paused_.empty() && held_bytes_ < options_.max_held_bytes) {
    const int fd = paused_.front();
    paused_.pop_front();
    Held* h = std::size_t(fd) < by_fd_.size() ? by_fd_[std::size_t(fd)].get() : nullptr;
    if (!h || !h->paused) continue;  // gone, or its descriptor reused since
    h->paused = false;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;  // level-triggered: bytes waiting are reported at once
    ev.data.fd = fd;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev);
  }
}

ConnectionGate::ConnectionGate(int listen_fd, GateOptions options, Dispatch dispatch)
    : options_(std::move(options)), dispatch_(std::move(dispatch)), listen_fd_(listen_fd) {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_fd_ < 0 || wake_fd_ < 0) throw std::runtime_error("cannot create the event loop");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = listen_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &ev);
  ev.data.fd = wake_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
}

ConnectionGate::~ConnectionGate() {
  stop();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  ::close(wake_fd_);
  ::close(epoll_fd_);
}

void ConnectionGate::start() {
  thread_ = std::thread([this] { loop(); });
}

void ConnectionGate::stop() {
  stopping_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] auto n = ::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  std::vector<std::pair<std::shared_ptr<ClientConnection>, bool>> late;
  {
    std::lock_guard lock(returns_mutex_);
    closed_ = true;
    late.swap(returns_);
  }
}

void ConnectionGate::give_back(std::shared_ptr<ClientConnection> c, bool keep) {
  {
    std::lock_guard lock(returns_mutex_);
    --busy_;
    if (closed_) return;  // c closes as it goes out of scope
    returns_.emplace_back(std::move(c), keep);
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto n = ::write(wake_fd_, &one, sizeof one);
}

void ConnectionGate::loop() {
  pthread_setname_np(pthread_self(), "alad-gate");
  std::vector<epoll_event> events(256);
  auto next_sweep = Clock::now() + kSweepEvery;
  while (!stopping_.load()) {
    const int n =
        ::epoll_wait(epoll_fd_, events.data(), int(events.size()), int(kSweepEvery.count()));
    for (int i = 0; i < n; ++i) {
      const int fd = events[std::size_t(i)].data.fd;
      if (fd == listen_fd_) {
        accept_all();
      } else if (fd == wake_fd_) {
        std::uint64_t count;
        [[maybe_unused]] auto r = ::read(wake_fd_, &count, sizeof count);
        take_returns();
      } else if (std::size_t(fd) < by_fd_.size() && by_fd_[std::size_t(fd)]) {
        Held& h = *by_fd_[std::size_t(fd)];
        if (!h.paused)
          on_readable(h);
        else if (events[std::size_t(i)].events & (EPOLLHUP | EPOLLERR))
          forget(fd);
      }
    }
    if (Clock::now() >= next_sweep) {
      sweep();
      next_sweep = Clock::now() + kSweepEvery;
    }
  }
  ::close(listen_fd_);
  listen_fd_ = -1;
  for (auto& h : by_fd_) h.reset();
  held_ = 0;
  held_bytes_ = 0;
  paused_.clear();
}

void ConnectionGate::accept_all() {
  for (;;) {
    if (connections() >= options_.max_connections && !make_room()) {
      // Nothing to close for room: refuse this one, plainly.
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      send_now(fd, error_message(503, "too many connections (" +
                                          std::to_string(options_.max_connections) + ")"));
      ::close(fd);
      continue;
    }
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EMFILE || errno == ENFILE) {
        // Out of descriptors: close an idle one if there is one, else stop accepting for a
        // moment (the listening socket would wake us again at once).
        if (make_room()) continue;
        ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, listen_fd_, nullptr);
        accept_paused_until_ = Clock::now() + std::chrono::milliseconds(100);
        spdlog::warn("out of file descriptors: not accepting for 100 ms");
      }
      return;
    }
    // Responses go out in one or two writes; without this, Nagle's algorithm holds the second
    // until the client's delayed ACK (about 40 ms) on a keep-alive connection.
    const int on = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    hold(std::make_shared<ClientConnection>(fd), true);
  }
}

void ConnectionGate::hold(std::shared_ptr<ClientConnection> c, bool idle) {
  const int fd = c->fd;
  if (std::size_t(fd) >= by_fd_.size()) by_fd_.resize(std::size_t(fd) + 64);
  // A buffer that held a large request keeps its capacity after the request is erased; an idle
  // keep-alive connection must not hold a megabyte.
  if (c->in.empty())
    std::string().swap(c->in);
  else
    c->in.shrink_to_fit();
  if (by_fd_[std::size_t(fd)]) uncharge(*by_fd_[std::size_t(fd)]);
  auto h = std::make_unique<Held>();
  h->conn = std::move(c);
  h->since = Clock::now();
  h->phase = idle ? Held::Phase::idle : Held::Phase::request;
  h->deadline = idle ? h->since + options_.idle_timeout : h->conn->deadline;
  Held& held = *h;
  const bool known = by_fd_[std::size_t(fd)] != nullptr;
  by_fd_[std::size_t(fd)] = std::move(h);
  if (!known) ++held_;
  charge(held);
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev) != 0)
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev);
  // Bytes already buffered (a pipelined request) are examined now: epoll only reports new ones.
  if (!held.conn->in.empty()) examine(held);
}

void ConnectionGate::forget(int fd) {
  if (std::size_t(fd) >= by_fd_.size() || !by_fd_[std::size_t(fd)]) return;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
  uncharge(*by_fd_[std::size_t(fd)]);
  by_fd_[std::size_t(fd)].reset();  // closes the socket unless a task still holds it
  --held_;
  resume_paused();
}

void ConnectionGate::on_readable(Held& h) {
  ClientConnection& c = *h.conn;
  const std::size_t limit = options_.limits.max_head + options_.limits.max_body + kReadChunk;
  char buffer[kReadChunk];
  for (;;) {
    if (over_budget(h)) {
      // What is buffered may already be a whole request: look at it before waiting.
      const int fd = c.fd;
      examine(h);  // may dispatch it, and h is gone then
      Held* still = std::size_t(fd) < by_fd_.size() ? by_fd_[std::size_t(fd)].get() : nullptr;
      if (still == &h && h.phase == Held::Phase::request) pause(h);
      return;
    }
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
    if (n > 0) {
      if (h.phase == Held::Phase::draining) continue;
      c.in.append(buffer, std::size_t(n));
      charge(h);
      if (c.in.size() >= limit) break;
      continue;
    }
    if (n == 0 && h.phase != Held::Phase::draining && !c.in.empty()) {
      // The client sent its request and closed its side (shutdown(SHUT_WR)): answer what is
      // whole, then close.
      const int fd = c.fd;
      const ClientConnection* before = &c;
      examine(h);  // may dispatch it, and h is gone then
      Held* still = std::size_t(fd) < by_fd_.size() ? by_fd_[std::size_t(fd)].get() : nullptr;
      if (still && still->conn.get() == before) forget(fd);
      return;
    }
    if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      forget(c.fd);  // the client hung up (or the connection broke)
      return;
    }
    if (errno == EINTR) continue;
    break;
  }
  if (h.phase != Held::Phase::draining) examine(h);
}

void ConnectionGate::examine(Held& h) {
  ClientConnection& c = *h.conn;
  drop_blank_lines(c.in);
  if (c.in.empty()) return;
  if (h.phase == Held::Phase::idle) {
    // The first byte of a request starts its deadline.
    h.phase = Held::Phase::request;
    h.since = Clock::now();
    h.deadline = h.since + options_.request_timeout;
    c.deadline = h.deadline;
  }
  HeadScan scan = scan_request_head(c.in, options_.limits);
  if (scan.state == HeadScan::State::refused) {
    refuse(h, scan.status, scan.message, scan.field);
    return;
  }
  if (scan.state == HeadScan::State::incomplete) return;
  if (c.in.size() < scan.head.total_bytes()) {
    if (scan.head.expects_continue) {
      // Answer the expectation here, where the body is waited for, and take the header out so
      // that cpp-httplib does not answer it a second time.
      send_now(c.fd, "HTTP/1.1 100 Continue\r\n\r\n");
      c.in.erase(scan.head.expect_begin, scan.head.expect_end - scan.head.expect_begin);
    }
    return;
  }
  c.head = std::move(scan.head);
  c.deadline = h.deadline;
  std::shared_ptr<ClientConnection> conn = h.conn;
  const int fd = c.fd;
  // Not watched while a task answers it: the task reads nothing more, and writes itself.
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
  uncharge(h);
  by_fd_[std::size_t(fd)].reset();
  --held_;
  ++busy_;
  dispatch_(std::move(conn));
  resume_paused();
}

void ConnectionGate::refuse(Held& h, int status, const std::string& message,
                            const std::string& field) {
  spdlog::debug("connection {}: {} {}", h.conn->fd, status, message);
  if (options_.on_refusal) {
    // The request line's first two words, as far as they arrived.
    const std::string& in = h.conn->in;
    const std::size_t line_end = std::min(in.find_first_of("\r\n"), in.size());
    const std::size_t sp = in.find(' ');
    std::string method = in.substr(0, std::min(sp, line_end));
    for (char ch : method)
      if (ch < 'A' || ch > 'Z') method.clear();
    std::string target;
    if (sp < line_end) {
      const std::size_t sp2 = std::min(in.find(' ', sp + 1), line_end);
      target = in.substr(sp + 1, std::min<std::size_t>(sp2 - sp - 1, 256));
    }
    options_.on_refusal(method, target, status);
  }
  send_now(h.conn->fd, error_message(status, message, field));
  start_draining(h);
}

void ConnectionGate::start_draining(Held& h) {
  // Closing with unread bytes would reset the connection and could destroy the response
  // before the client reads it: stop writing, read and discard for a moment, then close.
  ::shutdown(h.conn->fd, SHUT_WR);
  std::string().swap(h.conn->in);
  uncharge(h);
  if (h.paused) {
    h.paused = false;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.fd = h.conn->fd;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, h.conn->fd, &ev);
  }
  resume_paused();
  h.phase = Held::Phase::draining;
  h.since = Clock::now();
  h.deadline = h.since + kDrainTime;
}

bool ConnectionGate::make_room() {
  // The oldest idle connection, else the oldest unfinished request, else the oldest draining.
  Held* victim = nullptr;
  auto rank = [](const Held& h) {
    return h.phase == Held::Phase::draining ? 0 : h.phase == Held::Phase::request ? 1 : 2;
  };
  for (auto& h : by_fd_) {
    if (!h) continue;
    if (!victim || rank(*h) > rank(*victim) ||
        (rank(*h) == rank(*victim) && h->since < victim->since))
      victim = h.get();
  }
  if (!victim) return false;
  spdlog::debug("connection {}: closed to make room", victim->conn->fd);
  forget(victim->conn->fd);
  return true;
}

void ConnectionGate::sweep() {
  const auto now = Clock::now();
  if (accept_paused_until_ != Clock::time_point{} && now >= accept_paused_until_) {
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = listen_fd_;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &ev);
    accept_paused_until_ = {};
  }
  for (auto& h : by_fd_) {
    if (!h || now < h->deadline) continue;
    if (h->phase == Held::Phase::request)
      refuse(*h, 408,
             "the request did not arrive whole within " +
                 std::to_string(options_.request_timeout.count()) + " ms");
    else
      forget(h->conn->fd);
  }
}

void ConnectionGate::take_returns() {
  std::vector<std::pair<std::shared_ptr<ClientConnection>, bool>> returned;
  {
    std::lock_guard lock(returns_mutex_);
    returned.swap(returns_);
  }
  for (auto& [c, keep] : returned) {
    if (!keep) {
      // After an error response: the client may still be sending; drain, then close.
      auto h = std::make_unique<Held>();
      const int fd = c->fd;
      if (std::size_t(fd) >= by_fd_.size()) by_fd_.resize(std::size_t(fd) + 64);
      h->conn = std::move(c);
      by_fd_[std::size_t(fd)] = std::move(h);
      ++held_;
      epoll_event ev{};
      ev.events = EPOLLIN | EPOLLRDHUP;
      ev.data.fd = fd;
      ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev);
      start_draining(*by_fd_[std::size_t(fd)]);
      continue;
    }
    const bool idle = c->in.empty();
    if (!idle) c->deadline = Clock::now() + options_.request_timeout;
    hold(std::move(c), idle);
  }
}

}  // namespace ala::daemon

#include "daemon/http/http_server.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include "daemon/http/api.hpp"
#include "daemon/http/api_error.hpp"
#include "daemon/http/connection_gate.hpp"
#include "daemon/http/listener.hpp"
#include "daemon/http/task_pool.hpp"

namespace ala::daemon {
namespace {

using Clock = std::chrono::steady_clock;

HttpRequest convert(const httplib::Request& in) {
  HttpRequest out;
  out.method = in.method;
  out.path = in.path;
  for (const auto& [k, v] : in.params) out.query.emplace_back(k, v);
  for (const auto& [k, v] : in.headers) out.headers.emplace_back(k, v);
  out.body = in.body;
  return out;
}

void write_back(HttpResponse in, httplib::Response& out) {
  out.status = in.status;
  for (const auto& [k, v] : in.headers) out.set_header(k, v);
  // The connection is closed after an error response (a client that errs may be hostile, and
  // what it sends next cannot be trusted to start a request); say so.
  if (in.status >= 400) out.set_header("Connection", "close");
  if (in.stream) {
    auto stream = std::move(in.stream);
    out.set_chunked_content_provider(
        in.content_type, [stream](std::size_t, httplib::DataSink& sink) {
          try {
            stream([&sink](std::string_view chunk) {
              return sink.is_writable() && sink.write(chunk.data(), chunk.size());
            });
          } catch (const std::exception& e) {
            // The store went away mid-stream (a PostgreSQL restart): the stream ends, and the
            // client comes back with Last-Event-ID (SSE's retry) and misses nothing. Nothing
            // here may throw: this runs on a lane's thread, after the API's own handlers.
            spdlog::debug("event stream ended: {}", e.what());
          }
          sink.done();
          return true;
        });
  } else if (!in.content_type.empty()) {
    out.set_content(in.body, in.content_type);
  }
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t size = sizeof a;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &size)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size);
  if (rc != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  } else {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  }
  ip = text;
}

// cpp-httplib's view of one buffered request on a connection. Reads see exactly the request's
// bytes (whatever cpp-httplib leaves unread of them is dropped after it, so that the next
// request starts where it should). Writes go straight to the socket, except that the response
// head is held until the body follows, so that a response leaves in one segment.
class ConnectionStream : public httplib::Stream {
 public:
  ConnectionStream(ClientConnection& c, std::chrono::milliseconds write_timeout)
      : c_(c), end_(std::min(c.in.size(), c.head.total_bytes())), write_timeout_(write_timeout) {}

  bool is_readable() const override { return pos_ < end_; }
  bool is_writable() const override {
    if (failed_) return false;
    pollfd p{c_.fd, POLLRDHUP, 0};
    return ::poll(&p, 1, 0) == 0 || !(p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL));
  }
  ssize_t read(char* ptr, size_t size) override {
    const std::size_t n = std::min(size, end_ - pos_);
    std::memcpy(ptr, c_.in.data() + pos_, n);
    pos_ += n;
    return ssize_t(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (failed_) return -1;
    if (!head_seen_) {
      head_seen_ = true;
      held_.assign(ptr, size);
      // "HTTP/1.1 200 OK\r\n...": the status decides whether the connection is kept.
      if (held_.size() > 12) status_ = std::atoi(held_.c_str() + 9);
      return ssize_t(size);
    }
    if (!send_all(ptr, size)) return -1;
    return ssize_t(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.fd, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.fd, false, ip, port);
  }
  socket_t socket() const override { return c_.fd; }

  bool flush() { return failed_ ? false : send_all(nullptr, 0); }
  int status() const { return status_; }

 private:
  // Sends the held head (if any) and then `data`, waiting at most write_timeout per call.
  bool send_all(const char* data, std::size_t size) {
    iovec parts[2] = {{held_.data(), held_.size()}, {const_cast<char*>(data), size}};
    int first = held_.empty() ? 1 : 0;
    const auto deadline = Clock::now() + write_timeout_;
    while (first < 2) {
      msghdr m{};
      m.msg_iov = parts + first;
      m.msg_iovlen = std::size_t(2 - first);
      const ssize_t n = ::sendmsg(c_.fd, &m, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) return fail();
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        pollfd p{c_.fd, POLLOUT, 0};
        if (left.count() <= 0 || ::poll(&p, 1, int(left.count())) <= 0) return fail();
        continue;
      }
      std::size_t sent = std::size_t(n);
      while (first < 2 && sent >= parts[first].iov_len) sent -= parts[first++].iov_len;
      if (first < 2) {
        parts[first].iov_base = static_cast<char*>(parts[first].iov_base) + sent;
        parts[first].iov_len -= sent;
      }
    }
    held_.clear();
    return true;
  }
  bool fail() {
    failed_ = true;
    return false;
  }

  ClientConnection& c_;
  std::size_t pos_ = 0;
  const std::size_t end_;
  const std::chrono::milliseconds write_timeout_;
  std::string held_;
  bool head_seen_ = false;
  bool failed_ = false;
  int status_ = 0;
};

// cpp-httplib's request processing (parsing, routing to the handlers below, writing the
// response) applied to a stream of ours: Server::process_request() is protected for this.
class Processor : public httplib::Server {
 public:
  // cpp-httplib ends a streamed response early when its own listening socket is closed
  // (svr_sock_ == INVALID_SOCKET, its test for shutting down); it has none here, so it is given
  // a placeholder socket of ours that nothing listens on, closed with the Processor.
  Processor() : placeholder_(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    svr_sock_ = placeholder_;
  }
  ~Processor() override {
    svr_sock_ = INVALID_SOCKET;
    if (placeholder_ >= 0) ::close(placeholder_);
  }
  Processor(const Processor&) = delete;
  Processor& operator=(const Processor&) = delete;

  bool answer(httplib::Stream& stream, const RequestHead& head, bool close_connection,
              bool& connection_closed) {
    return process_request(stream, close_connection, connection_closed,
                           [&head](httplib::Request& req) {
                             // The values as sent (request_head.hpp), not percent-decoded.
                             // (REMOTE_ADDR and the like, cpp-httplib's own, are kept.)
                             for (const auto& [name, value] : head.headers) req.headers.erase(name);
                             for (const auto& [name, value] : head.headers)
                               req.headers.emplace(name, value);
                           });
  }

 private:
  int placeholder_;
};

}  // namespace

struct HttpServer::Impl {
  Processor processor;
  std::unique_ptr<ConnectionGate> gate;
  Api* refusals = nullptr;  // counts and logs what the gate refuses (Api::refuse)
  std::unique_ptr<TaskPool> api;
  std::unique_ptr<TaskPool> heavy;
  std::unique_ptr<TaskPool> streams;
  std::atomic<bool> stopping{false};
  std::chrono::milliseconds write_timeout{5000};

  void answer(std::shared_ptr<ClientConnection> c) {
    ConnectionStream stream(*c, write_timeout);
    bool closed = false;
    const bool stopping_now = stopping.load();
    const bool ok = processor.answer(stream, c->head, stopping_now, closed);
    const bool flushed = stream.flush();
    c->in.erase(0, std::min(c->in.size(), c->head.total_bytes()));
    const int status = stream.status();
    const bool keep = ok && flushed && !closed && !stopping_now && status > 0 && status < 400;
    gate->give_back(std::move(c), keep);
  }
};

HttpServer::HttpServer(Api& api, HttpServerOptions options)
    : impl_(std::make_unique<Impl>()), options_(std::move(options)) {
  impl_->refusals = &api;
  httplib::Server& s = impl_->processor;
  impl_->write_timeout = options_.write_timeout;
  s.set_payload_max_length(options_.max_body);
  // Only for the Keep-Alive header cpp-httplib writes: the gate enforces the idle timeout.
  s.set_keep_alive_timeout(std::max<time_t>(1, options_.idle_timeout.count() / 1000));
  s.set_keep_alive_max_count(1000000);  // not enforced: the gate bounds idle time instead

  auto handler = [&api](const httplib::Request& req, httplib::Response& res) {
    write_back(api.handle(convert(req)), res);
  };
  const std::string any = "(.*)";
  s.Get(any, handler);
  s.Post(any, handler);
  s.Put(any, handler);
  s.Patch(any, handler);
  s.Delete(any, handler);
  s.Options(any, handler);

  // A POST without Content-Length (curl -X POST with no data) would be read until the client
  // closes the connection, which never happens: it has no body, so it is answered at once.
  // (Chunked bodies never get here: the gate refuses them, see request_head.hpp.)
  s.set_pre_routing_handler([&api](const httplib::Request& req, httplib::Response& res) {
    const bool wants_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
    if (!wants_body || req.has_header("Content-Length"))
      return httplib::Server::HandlerResponse::Unhandled;
    write_back(api.handle(convert(req)), res);
    return httplib::Server::HandlerResponse::Handled;
  });

  // RFC 9110 (section 8.6): a server MUST NOT send Content-Length in a 204 (nor a 0 one in a 304,
  // which would say the representation is empty). cpp-httplib (0.11.4,
  // Server::write_response_core) gives every empty response "Content-Length: 0" just before it
  // calls this handler and writes the head, so this is the one place to take it out again.
  // The same place also leaves one "Connection: close" on a response after which the connection
  // closes: cpp-httplib adds its own (when it closes anyway) or a "Keep-Alive" (when it does
  // not know the gate will close it) to the one the error paths set.
  s.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.status == 204 || res.status == 304) res.headers.erase("Content-Length");
    if (res.get_header_value("Connection") == "close") {
      res.headers.erase("Connection");
      res.headers.erase("Keep-Alive");
      res.set_header("Connection", "close");
    }
  });

  // Statuses raised by cpp-httplib itself (no body yet): the API answers them (error shape,
  // metrics, log), and the connection closes after them.
  s.set_error_handler([&api](const httplib::Request& req, httplib::Response& res) {
    if (res.status >= 400) res.set_header("Connection", "close");
    if (!res.body.empty() || res.is_chunked_content_provider_) return;
    write_back(api.refuse(req.method, req.target, res.status), res);
  });
  s.set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr) {
        spdlog::error("{} {}: exception escaped the API", req.method, req.path);
        const HttpResponse e = error_response({ErrorCode::internal, "internal error"});
        res.status = e.status;
        res.set_content(e.body, e.content_type);
      });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::bind() { bind(open_listener(options_.bind, options_.port, options_.backlog)); }

void HttpServer::bind(Listener l) {
  port_ = l.port;
  GateOptions gate;
  gate.request_timeout = options_.request_timeout;
  gate.idle_timeout = options_.idle_timeout;
  gate.max_connections = options_.max_connections;
  gate.max_held_bytes = options_.max_held_bytes;
  gate.limits.max_body = options_.max_body;
  Impl* impl = impl_.get();
  // The gate answers these itself; the API counts them as the transport's refusals.
  gate.on_refusal = [impl](const std::string& method, const std::string& target, int status) {
    impl->refusals->refuse(method, target, status);
  };
  auto dispatch = [impl](std::shared_ptr<ClientConnection> c) {
    TaskPool* pool = nullptr;
    switch (lane_of(c->head)) {
      case Lane::api:
        pool = impl->api.get();
        break;
      case Lane::heavy:
        pool = impl->heavy.get();
        break;
      case Lane::stream:
        pool = impl->streams.get();
        break;
    }
    pool->post([impl, c = std::move(c)]() mutable { impl->answer(std::move(c)); });
  };
  impl_->gate = std::make_unique<ConnectionGate>(l.fd, gate, std::move(dispatch));
}

void HttpServer::start() {
  impl_->api = std::make_unique<TaskPool>("alad-http", options_.api_threads, 0);
  impl_->heavy =
      std::make_unique<TaskPool>("alad-heavy", options_.heavy_threads, options_.background_nice);
  impl_->streams =
      std::make_unique<TaskPool>("alad-stream", options_.stream_threads, options_.background_nice);
  impl_->gate->start();
}

void HttpServer::stop() {
  if (!impl_->gate) return;
  impl_->stopping = true;
  impl_->gate->stop();
  for (auto* pool : {impl_->api.get(), impl_->heavy.get(), impl_->streams.get()})
    if (pool) pool->shutdown();
}

}  // namespace ala::daemon

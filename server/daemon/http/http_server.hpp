// HttpServer is the transport. Its own accept layer (ConnectionGate: one epoll thread) holds
// every connection until a whole request has arrived, then hands it to one of three thread
// pools by lane (request_head.hpp): the API and probes, heavy reads at a lower CPU priority,
// and event streams, each with threads of its own so that no lane can starve another.
// cpp-httplib parses and answers the buffered request (its Server::process_request() on a
// stream over the connection), turning it into an HttpRequest for Api::handle() and writing
// the HttpResponse back, streamed when it is an event stream. Errors the transport raises
// itself get the API's error shape too. Nothing of cpp-httplib leaks out of this pair.
// start() and stop() are for one controlling thread.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "daemon/http/listener.hpp"

namespace ala::daemon {

class Api;

struct HttpServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port
  int backlog = 1024;
  int api_threads = 8;
  int heavy_threads = 2;
  int stream_threads = 34;  // the event-stream cap, and two to answer past it with a 503
  // Added to the nice value of the heavy and stream threads: training goes first.
  int background_nice = 10;
  std::size_t max_body = 1 << 20;
  std::size_t max_connections = 1024;
  // The request buffers held for unfinished requests, in total (connection_gate.hpp).
  std::size_t max_held_bytes = std::size_t{64} << 20;
  std::chrono::milliseconds request_timeout{10000};  // a whole request, from its first byte
  std::chrono::milliseconds idle_timeout{5000};      // a keep-alive connection between requests
  std::chrono::milliseconds write_timeout{5000};     // each write to a client that does not read
};

class HttpServer {
 public:
  HttpServer(Api& api, HttpServerOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the listening socket. Throws std::runtime_error naming the address and the reason
  // (a port in use among them) if it cannot.
  void bind();
  // Takes a socket open_listener() has bound already (serve_command binds before it opens the
  // database, so that a taken port fails before anything is written).
  void bind(Listener listener);
  int port() const { return port_; }
  // Serves on threads of its own. REQUIRES: bind() succeeded.
  void start();
  // Stops accepting, closes the connections waiting for a request, finishes the requests in
  // flight (event streams end when the EventHub closes) and joins. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  HttpServerOptions options_;
  int port_ = 0;
};

}  // namespace ala::daemon

// HttpServer is the transport: it owns the cpp-httplib server, turns its requests into
// HttpRequest values for Api::handle() and writes the HttpResponse back, streaming it when it
// is an event stream. Errors the transport raises itself (an oversized body, a malformed
// request line) get the API's error shape too. Nothing of cpp-httplib leaks out of this pair.
// start() and stop() are for one controlling thread.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <thread>

namespace ala::daemon {

class Api;

struct HttpServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;      // 0: any free port
  int threads = 40;     // connections served at once
  std::size_t max_body = 1 << 20;
};

class HttpServer {
 public:
  HttpServer(Api& api, HttpServerOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the listening socket. Throws std::runtime_error naming the address if it cannot.
  void bind();
  int port() const { return port_; }
  // Serves on a thread of its own. REQUIRES: bind() succeeded.
  void start();
  // Stops accepting, finishes the requests in flight and joins. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  HttpServerOptions options_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace ala::daemon

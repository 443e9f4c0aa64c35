#include "daemon/http/http_server.hpp"

#include <stdexcept>

#include <httplib.h>
#include <spdlog/spdlog.h>

#include "daemon/http/api.hpp"
#include "daemon/http/api_error.hpp"

namespace ala::daemon {
namespace {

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
  if (in.stream) {
    auto stream = std::move(in.stream);
    out.set_chunked_content_provider(
        in.content_type, [stream](std::size_t, httplib::DataSink& sink) {
          stream([&sink](std::string_view chunk) {
            return sink.is_writable() && sink.write(chunk.data(), chunk.size());
          });
          sink.done();
          return true;
        });
  } else if (!in.content_type.empty()) {
    out.set_content(in.body, in.content_type);
  }
}

}  // namespace

struct HttpServer::Impl {
  httplib::Server server;
};

HttpServer::HttpServer(Api& api, HttpServerOptions options)
    : impl_(std::make_unique<Impl>()), options_(std::move(options)) {
  httplib::Server& s = impl_->server;
  const int threads = options_.threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(std::size_t(threads)); };
  s.set_payload_max_length(options_.max_body);
  s.set_keep_alive_timeout(2);  // bounds how long stop() waits for idle keep-alive connections
  s.set_read_timeout(5);
  s.set_write_timeout(5);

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

  // Decided before cpp-httplib reads a body:
  // - a chunked body is refused: this cpp-httplib (0.11) does not hold chunked bodies to the
  //   size limit, so one could fill the memory;
  // - a POST without Content-Length (curl -X POST with no data) would be read until the client
  //   closes the connection, which never happens: it has no body, so it is answered at once.
  s.set_pre_routing_handler([&api](const httplib::Request& req, httplib::Response& res) {
    if (req.has_header("Transfer-Encoding")) {
      write_back(api.refuse(req.method, req.target, 411), res);
      res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    const bool wants_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
    if (!wants_body || req.has_header("Content-Length"))
      return httplib::Server::HandlerResponse::Unhandled;
    write_back(api.handle(convert(req)), res);
    return httplib::Server::HandlerResponse::Handled;
  });

  // Statuses raised by cpp-httplib itself (no body yet): the API answers them (error shape,
  // metrics, log).
  s.set_error_handler([&api](const httplib::Request& req, httplib::Response& res) {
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

void HttpServer::bind() {
  httplib::Server& s = impl_->server;
  if (options_.port == 0) {
    port_ = s.bind_to_any_port(options_.bind);
    if (port_ <= 0) throw std::runtime_error("cannot listen on " + options_.bind);
  } else {
    if (!s.bind_to_port(options_.bind, options_.port))
      throw std::runtime_error("cannot listen on " + options_.bind + ":" +
                               std::to_string(options_.port) + " (in use, or not an address)");
    port_ = options_.port;
  }
}

void HttpServer::start() {
  thread_ = std::thread([this] { impl_->server.listen_after_bind(); });
}

void HttpServer::stop() {
  if (thread_.joinable()) {
    impl_->server.stop();
    thread_.join();
  }
}

}  // namespace ala::daemon

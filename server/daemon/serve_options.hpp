// ServeOptions is everything `alad serve` is told by its flags and environment variables
// (flags win), checked in one place: parse_serve_options() throws UsageError naming the flag or
// variable at fault, before anything is opened or bound.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ala::daemon {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServeOptions {
  bool help = false;
  std::string db = "./ala.db";
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port
  int workers = 1;  // default: one per core
  std::optional<std::string> web;  // default: default_web_dir()
  std::optional<std::string> token;
  bool insecure = false;
  std::string log_level = "info";
  int checkpoint_every = 5;
  int checkpoint_seconds = 2;
  int max_streams = 32;
  // With a PostgreSQL store (--db postgresql://...): how long this node keeps its runs without
  // renewing them, and how often it renews them.
  int lease_ms = 30000;
  int renew_ms = 10000;
};

using Getenv = std::function<const char*(const char*)>;

// `args` excludes "alad" and "serve". Reads --token-file here, so that a missing file is a usage
// error too.
ServeOptions parse_serve_options(const std::vector<std::string>& args, const Getenv& getenv);
std::string serve_usage();
bool is_loopback(const std::string& address);

}  // namespace ala::daemon

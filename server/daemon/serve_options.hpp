// ServeOptions is everything `alad serve` is told by its flags and environment variables
// (flags win), checked in one place: resolve_serve_options() throws UsageError naming the flag or
// variable at fault, before anything is opened or bound. The flags are declared once, on a CLI11
// (sub)command, by add_serve_flags(); parse_serve_options() is that parser on its own.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ala::daemon {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServeOptions {
  bool help = false;
  std::string db = "./ala.db";
  std::string bind = "127.0.0.1";
  int port = 8080;                 // 0: any free port
  int workers = 1;                 // default: one per core
  std::optional<std::string> web;  // default: default_web_dir()
  std::optional<std::string> token;
  bool insecure = false;
  std::string log_level = "info";
  std::string log_format = "text";  // text or json (one object per line)
  int checkpoint_every = 5;
  int checkpoint_seconds = 2;
  int max_streams = 32;
  int request_timeout = 10;    // seconds for a whole request, from its first byte
  int max_study_jobs = 1000;   // the most jobs one study may make
  int max_study_runs = 10000;  // the most runs one study may make
  // With a PostgreSQL store (--db postgresql://...): how long this node keeps its runs without
  // renewing them, and how often it renews them.
  int lease_ms = 30000;
  int renew_ms = 10000;
};

using Getenv = std::function<const char*(const char*)>;

// The flags as given on the command line, unchecked (nullopt: not given).
struct ServeFlags {
  std::optional<std::string> db, bind, port, threads, workers, web, token_file, checkpoint_every,
      checkpoint_seconds, max_streams, request_timeout, max_study_jobs, max_study_runs, lease_ms,
      renew_ms, log_level, log_format;
  bool insecure = false;
  bool quiet = false;
};

// Declares serve's flags and help on `serve`; parsing fills `flags`.
void add_serve_flags(CLI::App& serve, ServeFlags& flags);
// Defaults, then the environment, then the flags; every value checked. Reads --token-file here,
// so that a missing file is a usage error too.
ServeOptions resolve_serve_options(const ServeFlags& flags, const Getenv& getenv);

// `args` excludes "alad" and "serve": parses them with add_serve_flags() and resolves them;
// `--help` or `-h` gives help = true.
ServeOptions parse_serve_options(const std::vector<std::string>& args, const Getenv& getenv);
std::string serve_usage();
// The warning to log at start-up for options that expose the API (a non-loopback address with
// no token, allowed by --insecure), or nothing.
std::optional<std::string> exposure_warning(const ServeOptions& options);
// True for "localhost", an IPv4 address in 127.0.0.0/8 and the IPv6 loopback address ::1,
// written in any of their numeric forms; false for any other name ("127.example.com").
bool is_loopback(const std::string& address);

}  // namespace ala::daemon

#include "daemon/serve_options.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>

#include <CLI/CLI.hpp>

namespace ala::daemon {
namespace {

int parse_int(const std::string& what, const std::string& text, int min, int max) {
  int v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max)
    throw UsageError(what + ": must be an integer between " + std::to_string(min) + " and " +
                     std::to_string(max) + " (got \"" + text + "\")");
  return v;
}

std::string checked_token(const std::string& what, std::string token) {
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' '))
    token.pop_back();
  if (token.empty()) throw UsageError(what + ": the token is empty");
  if (!std::all_of(token.begin(), token.end(), [](char c) { return c >= 0x21 && c <= 0x7e; }))
    throw UsageError(what + ": the token must be visible ASCII characters, without spaces");
  return token;
}

const std::vector<std::string> kLogLevels = {"trace", "debug",    "info", "warn",
                                             "error", "critical", "off"};

}  // namespace

bool is_loopback(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  std::string bare = address;
  if (bare.size() > 2 && bare.front() == '[' && bare.back() == ']')
    bare = bare.substr(1, bare.size() - 2);
  return ::inet_pton(AF_INET6, bare.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

std::optional<std::string> exposure_warning(const ServeOptions& o) {
  if (is_loopback(o.bind) || o.token) return std::nullopt;
  return "--insecure: serving " + o.bind +
         " without a token; anyone who can reach it can submit, cancel and delete jobs";
}

void add_serve_flags(CLI::App& serve, ServeFlags& f) {
  const std::string about =
      "Runs the ALA daemon: takes training jobs over HTTP/JSON (docs/api.md, docs/openapi.yaml),\n"
      "queues them in SQLite, runs them on a pool of workers, and serves their statistics, event\n"
      "streams and best genomes. Environment variables are in brackets; flags win over them.";
  serve.description("run the daemon: HTTP/JSON API, job queue in SQLite, web dashboard");
  // As before CLI11: an option given twice takes its last value (a script can append one).
  serve.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  auto text = [&](const char* name, std::optional<std::string>& into, const char* type,
                  const char* help) {
    serve
        .add_option_function<std::string>(
            name, [&into](const std::string& v) { into = v; }, help)
        ->type_name(type);
  };
  text("--db", f.db, "PATH|URL",
       "SQLite database, created if missing, or a postgresql:// URL: the\n"
       "PostgreSQL store, shared by any number of nodes [ALA_DB] (default ./ala.db)");
  text("--bind", f.bind, "ADDR", "address to listen on [ALA_BIND] (default 127.0.0.1)");
  text("--port", f.port, "N", "port, 0 for any free one [ALA_PORT] (default 8080)");
  text("--threads", f.threads, "N",
       "runs computed at once [ALA_THREADS or ALA_WORKERS] (default: one per core)");
  // The old name, kept working; hidden from the help (an empty group).
  serve
      .add_option_function<std::string>(
          "--workers", [&f](const std::string& v) { f.workers = v; }, "the same as --threads")
      ->group("");
  text("--web", f.web, "DIR", "dashboard files served at / [ALA_WEB]");
  text("--token-file", f.token_file, "F",
       "file holding the API token [ALA_TOKEN holds the token itself];\n"
       "with a token, every /api/ route and /metrics need \"Authorization: Bearer TOKEN\"");
  serve.add_flag("--insecure", f.insecure, "allow a non-loopback --bind without a token");
  text("--checkpoint-every", f.checkpoint_every, "N",
       "generations between checkpoints of a run (default 5)");
  text("--checkpoint-seconds", f.checkpoint_seconds, "S",
       "and at least S seconds between them (default 2; 0: generations only)");
  text("--max-streams", f.max_streams, "N", "event streams open at once (default 32)");
  text("--request-timeout", f.request_timeout, "S",
       "seconds a request may take to arrive whole, head and body, from its\n"
       "first byte (default 10; a slower one gets 408 and is closed)");
  text("--max-study-jobs", f.max_study_jobs, "N",
       "the most jobs one study may make (default 1000)");
  text("--max-study-runs", f.max_study_runs, "N",
       "the most runs one study may make (default 10000)");
  text("--lease-ms", f.lease_ms, "N",
       "PostgreSQL: how long this node keeps its runs without renewing them\n"
       "[ALA_LEASE_MS] (default 30000)");
  text("--renew-ms", f.renew_ms, "N",
       "PostgreSQL: how often it renews them, less than the lease\n"
       "[ALA_RENEW_MS] (default 10000)");
  text("--log-level", f.log_level, "LEVEL",
       "trace, debug, info, warn, error, critical, off (default info) [ALA_LOG_LEVEL];\n"
       "debug adds an access log line per request");
  text("--log-format", f.log_format, "FORMAT",
       "text or json (one JSON object per line) (default text) [ALA_LOG_FORMAT]");
  serve.add_flag("-q,--quiet", f.quiet, "log warnings and errors only (--log-level warn)");
  serve.footer(
      about +
      "\n\nexit codes: 0 after a clean stop (SIGTERM or SIGINT), 2 bad input (a flag, or a\n"
      "database that is not a usable ALA database), 1 any other failure.");
}

namespace {

// A standalone parser for `alad serve`, named so that its help reads "usage: alad serve".
std::unique_ptr<CLI::App> serve_app(ServeFlags& flags) {
  auto app = std::make_unique<CLI::App>("", "alad serve");
  app->get_formatter()->label("Usage", "usage");
  app->get_formatter()->column_width(26);
  add_serve_flags(*app, flags);
  return app;
}

}  // namespace

std::string serve_usage() {
  ServeFlags flags;
  return serve_app(flags)->help();
}

ServeOptions resolve_serve_options(const ServeFlags& f, const Getenv& getenv) {
  ServeOptions o;
  const unsigned cores = std::thread::hardware_concurrency();
  o.workers = cores == 0 ? 1 : int(cores);
  auto env = [&](const char* name) -> std::optional<std::string> {
    const char* v = getenv(name);
    if (v && *v) return std::string(v);
    return std::nullopt;
  };
  if (auto v = env("ALA_DB")) o.db = *v;
  if (auto v = env("ALA_BIND")) o.bind = *v;
  if (auto v = env("ALA_PORT")) o.port = parse_int("ALA_PORT", *v, 0, 65535);
  if (auto v = env("ALA_WORKERS")) o.workers = parse_int("ALA_WORKERS", *v, 1, 1024);
  if (auto v = env("ALA_THREADS")) o.workers = parse_int("ALA_THREADS", *v, 1, 1024);
  if (auto v = env("ALA_WEB")) o.web = *v;
  if (auto v = env("ALA_TOKEN")) o.token = checked_token("ALA_TOKEN", *v);
  if (auto v = env("ALA_LEASE_MS")) o.lease_ms = parse_int("ALA_LEASE_MS", *v, 100, 86400000);
  if (auto v = env("ALA_RENEW_MS")) o.renew_ms = parse_int("ALA_RENEW_MS", *v, 10, 86400000);
  auto check_level = [](const std::string& from, const std::string& level) {
    if (std::find(kLogLevels.begin(), kLogLevels.end(), level) == kLogLevels.end())
      throw UsageError(from +
                       ": must be one of trace, debug, info, warn, error, "
                       "critical, off (got \"" +
                       level + "\")");
  };
  auto check_format = [](const std::string& from, const std::string& format) {
    if (format != "text" && format != "json")
      throw UsageError(from + ": must be text or json (got \"" + format + "\")");
  };
  if (auto v = env("ALA_LOG_LEVEL")) {
    check_level("ALA_LOG_LEVEL", *v);
    o.log_level = *v;
  }
  if (auto v = env("ALA_LOG_FORMAT")) {
    check_format("ALA_LOG_FORMAT", *v);
    o.log_format = *v;
  }

  if (f.db) {
    o.db = *f.db;
    if (o.db.empty()) throw UsageError("--db: needs a path");
  }
  if (f.bind) {
    o.bind = *f.bind;
    if (o.bind.empty()) throw UsageError("--bind: needs an address");
  }
  if (f.port) o.port = parse_int("--port", *f.port, 0, 65535);
  if (f.workers) o.workers = parse_int("--workers", *f.workers, 1, 1024);
  if (f.threads) o.workers = parse_int("--threads", *f.threads, 1, 1024);
  if (f.web) o.web = *f.web;
  if (f.token_file) {
    const std::string& path = *f.token_file;
    std::ifstream in(path);
    if (!in) throw UsageError("--token-file: cannot read " + path);
    std::ostringstream text;
    text << in.rdbuf();
    o.token = checked_token("--token-file " + path, text.str());
  }
  o.insecure = f.insecure;
  if (f.checkpoint_every)
    o.checkpoint_every = parse_int("--checkpoint-every", *f.checkpoint_every, 1, 1000000);
  if (f.checkpoint_seconds)
    o.checkpoint_seconds = parse_int("--checkpoint-seconds", *f.checkpoint_seconds, 0, 86400);
  if (f.max_streams) o.max_streams = parse_int("--max-streams", *f.max_streams, 1, 1000);
  if (f.request_timeout)
    o.request_timeout = parse_int("--request-timeout", *f.request_timeout, 1, 3600);
  if (f.max_study_jobs)
    o.max_study_jobs = parse_int("--max-study-jobs", *f.max_study_jobs, 1, 1000000);
  if (f.max_study_runs)
    o.max_study_runs = parse_int("--max-study-runs", *f.max_study_runs, 1, 100000000);
  if (f.lease_ms) o.lease_ms = parse_int("--lease-ms", *f.lease_ms, 100, 86400000);
  if (f.renew_ms) o.renew_ms = parse_int("--renew-ms", *f.renew_ms, 10, 86400000);
  if (o.renew_ms >= o.lease_ms)
    throw UsageError("--renew-ms: must be less than --lease-ms (" + std::to_string(o.lease_ms) +
                     "), or the lease expires before it is renewed (got " +
                     std::to_string(o.renew_ms) + ")");
  if (f.quiet) o.log_level = "warn";
  if (f.log_level) {
    check_level("--log-level", *f.log_level);
    o.log_level = *f.log_level;
  }
  if (f.log_format) {
    check_format("--log-format", *f.log_format);
    o.log_format = *f.log_format;
  }
  if (!is_loopback(o.bind) && !o.token && !o.insecure)
    throw UsageError("--bind " + o.bind +
                     ": refusing a non-loopback address without a token (give --token-file or "
                     "ALA_TOKEN, or --insecure)");
  return o;
}

ServeOptions parse_serve_options(const std::vector<std::string>& args, const Getenv& getenv) {
  ServeFlags flags;
  auto app = serve_app(flags);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them backwards
  try {
    app->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    ServeOptions o;
    o.help = true;
    return o;
  } catch (const CLI::ExtrasError&) {
    // CLI11 lists what it did not expect backwards: name the first one.
    const std::vector<std::string> extra = app->remaining();
    const std::string first = extra.empty() ? std::string("?") : extra.front();
    throw UsageError(first + ": unknown " + (first.starts_with("-") ? "option" : "argument") +
                     " (see alad serve --help)");
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  return resolve_serve_options(flags, getenv);
}

}  // namespace ala::daemon

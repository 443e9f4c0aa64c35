#include "daemon/serve_options.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>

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

const std::vector<std::string> kLogLevels = {"trace", "debug", "info", "warn",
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

std::string serve_usage() {
  return R"(usage: alad serve [options]

Runs the ALA daemon: takes training jobs over HTTP/JSON (see docs/api.md), queues them in SQLite,
runs them on a pool of workers, and serves their statistics, event streams and best genomes.

options (environment variables in brackets; flags win):
  --db PATH|URL          SQLite database, created if missing, or a postgresql:// URL: the
                         PostgreSQL store, shared by any number of nodes [ALA_DB]
                         (default ./ala.db)
  --bind ADDR            address to listen on [ALA_BIND] (default 127.0.0.1)
  --port N               port, 0 for any free one [ALA_PORT] (default 8080)
  --workers N            runs computed at once [ALA_WORKERS] (default: one per core)
  --web DIR              dashboard files served at / [ALA_WEB]
  --token-file F         file holding the API token [ALA_TOKEN holds the token itself];
                         with a token every /api/ route needs "Authorization: Bearer TOKEN"
  --insecure             allow a non-loopback --bind without a token
  --checkpoint-every N   generations between checkpoints of a run (default 5)
  --checkpoint-seconds S and at least S seconds between them (default 2; 0: generations only)
  --max-streams N        event streams open at once (default 32)
  --request-timeout S    seconds a request may take to arrive whole, head and body, from its
                         first byte (default 10; a slower one gets 408 and is closed)
  --max-study-jobs N     the most jobs one study may make (default 1000)
  --max-study-runs N     the most runs one study may make (default 10000)
  --lease-ms N           PostgreSQL: how long this node keeps its runs without renewing them
                         [ALA_LEASE_MS] (default 30000)
  --renew-ms N           PostgreSQL: how often it renews them, less than the lease
                         [ALA_RENEW_MS] (default 10000)
  --log-level LEVEL      trace, debug, info, warn, error, critical, off (default info)
  --help                 this text

exit codes: 0 after a clean stop (SIGTERM or SIGINT), 2 bad input (a flag, or a database that
is not a usable ALA database), 1 any other failure.
)";
}

ServeOptions parse_serve_options(const std::vector<std::string>& args, const Getenv& getenv) {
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
  if (auto v = env("ALA_WEB")) o.web = *v;
  if (auto v = env("ALA_TOKEN")) o.token = checked_token("ALA_TOKEN", *v);
  if (auto v = env("ALA_LEASE_MS")) o.lease_ms = parse_int("ALA_LEASE_MS", *v, 100, 86400000);
  if (auto v = env("ALA_RENEW_MS")) o.renew_ms = parse_int("ALA_RENEW_MS", *v, 10, 86400000);

  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> inline_value;
    if (auto eq = flag.find('='); flag.starts_with("--") && eq != std::string::npos) {
      inline_value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw UsageError(flag + ": needs a value");
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      o.help = true;
    } else if (flag == "--db") {
      o.db = value();
      if (o.db.empty()) throw UsageError("--db: needs a path");
    } else if (flag == "--bind") {
      o.bind = value();
      if (o.bind.empty()) throw UsageError("--bind: needs an address");
    } else if (flag == "--port") {
      o.port = parse_int("--port", value(), 0, 65535);
    } else if (flag == "--workers") {
      o.workers = parse_int("--workers", value(), 1, 1024);
    } else if (flag == "--web") {
      o.web = value();
    } else if (flag == "--token-file") {
      const std::string path = value();
      std::ifstream in(path);
      if (!in) throw UsageError("--token-file: cannot read " + path);
      std::ostringstream text;
      text << in.rdbuf();
      o.token = checked_token("--token-file " + path, text.str());
    } else if (flag == "--insecure") {
      o.insecure = true;
    } else if (flag == "--checkpoint-every") {
      o.checkpoint_every = parse_int("--checkpoint-every", value(), 1, 1000000);
    } else if (flag == "--checkpoint-seconds") {
      o.checkpoint_seconds = parse_int("--checkpoint-seconds", value(), 0, 86400);
    } else if (flag == "--max-streams") {
      o.max_streams = parse_int("--max-streams", value(), 1, 1000);
    } else if (flag == "--request-timeout") {
      o.request_timeout = parse_int("--request-timeout", value(), 1, 3600);
    } else if (flag == "--max-study-jobs") {
      o.max_study_jobs = parse_int("--max-study-jobs", value(), 1, 1000000);
    } else if (flag == "--max-study-runs") {
      o.max_study_runs = parse_int("--max-study-runs", value(), 1, 100000000);
    } else if (flag == "--lease-ms") {
      o.lease_ms = parse_int("--lease-ms", value(), 100, 86400000);
    } else if (flag == "--renew-ms") {
      o.renew_ms = parse_int("--renew-ms", value(), 10, 86400000);
    } else if (flag == "--log-level") {
      o.log_level = value();
      if (std::find(kLogLevels.begin(), kLogLevels.end(), o.log_level) == kLogLevels.end())
        throw UsageError("--log-level: must be one of trace, debug, info, warn, error, "
                         "critical, off (got \"" + o.log_level + "\")");
    } else {
      throw UsageError(flag + ": unknown option (see alad serve --help)");
    }
  }
  if (o.renew_ms >= o.lease_ms)
    throw UsageError("--renew-ms: must be less than --lease-ms (" + std::to_string(o.lease_ms) +
                     "), or the lease expires before it is renewed (got " +
                     std::to_string(o.renew_ms) + ")");
  if (!o.help && !is_loopback(o.bind) && !o.token && !o.insecure)
    throw UsageError("--bind " + o.bind +
                     ": refusing a non-loopback address without a token (give --token-file or "
                     "ALA_TOKEN, or --insecure)");
  return o;
}

}  // namespace ala::daemon

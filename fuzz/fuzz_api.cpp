// Fuzzes the whole API behind the transport (Api::handle) with requests as the transport hands
// them over: routing, ids in paths, query members, headers (Authorization, Idempotency-Key,
// If-None-Match, Last-Event-ID), bodies (jobs, studies, genomes, evaluations), over a real
// SQLite store in a temporary folder and a scheduler without workers (jobs stay queued).
//
// Input: "METHOD TARGET\n", header lines "Name: value\n", an empty line, then the body. The
// target's query is split at '&' and '=' (the transport has decoded it already). A request
// with an Authorization header goes to an Api that needs the token "t"; the rest to one
// without. Every 1000 inputs the store starts afresh, so that it stays small.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/http/api.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "temp_dir.hpp"

using namespace ala::daemon;

namespace {

ApiOptions options(std::optional<std::string> token) {
  ApiOptions o;
  o.token = std::move(token);
  o.max_streams = 4;
  o.cancel_wait = std::chrono::milliseconds(0);
  o.events.poll = std::chrono::milliseconds(1);
  o.events.keepalive = std::chrono::milliseconds(1);  // so that a stream writes, and stops, at once
  return o;
}

// One daemon without transport or workers.
struct Daemon {
  testing::TempDir dir;
  std::string path = dir.file("fuzz.db");
  EventHub hub;
  Metrics metrics;
  SqliteStore store{(prepare_database(path), path)};
  Scheduler scheduler{store, hub, metrics, SchedulerOptions{0}};
  StaticFiles web{std::nullopt};
  Api open{store, scheduler, hub, metrics, web, options(std::nullopt)};
  Api guarded{store, scheduler, hub, metrics, web, options("t")};
  Daemon() {
    open.set_readiness(Readiness::ready);
    guarded.set_readiness(Readiness::ready);
  }
};

std::string_view line(std::string_view& rest) {
  const auto at = rest.find('\n');
  const std::string_view l = rest.substr(0, at);
  rest = at == std::string_view::npos ? std::string_view() : rest.substr(at + 1);
  return l;
}

HttpRequest request_of(std::string_view rest) {
  HttpRequest r;
  const std::string_view first = line(rest);
  const auto sp = first.find(' ');
  r.method = std::string(first.substr(0, sp));
  std::string_view target = sp == std::string_view::npos ? "" : first.substr(sp + 1);
  const auto q = target.find('?');
  r.path = std::string(target.substr(0, q));
  std::string_view query = q == std::string_view::npos ? "" : target.substr(q + 1);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view member = query.substr(0, amp);
    const auto eq = member.find('=');
    r.query.emplace_back(std::string(member.substr(0, eq)),
                         eq == std::string_view::npos ? "" : std::string(member.substr(eq + 1)));
    query = amp == std::string_view::npos ? "" : query.substr(amp + 1);
  }
  while (!rest.empty()) {
    const std::string_view h = line(rest);
    if (h.empty()) break;
    const auto colon = h.find(':');
    std::string_view value = colon == std::string_view::npos ? "" : h.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    r.headers.emplace_back(std::string(h.substr(0, colon)), std::string(value));
  }
  r.body = std::string(rest);
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::unique_ptr<Daemon> daemon;
  static int inputs = 0;
  if (!daemon || ++inputs % 1000 == 0) {
    daemon.reset();
    daemon = std::make_unique<Daemon>();
  }
  const HttpRequest r = request_of(std::string_view(reinterpret_cast<const char*>(data), size));
  // The ceiling search may take minutes by design (its own lane and limits): not a parser.
  if (r.path.find("/ceiling") != std::string::npos) return 0;
  Api& api = r.header("Authorization") ? daemon->guarded : daemon->open;
  const HttpResponse response = api.handle(r);
  if (response.status < 100 || response.status > 599) std::abort();
  // A stream is started and left at once, as by a client that goes away.
  if (response.stream) response.stream([](std::string_view) { return false; });
  return 0;
}

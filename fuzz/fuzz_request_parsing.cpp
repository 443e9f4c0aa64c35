// Fuzzes the API's strict readers of what a request carries (request_parsing.hpp): integers and
// ids in paths and queries, known query members, the Idempotency-Key header, JSON bodies (depth,
// duplicate keys, ranges, NUL) and shown(). The input is split at the first NUL bytes: a query
// string ("a=1&b=2"), a header value, and the body.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/http/api_error.hpp"
#include "daemon/http/request_parsing.hpp"

using namespace ala::daemon;

namespace {

// The next part of `rest` up to a NUL byte (or all of it).
std::string_view take(std::string_view& rest) {
  const auto at = rest.find('\0');
  const std::string_view part = rest.substr(0, at);
  rest = at == std::string_view::npos ? std::string_view() : rest.substr(at + 1);
  return part;
}

std::vector<std::pair<std::string, std::string>> split_query(std::string_view q) {
  std::vector<std::pair<std::string, std::string>> out;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const std::string_view member = q.substr(0, amp);
    const auto eq = member.find('=');
    out.emplace_back(std::string(member.substr(0, eq)),
                     eq == std::string_view::npos ? "" : std::string(member.substr(eq + 1)));
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const std::string_view query = take(rest);
  const std::string_view header = take(rest);
  const std::string_view body = rest;

  // Integers: what is accepted prints back as itself.
  if (const auto n = parse_integer(query, 0, kMaxId); n && std::to_string(*n) != query)
    std::abort();
  (void)json_depth(body);
  (void)shown(body);

  HttpRequest r;
  r.method = "POST";
  r.path = "/api/v1/jobs";
  r.query = split_query(query);
  r.headers = {{"Content-Type", std::string(header.empty() ? "application/json" : header)},
               {"Idempotency-Key", std::string(header)},
               {"Last-Event-ID", std::string(header)}};
  r.body = std::string(body);
  auto attempt = [](auto&& f) {
    try {
      f();
    } catch (const ApiError&) {
    }
  };
  attempt([&] { (void)job_id_param({std::string(header)}); });
  attempt([&] { (void)int_param(r, "limit", 1, 1000); });
  attempt([&] { (void)int_param(r, "after", 0, kMaxId); });
  attempt([&] { require_known_params(r, {"limit", "after", "status"}); });
  attempt([&] { (void)idempotency_key(r); });
  attempt([&] { require_json_if_body(r); });
  attempt([&] { (void)parse_body(r, 16); });
  return 0;
}

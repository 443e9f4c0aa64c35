#include "daemon/http/etag.hpp"

#include <cstdint>
#include <cstdio>

namespace ala::daemon {

std::string etag_of(std::string_view body) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : body) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char text[24];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(h));
  return text;
}

bool etag_matches(std::string_view list, std::string_view etag) {
  std::size_t at = 0;
  while (at < list.size()) {
    std::size_t end = list.find(',', at);
    if (end == std::string_view::npos) end = list.size();
    std::string_view tag = list.substr(at, end - at);
    while (!tag.empty() && (tag.front() == ' ' || tag.front() == '\t')) tag.remove_prefix(1);
    while (!tag.empty() && (tag.back() == ' ' || tag.back() == '\t')) tag.remove_suffix(1);
    if (tag == "*") return true;
    if (tag.starts_with("W/")) tag.remove_prefix(2);  // weak comparison
    if (tag == etag) return true;
    at = end + 1;
  }
  return false;
}

HttpResponse with_etag(const HttpRequest& request, HttpResponse r) {
  if (r.status != 200) return r;
  const std::string tag = etag_of(r.body);
  r.headers.emplace_back("ETag", tag);
  r.headers.emplace_back("Cache-Control", "no-cache");
  if (const auto condition = request.header("If-None-Match");
      condition && etag_matches(*condition, tag)) {
    r.status = 304;
    r.body.clear();
    r.content_type.clear();
  }
  return r;
}

}  // namespace ala::daemon

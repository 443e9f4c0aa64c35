#include "daemon/http/router.hpp"

namespace ala::daemon {

void Router::add(std::string method, std::string pattern, Access access, RouteHandler handler) {
  routes_.push_back({std::move(method), std::move(pattern), access, std::move(handler)});
}

Router::Match Router::match(const HttpRequest& request) const {
  const std::string method = request.method == "HEAD" ? "GET" : request.method;
  Match m;
  RouteParams params;
  for (const Route& r : routes_) {
    if (!match_pattern(r.pattern, request.path, params)) continue;
    if (!m.same_path) m.same_path = &r;
    if (method == r.method) {
      m.route = &r;
      m.params = std::move(params);
      return m;
    }
    // HEAD is answered wherever GET is, so Allow lists it beside GET.
    const std::string methods = r.method == "GET" ? "GET, HEAD" : r.method;
    m.allowed += m.allowed.empty() ? methods : ", " + methods;
  }
  return m;
}

bool match_pattern(std::string_view pattern, std::string_view path, RouteParams& params) {
  params.clear();
  while (!pattern.empty() || !path.empty()) {
    if (pattern.empty() || path.empty() || pattern.front() != '/' || path.front() != '/')
      return false;
    pattern.remove_prefix(1);
    path.remove_prefix(1);
    const std::string_view p = pattern.substr(0, pattern.find('/'));
    const std::string_view s = path.substr(0, path.find('/'));
    if (p.size() > 1 && p.front() == '{') {
      if (s.empty()) return false;
      params.emplace_back(s);
    } else if (p != s) {
      return false;
    }
    pattern.remove_prefix(p.size());
    path.remove_prefix(s.size());
  }
  return true;
}

}  // namespace ala::daemon

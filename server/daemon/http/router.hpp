// Router holds the API's routes, registered by resource (routes.hpp), and matches a request
// against them once: a route is a method and a pattern of literal segments and {placeholders};
// a path that matches some route but not its method is told which methods it allows.
// Built once at start-up, then only read: thread-safe for matching.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/http/http_message.hpp"

namespace ala::daemon {

// The {placeholders} of a route, in order.
using RouteParams = std::vector<std::string>;
using RouteHandler = std::function<HttpResponse(const HttpRequest&, const RouteParams&)>;

// Who may call a route.
enum class Access {
  open,            // anyone (health checks)
  token,           // the bearer token, in the Authorization header
  token_or_query,  // the token in the header or in ?token= (EventSource sends no headers)
};

struct Route {
  std::string method;   // GET, POST, DELETE
  std::string pattern;  // "/api/v1/jobs/{id}"; also the route's name in metrics and logs
  Access access = Access::token;
  RouteHandler handler;
};

class Router {
 public:
  void add(std::string method, std::string pattern, Access access, RouteHandler handler);

  struct Match {
    const Route* route = nullptr;      // null: no route has this method and path
    const Route* same_path = nullptr;  // the first route whose pattern matched, any method
    RouteParams params;
    std::string allowed;  // the methods of the routes whose pattern matched, "GET, POST"
    bool path_known() const { return route || !allowed.empty(); }
  };
  // HEAD is matched as GET.
  Match match(const HttpRequest& request) const;

 private:
  std::vector<Route> routes_;
};

// Matches `path` against a pattern, collecting the placeholders' segments.
bool match_pattern(std::string_view pattern, std::string_view path, RouteParams& params);

}  // namespace ala::daemon

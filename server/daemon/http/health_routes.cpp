// Health and metrics, outside /api: /livez (the process answers), /readyz (it takes work: not
// while starting, stopping, or while the database cannot be written or, PostgreSQL, reached) and
// /metrics (Prometheus text; needs the token when one is set).
#include "daemon/http/api_error.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"

namespace ala::daemon {

void add_health_routes(Router& router, ApiContext& api) {
  router.add("GET", "/livez", Access::open, [](const HttpRequest&, const RouteParams&) {
    return json_response(200, {{"status", "alive"}});
  });
  router.add("GET", "/readyz", Access::open, [&api](const HttpRequest&, const RouteParams&) {
    const Readiness state = api.readiness.load();
    if (state != Readiness::ready)
      return error_response(
          {ErrorCode::not_ready, state == Readiness::starting ? "starting" : "stopping"});
    if (api.options.health)
      if (auto problem = api.options.health->problem())
        return error_response({ErrorCode::not_ready, *problem});
    if (auto outage = api.store.outage()) return error_response({ErrorCode::not_ready, *outage});
    return json_response(200, {{"status", "ready"}});
  });
  router.add("GET", "/metrics", Access::token, [&api](const HttpRequest&, const RouteParams&) {
    HttpResponse r;
    r.content_type = "text/plain; version=0.0.4";
    r.body = api.metrics.render(api.store.counts(), api.scheduler.runs_active());
    return r;
  });
}

}  // namespace ala::daemon

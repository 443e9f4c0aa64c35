// The API's description of itself: GET /api/v1/openapi.json answers docs/openapi.yaml, embedded
// as JSON at build time (server/openapi). A route like any other under /api/: a set token guards
// it.
#include "daemon/http/routes.hpp"
#include "openapi/openapi_document.hpp"

namespace ala::daemon {

void add_meta_routes(Router& router, ApiContext&) {
  router.add("GET", "/api/v1/openapi.json", Access::token,
             [](const HttpRequest&, const RouteParams&) {
               HttpResponse r;
               r.body = std::string(openapi::document_json());
               return r;  // 200, application/json
             });
}

}  // namespace ala::daemon

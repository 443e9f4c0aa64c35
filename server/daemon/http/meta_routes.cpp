// The API's description of itself: GET /api/v1/openapi.json answers docs/openapi.yaml, embedded
// as JSON at build time (server/openapi); GET /api/v1/version the version and git commit alad
// was built from. Routes like any other under /api/: a set token guards them.
#include "ala_version.hpp"
#include "daemon/http/etag.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"
#include "openapi/openapi_document.hpp"

namespace ala::daemon {

void add_meta_routes(Router& router, ApiContext&) {
  router.add("GET", "/api/v1/openapi.json", Access::token,
             [](const HttpRequest& request, const RouteParams&) {
               HttpResponse r;
               r.body = std::string(openapi::document_json());
               return with_etag(request, r);  // 200, application/json; or 304
             });
  router.add("GET", "/api/v1/version", Access::token, [](const HttpRequest&, const RouteParams&) {
    return json_response(200, {{"version", kVersion}, {"commit", kGitCommit}});
  });
}

}  // namespace ala::daemon

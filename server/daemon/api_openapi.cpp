// GET /api/v1/openapi.json: the API's own description (docs/openapi.yaml, embedded as JSON at
// build time by server/openapi). A route like any other under /api/: a set token guards it.
#include "daemon/api.hpp"
#include "openapi/openapi_document.hpp"

namespace ala::daemon {

HttpResponse Api::get_openapi(const HttpRequest&, const Params&) {
  HttpResponse r;
  r.body = std::string(openapi::document_json());
  return r;  // 200, application/json
}

}  // namespace ala::daemon

// The daemon's OpenAPI description (docs/openapi.yaml), compiled into the binary as compact JSON
// by yaml_to_json.py at build time, so that alad serves exactly the contract it was built with.
// Thread-safe: a constant.
#pragma once

#include <string_view>

namespace ala::openapi {

std::string_view document_json();

}  // namespace ala::openapi

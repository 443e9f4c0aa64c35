// JSON form of a life record (SPEC section 11).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "ala/life.hpp"

namespace ala {

nlohmann::json to_json(const LifeRecord& r);

}  // namespace ala

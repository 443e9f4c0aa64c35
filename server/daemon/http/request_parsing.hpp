// The strict readers of what a request carries: ids and integers in paths and query strings, JSON
// bodies (type, depth, shape), and the core's parsers wrapped so that their InputError becomes
// the API's error naming the field. Each throws ApiError (api_error.hpp). Pure functions:
// thread-safe.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "daemon/http/api_error.hpp"
#include "daemon/http/http_message.hpp"

namespace ala::daemon {

// Largest id accepted in a path or query: 18 digits, so that it fits an int64.
inline constexpr std::int64_t kMaxId = 999'999'999'999'999'999;

// Strict parser for ids and integers: ASCII digits only, no sign, no leading zeros, within
// [min, max].
std::optional<std::int64_t> parse_integer(std::string_view s, std::int64_t min, std::int64_t max);
// The deepest nesting of arrays and objects in a JSON text (strings are skipped correctly).
int json_depth(std::string_view text);
// Constant-time comparison (the time depends only on the lengths).
bool secure_equals(std::string_view a, std::string_view b);
// What the client sent, quoted for a message: at most 40 characters, control characters hidden.
std::string shown(std::string_view s);

// The job id of a route's first {placeholder}; invalid_id if it is not a positive integer.
std::int64_t job_id_param(const std::vector<std::string>& params);
// The query parameter `name` as an integer in [min, max], if present; invalid_parameter if not.
std::optional<std::int64_t> int_param(const HttpRequest& r, const char* name, std::int64_t min,
                                      std::int64_t max);
// Refuses a query parameter not in `known` (invalid_parameter naming it), so that a misspelt
// filter (`?stauts=failed`) is an error rather than ignored.
void require_known_params(const HttpRequest& r, std::initializer_list<std::string_view> known);
// The body as a JSON object: Content-Type application/json, at most `max_depth` levels deep, no
// key twice in one object, no number outside a double's range, no NUL in a string (each refused
// as invalid_json naming its path, e.g. "worlds[1].layout[0]").
nlohmann::json parse_body(const HttpRequest& r, int max_depth);
// For routes that take no body: one that is sent anyway must still say application/json (415).
void require_json_if_body(const HttpRequest& r);

// The Idempotency-Key header, if sent: 1 to kMaxIdempotencyKey visible ASCII characters.
inline constexpr std::size_t kMaxIdempotencyKey = 200;
std::optional<std::string> idempotency_key(const HttpRequest& r);

// Runs a core parser, turning its InputError into the API's error `code`, the field placed
// under `prefix` ("config" gives "config.ga.population").
template <class F>
auto parse_with(ErrorCode code, const std::string& prefix, F&& parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    std::string field = e.field();
    std::string message = e.what();
    if (!prefix.empty()) {
      field = field.empty() ? prefix : prefix + "." + field;
      message = prefix + (e.field().empty() ? ": " : ".") + message;
    }
    raise(code, message, field);
  } catch (const nlohmann::json::exception& e) {
    raise(code, (prefix.empty() ? std::string() : prefix + ": ") + e.what(), prefix);
  }
}

}  // namespace ala::daemon

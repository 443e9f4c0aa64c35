#include "daemon/http/request_parsing.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

namespace ala::daemon {

std::optional<std::int64_t> parse_integer(std::string_view s, std::int64_t min, std::int64_t max) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  if (s.size() > 1 && s.front() == '0') return std::nullopt;
  std::int64_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < min || v > max) return std::nullopt;
  return v;
}

int json_depth(std::string_view text) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  bool escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

bool secure_equals(std::string_view a, std::string_view b) {
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

std::string shown(std::string_view s) {
  constexpr std::size_t kShown = 40;
  std::string shown(s.substr(0, kShown));
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "\"" + shown + (s.size() > kShown ? "...\"" : "\"");
}

std::int64_t job_id_param(const std::vector<std::string>& params) {
  auto id = parse_integer(params.at(0), 1, kMaxId);
  if (!id)
    raise(ErrorCode::invalid_id, "id: must be a positive integer (got " + shown(params.at(0)) + ")",
          "id");
  return *id;
}

std::optional<std::int64_t> int_param(const HttpRequest& r, const char* name, std::int64_t min,
                                      std::int64_t max) {
  auto value = r.param(name);
  if (!value) return std::nullopt;
  auto n = parse_integer(*value, min, max);
  if (!n)
    raise(ErrorCode::invalid_parameter,
          std::string(name) + ": must be an integer between " + std::to_string(min) + " and " +
              std::to_string(max) + " (got " + shown(*value) + ")",
          name);
  return n;
}

namespace {

void require_json_body(const HttpRequest& r) {
  const auto type = r.header("Content-Type");
  const std::string_view expected = "application/json";
  if (!type || type->size() < expected.size() ||
      !iequals(std::string_view(*type).substr(0, expected.size()), expected) ||
      (type->size() > expected.size() && (*type)[expected.size()] != ';' &&
       (*type)[expected.size()] != ' '))
    raise(ErrorCode::unsupported_media_type,
          "Content-Type must be application/json (got " + shown(type.value_or("none")) + ")",
          "Content-Type");
}

// What nlohmann::json::parse lets pass and a body must not hold, found in one SAX pass before
// the DOM is built: a key given twice in one object (the parser keeps the last, silently), a
// number too small or too large for a double (1e-400 would be taken as 0, 1e400 as infinity),
// and NUL in a string (no field means it, and PostgreSQL cannot store it). The field of the
// first offence is named as a path: "ga.population", "worlds[2].layout[0]".
class StrictJson : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::optional<ApiError> error;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t v, const string_t& text) override {
    if (!value()) return false;
    const bool nonzero_digits =
        text.substr(0, text.find_first_of("eE")).find_first_of("123456789") != string_t::npos;
    if (!std::isfinite(v) || (v == 0 && nonzero_digits))
      return fail(path() + ": " + shown(text) + " is outside the range of a double");
    return true;
  }
  bool binary(binary_t&) override { return value(); }
  bool string(string_t& s) override {
    if (!value()) return false;
    return no_nul(s, path());
  }
  bool start_object(std::size_t) override {
    if (!value()) return false;
    frames_.push_back({});
    return true;
  }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!no_nul(k, path())) return false;
    if (!f.keys.insert(k).second) return fail(path() + ": the key is given twice in one object");
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    if (!value()) return false;
    frames_.push_back({});
    frames_.back().array = true;
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // json::parse says what is wrong, after this pass
  }

 private:
  struct Frame {
    bool array = false;
    long index = -1;
    std::string key;
    std::set<std::string> keys;
  };

  // Every value: its place in an enclosing array.
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array) {
        p += '[';
        p += std::to_string(f.index);
        p += ']';
      } else {
        if (!p.empty()) p += '.';
        p += f.key;
      }
    }
    return p.empty() ? "(body)" : p;
  }
  bool no_nul(const std::string& s, const std::string& where) {
    if (s.find('\0') == std::string::npos) return true;
    return fail(where + ": holds NUL (\\u0000)");
  }
  bool fail(std::string message) {
    const std::string field = message.substr(0, message.find(": "));
    error = ApiError(ErrorCode::invalid_json, std::move(message), field == "(body)" ? "" : field);
    return false;
  }

  std::vector<Frame> frames_;
};

}  // namespace

void require_known_params(const HttpRequest& r, std::initializer_list<std::string_view> known) {
  for (const auto& [name, value] : r.query) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string expected;
    for (std::string_view k : known) expected += (expected.empty() ? "" : ", ") + std::string(k);
    raise(ErrorCode::invalid_parameter,
          shown(name) + ": not a query parameter of this route (expected " + expected + ")", name);
  }
}

void require_json_if_body(const HttpRequest& r) {
  if (!r.body.empty() || r.header("Content-Type")) require_json_body(r);
}

nlohmann::json parse_body(const HttpRequest& r, int max_depth) {
  require_json_body(r);
  if (r.body.empty()) raise(ErrorCode::invalid_json, "the request body is empty");
  if (json_depth(r.body) > max_depth)
    raise(ErrorCode::invalid_json,
          "the request body nests deeper than " + std::to_string(max_depth) + " levels");
  StrictJson strict;
  nlohmann::json::sax_parse(r.body, &strict);
  if (strict.error) throw *strict.error;
  nlohmann::json body;
  try {
    body = nlohmann::json::parse(r.body);
  } catch (const nlohmann::json::exception& e) {
    raise(ErrorCode::invalid_json, std::string("the request body is not valid JSON: ") + e.what());
  }
  if (!body.is_object()) raise(ErrorCode::invalid_json, "the request body must be a JSON object");
  return body;
}

// Shared by the routes that create (jobs, studies).
std::optional<std::string> idempotency_key(const HttpRequest& request) {
  std::optional<std::string> key = request.header("Idempotency-Key");
  if (key) {
    const bool printable =
        std::all_of(key->begin(), key->end(), [](char c) { return c >= 0x21 && c <= 0x7e; });
    if (key->empty() || key->size() > kMaxIdempotencyKey || !printable)
      raise(ErrorCode::invalid_parameter,
            "Idempotency-Key: must be 1 to " + std::to_string(kMaxIdempotencyKey) +
                " visible ASCII characters",
            "Idempotency-Key");
  }
  return key;
}

}  // namespace ala::daemon

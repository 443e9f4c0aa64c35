#include "daemon/http/request_parsing.hpp"

#include <algorithm>
#include <charconv>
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
  if (!id) raise(ErrorCode::invalid_id, "id: must be a positive integer (got " +
                                            shown(params.at(0)) + ")", "id");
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

}  // namespace

void require_known_params(const HttpRequest& r, std::initializer_list<std::string_view> known) {
  for (const auto& [name, value] : r.query) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string expected;
    for (std::string_view k : known) expected += (expected.empty() ? "" : ", ") + std::string(k);
    raise(ErrorCode::invalid_parameter,
          shown(name) + ": not a query parameter of this route (expected " + expected + ")",
          name);
  }
}

void require_json_if_body(const HttpRequest& r) {
  if (!r.body.empty() || r.header("Content-Type")) require_json_body(r);
}

namespace {

// JSON allows a key twice in one object and the last one wins, so that {"runs": 1, "runs": 50}
// would quietly be 50 runs: the body's parse refuses it instead, naming the key's path.
class UniqueKeys {
 public:
  bool operator()(int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: element(); frames_.push_back({true}); break;
      case E::array_start: element(); frames_.push_back({false}); break;
      case E::object_end:
      case E::array_end: frames_.pop_back(); break;
      case E::value: element(); break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          raise(ErrorCode::invalid_json,
                path() + ": given twice in one object (each key may appear once)", path());
        break;
      }
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys = {};
    std::string key = {};
    long index = -1;
  };

  void element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  // "ga.population", "worlds[0].layout": the place of the key being read.
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (!f.object) {
        p.append("[").append(std::to_string(f.index)).append("]");
        continue;
      }
      if (!p.empty()) p.append(".");
      p.append(f.key);
    }
    return p;
  }

  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parse_body(const HttpRequest& r, int max_depth) {
  require_json_body(r);
  if (r.body.empty()) raise(ErrorCode::invalid_json, "the request body is empty");
  if (json_depth(r.body) > max_depth)
    raise(ErrorCode::invalid_json,
          "the request body nests deeper than " + std::to_string(max_depth) + " levels");
  nlohmann::json body;
  try {
    body = nlohmann::json::parse(r.body, UniqueKeys());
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
    const bool printable = std::all_of(key->begin(), key->end(), [](char c) {
      return c >= 0x21 && c <= 0x7e;
    });
    if (key->empty() || key->size() > kMaxIdempotencyKey || !printable)
      raise(ErrorCode::invalid_parameter,
            "Idempotency-Key: must be 1 to " + std::to_string(kMaxIdempotencyKey) +
                " visible ASCII characters",
            "Idempotency-Key");
  }
  return key;
}

}  // namespace ala::daemon

#include "daemon/http/request_head.hpp"

#include <algorithm>
#include <cctype>

namespace ala::daemon {
namespace {

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// RFC 9110 section 5.6.2: tchar.
bool token_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if ((u >= '0' && u <= '9') || (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z')) return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

// RFC 9110 section 5.5: a field value is visible characters, spaces, tabs and obs-text; never
// NUL, CR, LF or another control character.
bool value_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u == '\t' || (u >= 0x20 && u != 0x7f);
}

// The most header lines a request may have (a browser sends about 20).
constexpr std::size_t kMaxHeaders = 256;

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The path as the router will see it: the lane must be chosen on the same bytes, or
// "/api/v1/jobs/1/event%73" would be a stream served from the API's threads.
std::string decoded_path(std::string_view target) {
  target = target.substr(0, target.find('?'));
  std::string out;
  out.reserve(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] == '%' && i + 2 < target.size() && hex(target[i + 1]) >= 0 &&
        hex(target[i + 2]) >= 0) {
      out += char(hex(target[i + 1]) * 16 + hex(target[i + 2]));
      i += 2;
    } else {
      out += target[i];
    }
  }
  return out;
}

HeadScan refused(int status, std::string message, std::string field = {}) {
  HeadScan s;
  s.state = HeadScan::State::refused;
  s.status = status;
  s.message = std::move(message);
  s.field = std::move(field);
  return s;
}

// One line of the head: [begin, end) without its line break; `next` is where the next starts.
struct Line {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t next = 0;
};

bool next_line(std::string_view buffer, std::size_t from, Line& line) {
  const std::size_t lf = buffer.find('\n', from);
  if (lf == std::string_view::npos) return false;
  line.begin = from;
  line.end = lf > from && buffer[lf - 1] == '\r' ? lf - 1 : lf;
  line.next = lf + 1;
  return true;
}

}  // namespace

HeadScan scan_request_head(std::string_view buffer, const HeadLimits& limits) {
  Line line;
  if (!next_line(buffer, 0, line)) {
    if (buffer.size() > limits.max_request_line)
      return refused(414, "the request line is longer than " +
                              std::to_string(limits.max_request_line) + " bytes");
    return {};
  }
  if (line.end - line.begin > limits.max_request_line)
    return refused(414, "the request line is longer than " +
                            std::to_string(limits.max_request_line) + " bytes");
  const std::string_view request_line = buffer.substr(line.begin, line.end - line.begin);
  const std::size_t sp1 = request_line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : request_line.find(' ', sp1 + 1);
  if (sp1 == 0 || sp2 == std::string_view::npos || sp2 == sp1 + 1 ||
      request_line.find(' ', sp2 + 1) != std::string_view::npos ||
      !request_line.substr(sp2 + 1).starts_with("HTTP/"))
    return refused(400, "the request line is malformed (expected METHOD TARGET HTTP/1.1)");
  if (!std::all_of(request_line.begin(), request_line.end(),
                   [](char c) { return c != ' ' ? value_char(c) && c != '\t' : true; }))
    return refused(400, "the request line holds a control character (NUL, CR, TAB, ...)");

  HeadScan scan;
  RequestHead& head = scan.head;
  head.method = std::string(request_line.substr(0, sp1));
  head.path = decoded_path(request_line.substr(sp1 + 1, sp2 - sp1 - 1));
  bool has_length = false;
  bool has_encoding = false;
  std::size_t from = line.next;
  for (;;) {
    if (!next_line(buffer, from, line)) {
      if (buffer.size() > limits.max_head)
        return refused(
            431, "the request head is larger than " + std::to_string(limits.max_head) + " bytes");
      return {};
    }
    if (line.next > limits.max_head)
      return refused(
          431, "the request head is larger than " + std::to_string(limits.max_head) + " bytes");
    if (line.begin == line.end) break;
    const std::string_view text = buffer.substr(line.begin, line.end - line.begin);
    if (text.find('\r') != std::string_view::npos)
      return refused(400, "a header line holds a bare CR (RFC 9112 section 2.2)");
    if (text.front() == ' ' || text.front() == '\t')
      return refused(400,
                     "a header line starts with whitespace (obsolete line folding, RFC "
                     "9112 section 5.2)");
    const std::size_t colon = text.find(':');
    if (colon == std::string_view::npos)
      return refused(400, "a header line has no colon (RFC 9112 section 5)");
    const std::string_view name = text.substr(0, colon);
    if (name.empty()) return refused(400, "a header line has no name before its colon");
    if (name.back() == ' ' || name.back() == '\t')
      return refused(400,
                     "whitespace between a header's name and its colon (RFC 9112 section "
                     "5.1)");
    if (!std::all_of(name.begin(), name.end(), token_char))
      return refused(400,
                     "a header's name holds a character a name may not (RFC 9110 section "
                     "5.1)");
    const std::string_view value = trim(text.substr(colon + 1));
    if (!std::all_of(value.begin(), value.end(), value_char))
      return refused(
          400, "the " + std::string(name) + " header holds a control character (NUL, CR, ...)",
          std::string(name));
    // Every value the API sees must be the one sent (request_head.hpp): none may be left to
    // cpp-httplib's percent-decoding, so past the count the request is refused, not cut.
    if (head.headers.size() == kMaxHeaders)
      return refused(431,
                     "the request has more than " + std::to_string(kMaxHeaders) + " header lines");
    head.headers.emplace_back(name, value);
    if (iequal(name, "Content-Length")) {
      const bool digits =
          !value.empty() && value.size() <= 18 &&
          std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits)
        return refused(400,
                       "Content-Length: must be a non-negative integer (got \"" +
                           std::string(value.substr(0, 40)) + "\")",
                       "Content-Length");
      const std::size_t length = std::stoull(std::string(value));
      if (has_length && length != head.body_bytes)
        return refused(400, "Content-Length: given twice with different values", "Content-Length");
      if (length > limits.max_body)
        return refused(413,
                       "the request body is larger than the limit (" +
                           std::to_string(limits.max_body) + " bytes)",
                       "Content-Length");
      head.body_bytes = length;
      has_length = true;
    } else if (iequal(name, "Transfer-Encoding")) {
      has_encoding = true;
    } else if (iequal(name, "Expect") && iequal(value, "100-continue")) {
      head.expects_continue = true;
      head.expect_begin = line.begin;
      head.expect_end = line.next;
    }
    from = line.next;
  }
  // RFC 9112 section 6.1: a request with both may be an attempt at smuggling; refused whole.
  if (has_encoding && has_length)
    return refused(400, "Transfer-Encoding and Content-Length in one request", "Transfer-Encoding");
  // cpp-httplib 0.11 does not hold chunked bodies to the size limit.
  if (has_encoding)
    return refused(411, "send the body with a Content-Length, not chunked", "Transfer-Encoding");
  head.head_bytes = line.next;
  scan.state = HeadScan::State::complete;
  return scan;
}

}  // namespace ala::daemon

namespace ala::daemon {

Lane lane_of(const RequestHead& head) {
  // The routes of api.cpp: /api/v1/jobs/{id}/events, /stats, /best/life; /api/v1/evaluate.
  constexpr std::string_view kJobs = "/api/v1/jobs/";
  const std::string_view path = head.path;
  if (head.method == "POST" && path == "/api/v1/evaluate") return Lane::heavy;
  if (head.method != "GET" || !path.starts_with(kJobs)) return Lane::api;
  const std::string_view rest = path.substr(kJobs.size());
  const std::size_t slash = rest.find('/');
  if (slash == std::string_view::npos) return Lane::api;
  const std::string_view tail = rest.substr(slash);
  if (tail == "/events") return Lane::stream;
  if (tail == "/stats" || tail == "/best/life") return Lane::heavy;
  return Lane::api;
}

}  // namespace ala::daemon

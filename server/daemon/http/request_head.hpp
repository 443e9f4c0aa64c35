// RequestHead is what the transport learns from an HTTP/1.1 request's head before it gives the
// request a thread: the method, the path, and how many bytes the whole request takes (head and
// body). scan_request_head() reads a buffer that starts at a request (the transport drops blank
// lines between requests first) and says whether the head
// is complete, still arriving, or refused (with the status and message to answer). It checks
// what decides the request's size and its lane, and the syntax of every header line strictly
// (RFC 9112 section 5: no whitespace before a colon, no line without one, no bare CR, no control
// character in a value; never both Transfer-Encoding and Content-Length), so that the gate and
// cpp-httplib, which parses the request again once every byte of it is buffered, cannot
// disagree on where a request ends. A pure function of its input: thread-safe.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ala::daemon {

struct HeadLimits {
  std::size_t max_request_line = 8192;  // 414 past it (cpp-httplib's own limit)
  std::size_t max_head = 16384;         // 431 past it: the request line and every header line
  std::size_t max_body = 1 << 20;       // 413 past it
};

struct RequestHead {
  std::string method;
  std::string path;            // the target without its query string, percent-decoded
  std::size_t head_bytes = 0;  // through the blank line
  std::size_t body_bytes = 0;  // Content-Length, 0 without one
  // "Expect: 100-continue": the byte range of that header line within the head, so that the
  // transport can answer the expectation itself and take the line out.
  bool expects_continue = false;
  std::size_t expect_begin = 0;
  std::size_t expect_end = 0;
  // Every header line (at most 256: 431 past them), name and value as sent, trimmed.
  // cpp-httplib 0.11 percent-decodes header values and drops empty ones; the transport gives
  // the API these instead, so that "Bearer %61bc" is not the token "abc", and an empty
  // Idempotency-Key is refused rather than taken as absent.
  std::vector<std::pair<std::string, std::string>> headers;

  std::size_t total_bytes() const { return head_bytes + body_bytes; }
};

struct HeadScan {
  enum class State { incomplete, complete, refused };
  State state = State::incomplete;
  RequestHead head;  // when complete
  int status = 0;    // when refused: 400, 411, 413, 414, 431
  std::string message;
  std::string field;  // when refused: the header to blame, or empty
};

HeadScan scan_request_head(std::string_view buffer, const HeadLimits& limits);

}  // namespace ala::daemon

namespace ala::daemon {

// Which of the transport's thread pools answers a request: event streams hold their thread for
// as long as the client listens; heavy reads (statistics pages, a genome's life, evaluation)
// may take many milliseconds of CPU each and run at a lower priority than training; the rest,
// the probes among them, are quick.
enum class Lane { api, heavy, stream };
Lane lane_of(const RequestHead& head);

}  // namespace ala::daemon

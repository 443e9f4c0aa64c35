// scan_request_head and lane_of: what the transport decides before a request gets a thread.
#include "daemon/http/request_head.hpp"

#include <gtest/gtest.h>

namespace ala::daemon {
namespace {

HeadScan scan(std::string_view text, HeadLimits limits = {}) {
  return scan_request_head(text, limits);
}

TEST(server_request_head, CompleteHeadGivesItsSizeAndPath) {
  const std::string text =
      "POST /api/v1/jobs?x=1 HTTP/1.1\r\nHost: x\r\ncontent-length:  12 \r\n\r\n{\"runs\": 1}\n";
  const HeadScan s = scan(text);
  ASSERT_EQ(s.state, HeadScan::State::complete);
  EXPECT_EQ(s.head.method, "POST");
  EXPECT_EQ(s.head.path, "/api/v1/jobs");
  EXPECT_EQ(s.head.head_bytes, text.find("{"));
  EXPECT_EQ(s.head.body_bytes, 12u);
  EXPECT_EQ(s.head.total_bytes(), text.size());
}

TEST(server_request_head, BareLineFeedsAndNoBody) {
  const HeadScan s = scan("GET /livez HTTP/1.1\nHost: x\n\nGET /next");
  ASSERT_EQ(s.state, HeadScan::State::complete);
  EXPECT_EQ(s.head.total_bytes(), std::string("GET /livez HTTP/1.1\nHost: x\n\n").size());
}

TEST(server_request_head, IncompleteUntilTheBlankLine) {
  EXPECT_EQ(scan("").state, HeadScan::State::incomplete);
  EXPECT_EQ(scan("GET /livez HT").state, HeadScan::State::incomplete);
  EXPECT_EQ(scan("GET /livez HTTP/1.1\r\nHost: x\r\n").state, HeadScan::State::incomplete);
}

TEST(server_request_head, Refusals) {
  auto status = [](std::string_view text) {
    HeadLimits limits;
    limits.max_body = 100;
    const HeadScan s = scan_request_head(text, limits);
    EXPECT_EQ(s.state, HeadScan::State::refused) << text;
    EXPECT_FALSE(s.message.empty());
    return s.status;
  };
  EXPECT_EQ(status("HELLO\r\n\r\n"), 400);
  EXPECT_EQ(status("GET  / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / FTP/1.0\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: 1e3\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length:\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: 5\r\nContent-Length: 6\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: 101\r\n\r\n"), 413);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), 411);
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 257; ++i) many += "a:\r\n";
  EXPECT_EQ(status(many + "\r\n"), 431);
  // RFC 9112 section 5: strict header syntax, so that no two parsers disagree on the framing.
  EXPECT_EQ(status("GET / HTTP/1.1\r\nContent-Length : 5\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost\t: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nno colon\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\n: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nA: b\r\n c\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nA: b\rB: c\r\n\r\n"), 400);
  EXPECT_EQ(status(std::string("GET / HTTP/1.1\r\nA: b\0c\r\n\r\n", 26)), 400);
  EXPECT_EQ(status("GET /\x01 HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\nContent-Length: 2\r\n\r\n"),
            400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nContent-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n"),
            400);
  EXPECT_EQ(status("GET /" + std::string(9000, 'a')), 414);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nX: " + std::string(17000, 'a')), 431);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nX: " + std::string(9000, 'a') +
                   "\r\nY: " + std::string(9000, 'b') + "\r\n\r\n"),
            431);
}

TEST(server_request_head, ExpectationAndEmptyHeaders) {
  const std::string text =
      "POST / HTTP/1.1\r\nExpect: 100-continue\r\nIdempotency-Key:\r\nContent-Length: 2\r\n\r\n";
  const HeadScan s = scan(text);
  ASSERT_EQ(s.state, HeadScan::State::complete);
  EXPECT_TRUE(s.head.expects_continue);
  EXPECT_EQ(text.substr(s.head.expect_begin, s.head.expect_end - s.head.expect_begin),
            "Expect: 100-continue\r\n");
  ASSERT_EQ(s.head.headers.size(), 3u);
  const HeadScan raw = scan("GET / HTTP/1.1\r\nAuthorization:  Bearer %61bc \r\n\r\n");
  ASSERT_EQ(raw.state, HeadScan::State::complete);
  EXPECT_EQ(raw.head.headers.at(0).second, "Bearer %61bc");  // as sent, trimmed
  EXPECT_EQ(s.head.headers[1], (std::pair<std::string, std::string>{"Idempotency-Key", ""}));
}

TEST(server_request_head, LanesFollowTheDecodedPath) {
  auto lane = [](std::string_view text) {
    const HeadScan s = scan(text);
    EXPECT_EQ(s.state, HeadScan::State::complete) << text;
    return lane_of(s.head);
  };
  EXPECT_EQ(lane("GET /api/v1/jobs/1/events HTTP/1.1\r\n\r\n"), Lane::stream);
  EXPECT_EQ(lane("GET /api/v1/jobs/1/event%73?token=x HTTP/1.1\r\n\r\n"), Lane::stream);
  EXPECT_EQ(lane("GET /api/v1/jobs/1/stats?run=0 HTTP/1.1\r\n\r\n"), Lane::heavy);
  EXPECT_EQ(lane("GET /api/v1/jobs/1/best/life HTTP/1.1\r\n\r\n"), Lane::heavy);
  EXPECT_EQ(lane("POST /api/v1/evaluate HTTP/1.1\r\n\r\n"), Lane::heavy);
  EXPECT_EQ(lane("GET /api/v1/jobs HTTP/1.1\r\n\r\n"), Lane::api);
  EXPECT_EQ(lane("GET /api/v1/jobs/1 HTTP/1.1\r\n\r\n"), Lane::api);
  EXPECT_EQ(lane("GET /livez HTTP/1.1\r\n\r\n"), Lane::api);
  EXPECT_EQ(lane("POST /api/v1/jobs/1/cancel HTTP/1.1\r\n\r\n"), Lane::api);
}

}  // namespace
}  // namespace ala::daemon

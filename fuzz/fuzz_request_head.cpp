// Fuzzes scan_request_head(), the transport's reader of request heads as they arrive from the
// socket, and lane_of() on what it accepts. The first byte picks small or default limits, so
// that both the limits' refusals and long heads are reached.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "daemon/http/request_head.hpp"

using namespace ala::daemon;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  HeadLimits limits;
  if (data[0] & 1) limits = HeadLimits{64, 256, 1024};
  const std::string_view buffer(reinterpret_cast<const char*>(data + 1), size - 1);
  const HeadScan scan = scan_request_head(buffer, limits);
  switch (scan.state) {
    case HeadScan::State::complete: {
      const RequestHead& h = scan.head;
      // The head ends inside what was read, within the limits, and the body is one it allows.
      if (h.head_bytes == 0 || h.head_bytes > buffer.size() || h.head_bytes > limits.max_head ||
          h.body_bytes > limits.max_body)
        std::abort();
      if (h.expects_continue && !(h.expect_begin < h.expect_end && h.expect_end <= h.head_bytes))
        std::abort();
      (void)lane_of(h);
      break;
    }
    case HeadScan::State::refused:
      if (scan.status < 400 || scan.status > 599 || scan.message.empty()) std::abort();
      break;
    case HeadScan::State::incomplete:
      break;
  }
  return 0;
}

#include "daemon/jobs/event_stream.hpp"

#include <vector>

#include "daemon/model/job_event.hpp"

namespace ala::daemon {

void stream_job_events(JobStore& store, EventHub& hub, std::int64_t job,
                       std::int64_t last_event_id, const StreamWriter& write,
                       EventStreamOptions options) {
  constexpr int kBatch = 256;
  using Clock = std::chrono::steady_clock;
  if (!write("retry: 2000\n\n")) return;
  auto last_write = Clock::now();
  std::int64_t last = last_event_id;
  for (;;) {
    const std::uint64_t seen = hub.sequence();
    const std::vector<JobEvent> batch = store.events(job, last, kBatch);
    const bool exists = !batch.empty() || store.job_exists(job);
    for (const JobEvent& e : batch) {
      if (!write(format_sse(e))) return;
      last = e.id;
      last_write = Clock::now();
      if (e.kind == EventKind::end) return;
    }
    if (!exists || hub.closed()) return;
    if (int(batch.size()) == kBatch) continue;
    hub.wait(seen, options.poll);
    if (Clock::now() - last_write >= options.keepalive) {
      if (!write(": keepalive\n\n")) return;
      last_write = Clock::now();
    }
  }
}

}  // namespace ala::daemon

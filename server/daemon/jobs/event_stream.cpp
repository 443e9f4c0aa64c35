#include "daemon/jobs/event_stream.hpp"

#include <vector>

#include "daemon/model/job_event.hpp"

namespace ala::daemon {

void stream_job_events(JobStore& store, EventHub& hub, std::int64_t job, std::int64_t last_event_id,
                       const StreamWriter& write, EventStreamOptions options) {
  constexpr int kBatch = 256;
  using Clock = std::chrono::steady_clock;
  if (!write("retry: 2000\n\n")) return;
  auto last_write = Clock::now();
  std::int64_t last = last_event_id;
  for (;;) {
    const std::uint64_t seen = hub.sequence();
    const std::vector<JobEvent> batch = store.events(job, last, kBatch);
    const bool exists = !batch.empty() || store.job_exists(job);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const JobEvent& e = batch[i];
      if (!write(format_sse(e))) return;
      last = e.id;
      last_write = Clock::now();
      // The stream ends with the job; a job extended since it ended goes on in the log.
      if (e.kind == EventKind::end && i + 1 == batch.size() && store.events(job, e.id, 1).empty())
        return;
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

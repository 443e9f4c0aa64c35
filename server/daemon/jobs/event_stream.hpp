// stream_job_events() writes one job's events as Server-Sent Events: it replays the log from the
// store after the client's Last-Event-ID, then follows new events as the EventHub announces them,
// until the job's `end` event, the job's deletion, the client leaving, or shutdown.
// Thread-safe: each stream runs on its own transport thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string_view>

#include "daemon/jobs/event_hub.hpp"
#include "daemon/store/job_store.hpp"

namespace ala::daemon {

// Writes a chunk to the client; false when the client is gone.
using StreamWriter = std::function<bool(std::string_view)>;

struct EventStreamOptions {
  std::chrono::milliseconds poll{1000};        // longest wait between checks for shutdown
  std::chrono::milliseconds keepalive{15000};  // a comment line this often when idle
};

// Replays the events of `job` after `last_event_id`, then follows new ones. Returns when the job
// ended (after its `end` event), was deleted, the writer failed, or the hub closed.
void stream_job_events(JobStore& store, EventHub& hub, std::int64_t job, std::int64_t last_event_id,
                       const StreamWriter& write, EventStreamOptions options = {});

}  // namespace ala::daemon

// The live side of a job's event log. EventHub tells waiting streams that new events were
// committed (the events themselves live in the store, so a stream that reconnects with
// Last-Event-ID replays from the database). stream_job_events() writes one job's events as
// Server-Sent Events until its `end` event, the client leaving, or shutdown.
// EventHub is thread-safe.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include "daemon/store.hpp"

namespace ala::daemon {

class EventHub {
 public:
  // New events were committed.
  void publish();
  std::uint64_t sequence();
  // Returns once the sequence moved past `seen`, the hub closed, or `timeout` passed.
  void wait(std::uint64_t seen, std::chrono::milliseconds timeout);
  // Wakes every waiter for good: the daemon is stopping.
  void close();
  bool closed();

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t sequence_ = 0;  // guarded by mutex_
  bool closed_ = false;         // guarded by mutex_
};

// Writes a chunk to the client; false when the client is gone.
using StreamWriter = std::function<bool(std::string_view)>;

// One SSE frame: "id: ...\nevent: ...\ndata: ...\n\n".
std::string format_sse(const Event& e);

struct EventStreamOptions {
  std::chrono::milliseconds poll{1000};       // longest wait between checks for shutdown
  std::chrono::milliseconds keepalive{15000};  // a comment line this often when idle
};

// Replays the events of `job` after `last_event_id`, then follows new ones. Returns when the job
// ended (after its `end` event), was deleted, the writer failed, or the hub closed.
void stream_job_events(StorePool& stores, EventHub& hub, std::int64_t job,
                       std::int64_t last_event_id, const StreamWriter& write,
                       EventStreamOptions options = {});

}  // namespace ala::daemon

#include "daemon/event_stream.hpp"

namespace ala::daemon {

void EventHub::publish() {
  {
    std::lock_guard lock(mutex_);
    ++sequence_;
  }
  changed_.notify_all();
}

std::uint64_t EventHub::sequence() {
  std::lock_guard lock(mutex_);
  return sequence_;
}

void EventHub::wait(std::uint64_t seen, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || sequence_ != seen; });
}

void EventHub::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventHub::closed() {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::string format_sse(const Event& e) {
  std::string frame;
  frame.reserve(e.data.size() + 48);
  frame += "id: ";
  frame += std::to_string(e.id);
  frame += "\nevent: ";
  frame += e.kind;
  frame += "\ndata: ";
  frame += e.data;  // compact JSON: never a line break
  frame += "\n\n";
  return frame;
}

void stream_job_events(StorePool& stores, EventHub& hub, std::int64_t job,
                       std::int64_t last_event_id, const StreamWriter& write,
                       EventStreamOptions options) {
  constexpr int kBatch = 256;
  using Clock = std::chrono::steady_clock;
  if (!write("retry: 2000\n\n")) return;
  auto last_write = Clock::now();
  std::int64_t last = last_event_id;
  for (;;) {
    const std::uint64_t seen = hub.sequence();
    std::vector<Event> batch;
    bool exists = true;
    {
      auto store = stores.lease();
      batch = store->events(job, last, kBatch);
      if (batch.empty()) exists = store->job_exists(job);
    }
    for (const Event& e : batch) {
      if (!write(format_sse(e))) return;
      last = e.id;
      last_write = Clock::now();
      if (e.kind == "end") return;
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

// EventHub tells waiting event streams that new events were committed to the store. It carries
// no events itself (they live in the store, so a stream that reconnects with Last-Event-ID
// replays them from there): only a sequence number that moves on every publish().
// Thread-safe.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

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

}  // namespace ala::daemon

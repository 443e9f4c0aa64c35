#include "daemon/jobs/event_hub.hpp"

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

}  // namespace ala::daemon

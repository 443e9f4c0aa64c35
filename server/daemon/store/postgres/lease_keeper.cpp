#include "daemon/store/postgres/lease_keeper.hpp"

#include <spdlog/spdlog.h>

namespace ala::daemon {

LeaseKeeper::LeaseKeeper(PostgresStore& store, std::chrono::milliseconds interval)
    : store_(store), interval_(interval) {}

LeaseKeeper::~LeaseKeeper() { stop(); }

void LeaseKeeper::start() {
  thread_ = std::thread([this] { loop(); });
}

void LeaseKeeper::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LeaseKeeper::loop() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, interval_, [&] { return stopping_; })) {
    lock.unlock();
    try {
      store_.renew_leases();
    } catch (const StoreUnavailable&) {
      // Logged once by the store. Meanwhile the leases run down, and the runs go to other nodes
      // if this lasts longer than a lease.
    } catch (const std::exception& e) {
      spdlog::warn("cannot renew leases: {}", e.what());
    }
    lock.lock();
  }
}

}  // namespace ala::daemon

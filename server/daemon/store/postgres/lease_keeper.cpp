#include "daemon/store/postgres/lease_keeper.hpp"

#include <optional>

#include <spdlog/spdlog.h>

namespace ala::daemon {

LeaseKeeper::LeaseKeeper(PostgresNode node, std::chrono::milliseconds interval)
    : node_(std::move(node)), interval_(interval) {}

LeaseKeeper::~LeaseKeeper() { stop(); }

void LeaseKeeper::start() { thread_ = std::thread([this] { loop(); }); }

void LeaseKeeper::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LeaseKeeper::loop() {
  std::optional<PostgresStore> store;  // one connection, made on first use
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, interval_, [&] { return stopping_; })) {
    lock.unlock();
    try {
      if (!store) store.emplace(node_);
      store->renew_leases();
    } catch (const std::exception& e) {
      // The connection is opened again next time; meanwhile the leases run down, and the runs go
      // to other nodes if this lasts longer than a lease.
      spdlog::warn("cannot renew leases: {}", e.what());
      store.reset();
    }
    lock.lock();
  }
}

}  // namespace ala::daemon

// LeaseKeeper renews the leases of every run this node holds in a shared (PostgreSQL) store,
// every `interval`, from a thread with a connection of its own, so that a lease outlives a long
// generation and expires only when the node is gone, stalled or cut off from the database.
// (A unit's own writes extend its lease too; this covers the time between them.)
// Thread-safe: start() and stop() from one thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "daemon/store/postgres/postgres_store.hpp"

namespace ala::daemon {

class LeaseKeeper {
 public:
  // REQUIRES: interval < node.lease.
  LeaseKeeper(PostgresNode node, std::chrono::milliseconds interval);
  ~LeaseKeeper();
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;

  void start();
  void stop();  // idempotent

 private:
  void loop();

  const PostgresNode node_;
  const std::chrono::milliseconds interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace ala::daemon

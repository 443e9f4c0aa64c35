// LeaseKeeper renews the leases of the runs this node's workers hold in a shared (PostgreSQL)
// store (PostgresStore::renew_leases), every `interval`, from a thread of its own, so that a
// lease outlives a long generation and expires only when the node is gone, stalled, cut off
// from the database, or its worker dropped the unit. (A unit's own writes extend its lease too;
// this covers the time between them.) It also keeps the store's outage() current while no call
// of the API or the workers does.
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
  // REQUIRES: `store` outlives this.
  LeaseKeeper(PostgresStore& store, std::chrono::milliseconds interval);
  ~LeaseKeeper();
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;

  void start();
  void stop();  // idempotent

 private:
  void loop();

  PostgresStore& store_;
  const std::chrono::milliseconds interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace ala::daemon

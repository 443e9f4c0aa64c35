// PostgresNotifications is one node's ear on the shared database: a thread with a connection of
// its own that LISTENs to the channels the schema's triggers NOTIFY (migrations/postgres/):
//  - ala_events (payload: a job id): events were committed, by any node; streams look again;
//  - ala_work: a run became queued (a new job, a run let go); idle workers claim;
//  - ala_cancel (payload: a job id): a job was cancelled; its units on this node stop.
// It blocks on the connection's socket (no polling of tables), waking twice a second only to
// see whether it must stop. A lost connection is opened again, every second until it works,
// and then every callback is called once, since notifications sent meanwhile are lost.
// Thread-safe: start() and stop() from one thread; the callbacks run on the listening thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <string>
#include <thread>

namespace ala::daemon {

struct NotificationHandlers {
  std::function<void(std::int64_t job)> events;  // job 0: any job
  std::function<void()> work;
  std::function<void(std::int64_t job)> cancel;
};

class PostgresNotifications {
 public:
  PostgresNotifications(std::string url, NotificationHandlers handlers);
  ~PostgresNotifications();
  PostgresNotifications(const PostgresNotifications&) = delete;
  PostgresNotifications& operator=(const PostgresNotifications&) = delete;

  // Returns once the first connection listens (so nothing committed after it is missed), or
  // throws if it cannot connect.
  void start();
  void stop();  // idempotent

 private:
  void listen_loop(std::promise<void>* started);

  const std::string url_;
  const NotificationHandlers handlers_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace ala::daemon

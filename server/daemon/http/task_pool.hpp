// TaskPool is a fixed set of threads that run posted tasks, oldest first. The transport keeps
// one pool per lane (the API and probes, heavy reads, event streams) so that one lane's load
// cannot take another's threads. A pool's threads may run at a lower CPU priority (a higher
// nice value, set per thread) so that heavy reads yield the cores to the training workers.
// Thread-safe: post() from any thread; shutdown() from one.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ala::daemon {

class TaskPool {
 public:
  // `nice`: added to the process's nice value for these threads (0: unchanged; Linux lets any
  // thread lower its own priority). REQUIRES: threads >= 1.
  TaskPool(std::string name, int threads, int nice);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void post(std::function<void()> task);
  // Tasks waiting or running.
  std::size_t load();
  // Lets the running tasks finish and joins; tasks still queued are destroyed unrun. Idempotent.
  void shutdown();

 private:
  void work(int nice);

  const std::string name_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;  // guarded by mutex_
  std::size_t running_ = 0;                  // guarded by mutex_
  bool stopping_ = false;                    // guarded by mutex_
  std::vector<std::thread> threads_;
};

}  // namespace ala::daemon

// ThreadPool runs the tasks of one parallel_for on a fixed set of threads: size() - 1 workers
// plus the calling thread, which takes its share. Tasks are claimed one at a time from a shared
// counter, so uneven tasks balance; what each task computes must not depend on which thread ran
// it (the core's results never do). parallel_for may be called from one thread at a time.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace ala {

class ThreadPool {
 public:
  // REQUIRES: threads >= 1.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return int(workers_.size()) + 1; }

  // Calls fn(i) for every i in [0, tasks) and returns when all are done. The first exception a
  // task throws is rethrown here, after the other tasks finished.
  void parallel_for(std::size_t tasks, const std::function<void(std::size_t)>& fn);

 private:
  void work_loop();
  void drain(std::unique_lock<std::mutex>& lock);  // runs tasks of the current round

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  // Guarded by mutex_:
  const std::function<void(std::size_t)>* fn_ = nullptr;
  std::size_t tasks_ = 0;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  std::size_t round_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

}  // namespace ala

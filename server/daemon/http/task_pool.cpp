#include "daemon/http/task_pool.hpp"

#include <algorithm>
#include <cerrno>

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace ala::daemon {

TaskPool::TaskPool(std::string name, int threads, int nice) : name_(std::move(name)) {
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this, nice] { work(nice); });
}

TaskPool::~TaskPool() { shutdown(); }

void TaskPool::post(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;  // destroyed here, unrun
    tasks_.push_back(std::move(task));
  }
  ready_.notify_one();
}

std::size_t TaskPool::load() {
  std::lock_guard lock(mutex_);
  return tasks_.size() + running_;
}

void TaskPool::shutdown() {
  std::deque<std::function<void()>> dropped;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    dropped.swap(tasks_);
  }
  ready_.notify_all();
  dropped.clear();  // outside the lock: a task's destructor may close a connection
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void TaskPool::work(int nice) {
  // Linux keeps a nice value per thread; PRIO_PROCESS with a thread id sets this one's.
  pthread_setname_np(pthread_self(), name_.substr(0, 15).c_str());
  if (nice > 0) {
    const auto tid = id_t(::syscall(SYS_gettid));
    errno = 0;
    const int current = ::getpriority(PRIO_PROCESS, tid);
    if (errno == 0) ::setpriority(PRIO_PROCESS, tid, std::min(19, current + nice));
  }
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (stopping_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
      ++running_;
    }
    task();
    task = nullptr;
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace ala::daemon

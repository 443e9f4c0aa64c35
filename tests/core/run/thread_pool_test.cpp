#include <atomic>
#include <stdexcept>

#include <gtest/gtest.h>

#include "ala/run/thread_pool.hpp"

namespace ala {
namespace {

TEST(thread_pool, runs_every_task_once) {
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(97);
      pool.parallel_for(hits.size(), [&](std::size_t i) { hits[i]++; });
      for (auto& h : hits) ASSERT_EQ(h.load(), 1);
    }
  }
}

TEST(thread_pool, rethrows_a_task_error_after_the_round) {
  ThreadPool pool(3);
  std::atomic<int> done{0};
  EXPECT_THROW(pool.parallel_for(20,
                                 [&](std::size_t i) {
                                   done++;
                                   if (i == 5) throw std::runtime_error("task 5");
                                 }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 20);
  // Still usable.
  std::atomic<int> again{0};
  pool.parallel_for(10, [&](std::size_t) { again++; });
  EXPECT_EQ(again.load(), 10);
}

}  // namespace
}  // namespace ala

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/thread_pool.h"

using namespace illum;

TEST(ThreadPool, EveryIndexOnceWhateverTheCounts) {
  for (int threads : {1, 2, 3, 4})
    for (std::size_t count : {0, 1, 2, 3, 5, 64, 1001}) {
      ThreadPool pool(threads);
      std::vector<std::atomic<int>> calls(count);
      std::atomic<bool> worker_in_range{true};
      pool.parallel_for(count, [&](std::size_t i, int worker) {
        calls[i].fetch_add(1);
        if (worker < 0 || worker >= pool.size()) worker_in_range = false;
      });
      for (std::size_t i = 0; i < count; ++i)
        ASSERT_EQ(calls[i].load(), 1) << "index " << i << ", " << count << " on " << threads;
      EXPECT_TRUE(worker_in_range.load());
    }
}

// Each thread starts on its own run of consecutive indices: the caller at 0,
// the second thread half-way (the caller is held in index 0 until the second
// thread has begun, so it cannot have taken that one first).
TEST(ThreadPool, EachThreadStartsOnItsOwnShare) {
  ThreadPool pool(2);
  for (std::size_t count : {2, 10, 511}) {
    std::atomic<long> first_of_second{-1};
    pool.parallel_for(count, [&](std::size_t i, int worker) {
      if (worker == 1) {
        long none = -1;
        first_of_second.compare_exchange_strong(none, long(i));
      } else if (i == 0) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (first_of_second.load() < 0 && std::chrono::steady_clock::now() < give_up)
          std::this_thread::yield();
      }
    });
    EXPECT_EQ(first_of_second.load(), long(count / 2)) << count;
  }
}

// The first error thrown by a call reaches the caller, and the next loop
// runs every index again. (How many calls start after the throw depends on
// the threads' timing: the loop stops handing out work when the error is
// recorded, not at the throw.)
TEST(ThreadPool, AThrownErrorIsRethrownAndThePoolStaysWhole) {
  ThreadPool pool(2);
  for (std::size_t thrower : {std::size_t(0), std::size_t(5000), std::size_t(9999)}) {
    try {
      pool.parallel_for(10000, [&](std::size_t i, int) {
        if (i == thrower) throw std::runtime_error("item " + std::to_string(i));
      });
      ADD_FAILURE() << "no error from item " << thrower;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "item " + std::to_string(thrower));
    }
    std::vector<std::atomic<int>> calls(100);
    pool.parallel_for(100, [&](std::size_t i, int) { calls[i].fetch_add(1); });
    for (std::size_t i = 0; i < calls.size(); ++i) ASSERT_EQ(calls[i].load(), 1) << i;
  }
}

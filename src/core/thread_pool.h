// A fixed set of worker threads that run parallel loops. Each thread starts
// on its own share of a loop's indices, the w-th of size() consecutive runs,
// taking them in order, and a thread done with its share helps with the
// others'. A thread's items are then neighbours: a stage reads what an
// earlier stage wrote for the same items mostly from its own cache, a
// thread's next screen tile shares the triangles across their border, and
// the tiles in flight at once are a share apart, sharing no lines. Which
// thread runs which item still varies; every stage is written so that the
// result does not depend on it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace illum {

class ThreadPool {
 public:
  // `threads` <= 0 means one per hardware thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return int(workers_.size()) + 1; }

  // Calls body(i, worker) for every i in [0, count), worker in [0, size()).
  // The calling thread takes part. Returns when all calls have returned; the
  // first exception thrown by a call is rethrown here.
  void parallel_for(std::size_t count, const std::function<void(std::size_t, int)>& body);

 private:
  // Indices [next, end) not yet handed out; a cache line each.
  struct alignas(64) Share {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  void work(int worker);
  void drain(const std::function<void(std::size_t, int)>* body, int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, int)>* body_ = nullptr;
  std::vector<Share> shares_;  // one per thread
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace illum

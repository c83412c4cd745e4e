// A fixed set of worker threads that run parallel loops. Work items are
// handed out by an atomic counter, so which thread runs which item varies;
// every stage is written so that the result does not depend on it.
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
  void work(int worker);
  void drain(const std::function<void(std::size_t, int)>* body, std::size_t count, int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, int)>* body_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace illum

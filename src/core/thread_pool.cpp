#include "core/thread_pool.h"

#include <pthread.h>
#include <signal.h>

namespace illum {

namespace {

// Workers never take the termination signals: the kernel then delivers them
// to the thread that started the work, which can hold them off while it
// writes a file (resolve/png_file.cpp: all or nothing).
void block_termination_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < threads; ++i)
    workers_.emplace_back([this, i] {
      block_termination_signals();
      work(i);
    });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::drain(const std::function<void(std::size_t, int)>* body, std::size_t count,
                       int worker) {
  for (;;) {
    std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count) return;
    try {
      (*body)(i, worker);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      next_.store(count, std::memory_order_relaxed);  // stop handing out work
    }
  }
}

void ThreadPool::work(int worker) {
  unsigned seen = 0;
  for (;;) {
    const std::function<void(std::size_t, int)>* body;
    std::size_t count;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      body = body_;
      count = count_;
      ++busy_;
    }
    // A worker that wakes after its loop has finished finds no index left.
    drain(body, count, worker);
    {
      std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_all();
    }
  }
}

void ThreadPool::parallel_for(std::size_t count,
                              const std::function<void(std::size_t, int)>& body) {
  if (count == 0) return;
  if (workers_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) body(i, 0);
    return;
  }
  {
    std::unique_lock lock(mutex_);
    // A worker that woke late for the previous loop must leave it before the
    // counter is reset.
    done_.wait(lock, [&] { return busy_ == 0; });
    body_ = &body;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    error_ = nullptr;
    ++generation_;
    ++busy_;  // the calling thread
  }
  wake_.notify_all();
  drain(&body, count, 0);
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    --busy_;
    // Wait for every worker that joined this generation to leave it.
    done_.wait(lock, [&] { return busy_ == 0; });
    body_ = nullptr;
    error = error_;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace illum

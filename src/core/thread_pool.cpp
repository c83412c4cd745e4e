#include "core/thread_pool.h"

#include <pthread.h>
#include <signal.h>

#include <algorithm>

#include "core/assert.h"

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

// `threads` <= 0: one per hardware thread.
int thread_count(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

ThreadPool::ThreadPool(int threads) : shares_(std::size_t(thread_count(threads))) {
  for (int i = 1; i < int(shares_.size()); ++i)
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

void ThreadPool::drain(const std::function<void(std::size_t, int)>* body, int worker) {
  // The worker's own share first, then the others' in turn.
  for (std::size_t k = 0; k < shares_.size(); ++k) {
    Share& share = shares_[(std::size_t(worker) + k) % shares_.size()];
    for (;;) {
      std::size_t i = share.next.fetch_add(1, std::memory_order_relaxed);
      if (i >= share.end) break;
      // A worker that woke after its loop ended holds a null body: it must
      // find every share empty.
      ILLUM_ASSERT(body != nullptr, "an index is handed out only while its loop runs");
      try {
        (*body)(i, worker);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
        for (Share& s : shares_) s.next.store(s.end, std::memory_order_relaxed);  // no more work
      }
    }
  }
}

void ThreadPool::work(int worker) {
  unsigned seen = 0;
  for (;;) {
    const std::function<void(std::size_t, int)>* body;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      body = body_;
      ++busy_;
    }
    // A worker that wakes after its loop has finished finds no index left.
    drain(body, worker);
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
    // counters are reset.
    done_.wait(lock, [&] { return busy_ == 0; });
    body_ = &body;
    const std::size_t n = shares_.size();
    for (std::size_t w = 0; w < n; ++w) {
      shares_[w].next.store(count * w / n, std::memory_order_relaxed);
      shares_[w].end = count * (w + 1) / n;
    }
    error_ = nullptr;
    ++generation_;
    ++busy_;  // the calling thread
  }
  wake_.notify_all();
  drain(&body, 0);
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

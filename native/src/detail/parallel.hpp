#pragma once
// The one parallel primitive: every loop that runs on several threads goes through here. All
// workers are joined before anything is rethrown, so an exception never reaches
// std::terminate, which would take the host (Blender) down with it.
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace coremorph::detail {

/// Threads a parallel loop uses: COREMORPH_THREADS when set (a cluster worker gives its own
/// share of the cores), else the hardware's; at least 1.
inline std::size_t thread_count() {
  if (const char* env = std::getenv("COREMORPH_THREADS"); env && *env) {
    const long n = std::strtol(env, nullptr, 10);
    if (n > 0) return std::size_t(n);
  }
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

namespace parallel_internal {
// Set on every thread while it works for a parallel_for: a nested parallel_for then runs on
// that thread alone instead of multiplying threads.
inline thread_local bool in_region = false;

// Helper threads kept for the life of the process, because starting threads for every loop
// costs more than a loop of a millisecond saves. One loop at a time uses them: a loop started
// while another runs (from another thread) runs on its own thread. The caller always works
// too, and waits only for helpers that joined, so a helper the system is slow to wake (a busy
// machine) costs nothing but its share, which the caller does. The pool is never destroyed
// (its threads end with the process), and a forked child starts with an empty one.
class Pool {
 public:
  static Pool& get() {
    static const bool registered = [] {
      ::pthread_atfork(nullptr, nullptr, [] { instance() = new Pool; });  // the parent's threads are not in the child
      return true;
    }();
    (void)registered;
    return *instance();
  }

  /// Runs work() on the calling thread and on up to `helpers` pool threads at once; returns
  /// once every thread that began it has returned from it. work must not throw.
  void run(std::size_t helpers, const std::function<void()>& work) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (job_ != nullptr) {  // another loop has the pool
      lock.unlock();
      work();
      return;
    }
    while (threads_ < helpers && start_thread()) {
    }
    Job job{&work, std::min(helpers, threads_)};
    job_ = &job;
    ++generation_;
    lock.unlock();
    wake_.notify_all();
    work();
    lock.lock();
    job_ = nullptr;  // no helper joins any more
    done_.wait(lock, [&] { return job.active == 0; });
  }

 private:
  struct Job {
    const std::function<void()>* work;
    std::size_t wanted, joined = 0, active = 0;
  };
  static Pool*& instance() {
    static Pool* pool = new Pool;
    return pool;
  }
  bool start_thread() {
    try {
      std::thread(&Pool::serve, this).detach();
    } catch (...) {
      return false;
    }
    ++threads_;
    return true;
  }
  void serve() {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return job_ != nullptr && generation_ != seen && job_->joined < job_->wanted; });
      seen = generation_;
      Job& job = *job_;
      ++job.joined, ++job.active;
      lock.unlock();
      (*job.work)();
      lock.lock();
      if (--job.active == 0) done_.notify_all();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  Job* job_ = nullptr;
  std::uint64_t generation_ = 0;
  std::size_t threads_ = 0;
};
}  // namespace parallel_internal

/// fn(i) for every i in [0, n), on up to thread_count() threads, in blocks of `grain` items
/// handed out in order from a shared counter (on the calling thread and the pool's); n ≤ grain
/// runs on the calling thread.
/// If items throw, the exception of the lowest such item is rethrown once every worker has
/// finished: blocks past it are skipped, the ones before it all run, so which error surfaces
/// does not depend on timing.
template <class Fn>
void parallel_for(std::size_t n, std::size_t grain, Fn&& fn) {
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t blocks = n / grain + (n % grain != 0);
  const std::size_t threads = parallel_internal::in_region ? 1 : std::min(thread_count(), blocks);
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> stop{std::numeric_limits<std::size_t>::max()};  // lowest failed item
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() noexcept {
    const bool outer = parallel_internal::in_region;
    parallel_internal::in_region = true;
    for (std::size_t b; (b = next++) < blocks;) {
      const std::size_t begin = b * grain, end = std::min(n, begin + grain);
      std::size_t i = begin;
      try {
        for (; i < end && i < stop.load(std::memory_order_relaxed); ++i) fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (i < stop.load()) stop = i, failure = std::current_exception();
      }
    }
    parallel_internal::in_region = outer;
  };
  parallel_internal::Pool::get().run(threads - 1, worker);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coremorph::detail

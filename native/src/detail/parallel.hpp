#pragma once
// The one parallel primitive: every loop that runs on several threads goes through here. All
// workers are joined before anything is rethrown, so an exception never reaches
// std::terminate, which would take the host (Blender) down with it.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "detail/thread_pool.hpp"

namespace coremorph::detail {

/// Threads a parallel loop uses: COREMORPH_THREADS when set (a cluster worker gives its own
/// share of the cores), else the hardware's; at least 1.
inline std::size_t thread_count() {
  if (const char* env = std::getenv("COREMORPH_THREADS"); env && *env) {
    const long n = std::strtol(env, nullptr, 10);
    if (n > 0) return std::size_t(n);
  }
  // Read once: the standard library asks the system (a file read on Linux) every time.
  static const std::size_t hardware = std::max<std::size_t>(1, std::thread::hardware_concurrency());
  return hardware;
}

/// fn(i) for every i in [0, n), on up to thread_count() threads, in blocks of `grain` items
/// handed out in order from a shared counter (on the calling thread and the pool's); n ≤ grain
/// runs on the calling thread. A loop nested in another's item is shared with the pool's threads
/// that have run out of outer items, and never starts threads beyond thread_count().
/// If items throw, the exception of the lowest such item is rethrown once every worker has
/// finished: blocks past it are skipped, the ones before it all run, so which error surfaces
/// does not depend on timing.
template <class Fn>
void parallel_for(std::size_t n, std::size_t grain, Fn&& fn) {
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t blocks = n / grain + (n % grain != 0);
  const std::size_t threads = blocks > 1 ? std::min(thread_count(), blocks) : 1;
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> stop{std::numeric_limits<std::size_t>::max()};  // lowest failed item
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() noexcept {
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
  };
  run_on_pool(threads - 1, worker);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coremorph::detail

// parallel_for and the pool behind it: every item runs once, errors surface deterministically,
// nested and concurrent loops finish, a thread out of outer items helps with a nested loop, and a
// forked child can still run loops.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "detail/parallel.hpp"
#include "detail/thread_pool.hpp"

namespace coremorph::detail {
namespace {

struct Threads {  // COREMORPH_THREADS for one test
  explicit Threads(const char* n) { setenv("COREMORPH_THREADS", n, 1); }
  ~Threads() { unsetenv("COREMORPH_THREADS"); }
};

TEST(ParallelFor, RunsEveryItemOnceOnSeveralThreads) {
  Threads threads("4");
  for (std::size_t grain : {1, 3, 64}) {
    std::vector<std::atomic<int>> hits(1000);
    parallel_for(hits.size(), grain, [&](std::size_t i) {
      ++hits[i];
      for (volatile int k = 0; k < 2000; ++k) {
      }
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << grain;
  }
}

TEST(ParallelFor, RethrowsTheLowestFailingItem) {
  Threads threads("4");
  for (int round = 0; round < 20; ++round) {
    try {
      parallel_for(200, 1, [&](std::size_t i) {
        if (i == 37 || i == 150) throw std::runtime_error(std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "37");
    }
  }
}

TEST(ParallelFor, NestedAndConcurrentLoopsFinish) {
  Threads threads("3");
  std::atomic<long> sum{0};
  auto loop = [&] {
    parallel_for(40, 1, [&](std::size_t i) { parallel_for(50, 1, [&](std::size_t j) { sum += long(i * 50 + j); }); });
  };
  std::thread other(loop);  // the two loops, and the loops nested in them, share the pool
  loop();
  other.join();
  EXPECT_EQ(sum.load(), 2 * (2000L * 1999L / 2));
}

// Waits until done() holds, for at most ten seconds (a thread that long unscheduled fails the test).
template <class Done>
void wait_for(Done done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
}

TEST(ParallelFor, AThreadOutOfOuterItemsHelpsWithANestedLoop) {
  Threads threads("2");
  std::atomic<int> started{0};
  std::mutex mutex;
  std::set<std::thread::id> nested;  // the threads that ran items of the nested loop
  parallel_for(2, 1, [&](std::size_t i) {
    ++started;
    wait_for([&] { return started.load() == 2; });  // the two outer items are on two threads
    if (i == 1) return;  // this thread is then free: it must join the loop below
    parallel_for(8, 1, [&](std::size_t) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        nested.insert(std::this_thread::get_id());
      }
      wait_for([&] {
        std::lock_guard<std::mutex> lock(mutex);
        return nested.size() == 2;
      });
    });
  });
  EXPECT_EQ(nested.size(), 2u);
}

TEST(ParallelFor, AnnouncedLoopsAndForkedChildrenWork) {
  Threads threads("2");
  std::atomic<int> n{0};
  parallel_for(64, 1, [&](std::size_t) { ++n; });  // the pool has a thread now
  expect_parallel_loop();
  parallel_for(64, 1, [&](std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 128);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the parent's pool threads are not here
    std::atomic<int> m{0};
    expect_parallel_loop();
    parallel_for(64, 1, [&](std::size_t) { ++m; });
    ::_exit(m.load() == 64 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
}  // namespace coremorph::detail

// The thread pool (thread_pool.hpp). Helpers sleep on a condition variable between loops, and
// spin for a short while after a loop and when one is announced, as OpenMP's and TBB's
// workers do: waking a sleeping thread costs tens of microseconds, more on a virtual machine.
#include "detail/thread_pool.hpp"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace coremorph::detail {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kSpinAfterLoop = std::chrono::microseconds(300);  // the next loop often follows at once
constexpr auto kSpinWhenAnnounced = std::chrono::milliseconds(5);

struct Job {
  const std::function<void()>* work;
  std::size_t wanted, joined = 0, active = 0;
  const Job* parent;  // the loop whose work opened this one, or none (alive while this one is open)
};
thread_local const Job* running = nullptr;  // the loop this thread works for

class Pool {
 public:
  // Never destroyed: its threads wait until the process ends. A forked child gets a new one
  // (the parent's threads are not in the child).
  static Pool& get() {
    static const bool registered = [] {
      return ::pthread_atfork(nullptr, nullptr, [] { instance() = new Pool, running = nullptr; }) == 0;
    }();
    (void)registered;
    return *instance();
  }

  void run(std::size_t helpers, const std::function<void()>& work) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (threads_ < helpers && start_thread()) {
    }
    Job job{&work, std::min(helpers, threads_), 0, 0, running};
    jobs_.push_back(&job);
    generation_.fetch_add(1, std::memory_order_release);
    lock.unlock();
    wake_.notify_all();
    done_.notify_all();  // owners waiting for their helpers may join this loop too
    work_for(job);
    lock.lock();
    // No thread joins it any more. While its helpers finish, this thread joins the loops nested
    // in their work, so that the wait is work; not others, which would delay its own return.
    jobs_.erase(std::find(jobs_.begin(), jobs_.end(), &job));
    while (job.active != 0) {
      if (Job* nested = open_job(&job)) join(*nested, lock);
      else done_.wait(lock);
    }
  }

  void announce() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (threads_ == 0) return;
      ++announced_;
    }
    wake_.notify_all();
  }

 private:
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
  // The newest open loop that wants another thread (the innermost of nested loops, which the
  // others wait for), among those nested in `within` if given.
  Job* open_job(const Job* within = nullptr) const {
    auto nested = [&](const Job* j) {
      for (const Job* p = j->parent; p != nullptr; p = p->parent)
        if (p == within) return true;
      return false;
    };
    for (std::size_t j = jobs_.size(); j-- > 0;)
      if (jobs_[j]->joined < jobs_[j]->wanted && (within == nullptr || nested(jobs_[j]))) return jobs_[j];
    return nullptr;
  }
  static void work_for(const Job& job) {
    const Job* outer = running;
    running = &job;
    (*job.work)();
    running = outer;
  }
  // Runs job's work on this thread (the lock held on entry and on return).
  void join(Job& job, std::unique_lock<std::mutex>& lock) {
    ++job.joined, ++job.active;
    lock.unlock();
    work_for(job);
    lock.lock();
    if (--job.active == 0) done_.notify_all();
  }
  void serve() {
    std::uint64_t seen = 0, announced = 0;  // the last loop and announcement this helper saw
    Clock::time_point spin_until{};
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (Job* job = open_job()) {
        join(*job, lock);
        spin_until = Clock::now() + kSpinAfterLoop;
        continue;
      }
      // A loop that ended before this helper came, or an announced one: more may follow soon.
      if (generation_ != seen) seen = generation_, spin_until = Clock::now() + kSpinAfterLoop;
      if (announced_ != announced) announced = announced_, spin_until = Clock::now() + kSpinWhenAnnounced;
      if (Clock::now() < spin_until) {
        lock.unlock();
        for (int i = 0; generation_.load(std::memory_order_acquire) == seen; ++i) {
          if (i % 64 == 0 && Clock::now() >= spin_until) break;
          std::this_thread::yield();
        }
        lock.lock();
        continue;
      }
      wake_.wait(lock, [&] { return generation_ != seen || announced_ != announced; });
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<Job*> jobs_;  // open loops, oldest first; nested ones come after their outer loop
  std::atomic<std::uint64_t> generation_{0};  // changed under the lock; spinning helpers read it without
  std::uint64_t announced_ = 0;
  std::size_t threads_ = 0;
};

}  // namespace

void run_on_pool(std::size_t helpers, const std::function<void()>& work) { Pool::get().run(helpers, work); }
void expect_parallel_loop() { Pool::get().announce(); }

}  // namespace coremorph::detail

#pragma once
// work(0) on this thread and work(1) on a helper (the machine has two cores). An exception
// from either is rethrown here after both have finished, the caller's first.
#include <exception>
#include <thread>

namespace coremorph::detail {

template <class Work>
void on_two_threads(Work&& work) {
  std::exception_ptr failure;
  std::thread helper([&] {
    try {
      work(1);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  try {
    work(0);
  } catch (...) {
    helper.join();
    throw;
  }
  helper.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coremorph::detail

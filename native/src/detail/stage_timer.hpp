#pragma once
// Stage times for benchmarks: with COREMORPH_TIMING set in the environment, report() prints to
// stderr; otherwise it prints nothing (lap() still measures, at the cost of one clock read).
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace coremorph::detail {

class StageTimer {
 public:
  StageTimer() : on_(std::getenv("COREMORPH_TIMING") != nullptr), last_(Clock::now()) {}

  /// Whether reports are printed (COREMORPH_TIMING is set).
  bool on() const { return on_; }

  /// Seconds since construction or the previous lap.
  double lap() {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

  /// printf-style line to stderr, prefixed "coremorph: ", when timing is on.
  __attribute__((format(printf, 2, 3))) void report(const char* format, ...) const {
    if (!on_) return;
    std::fputs("coremorph: ", stderr);
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  Clock::time_point last_;
};

}  // namespace coremorph::detail

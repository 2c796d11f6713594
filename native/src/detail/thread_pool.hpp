#pragma once
// The helper threads behind parallel_for (parallel.hpp), kept for the life of the process:
// starting threads for every loop costs more than a loop of a millisecond saves.
#include <cstddef>
#include <functional>

namespace coremorph::detail {

/// Runs work() on the calling thread and on up to `helpers` pool threads at once; returns once
/// every thread that began it has returned from it. work must not throw, and must be able to
/// do all of the work alone: the caller waits only for helpers that joined, so a helper the
/// system is slow to wake (a busy machine) costs nothing but its share, which the caller does.
/// Loops may nest and run concurrently: a thread free of work joins the newest loop that wants
/// one, so the innermost of nested loops, which the others wait for, gets help first.
void run_on_pool(std::size_t helpers, const std::function<void()>& work);

/// Says that a parallel loop is coming soon (within a few milliseconds): the pool's threads
/// stay awake (spinning) until it comes, instead of being woken for it, which can take longer
/// than a small loop. Costs nothing to the caller.
void expect_parallel_loop();

}  // namespace coremorph::detail

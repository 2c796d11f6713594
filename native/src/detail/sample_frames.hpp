#pragma once
// Frames of a morph at many times, for the 2D superpolygon and the 3D pieces alike.
#include <cstddef>

#include "detail/parallel.hpp"

namespace coremorph::detail {

/// evaluate(times[k], out + k * stride) for k < count. Frames are independent; threads pay off
/// once the frames hold about 20,000 values in all.
template <class Evaluate>
void sample_frames(const double* times, std::size_t count, std::size_t stride, double* out, Evaluate&& evaluate) {
  auto frame = [&](std::size_t k) { evaluate(times[k], out + k * stride); };
  if (count * stride < 40000) {
    for (std::size_t k = 0; k < count; ++k) frame(k);
    return;
  }
  parallel_for(count, 1, frame);
}

}  // namespace coremorph::detail

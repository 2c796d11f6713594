#pragma once
// The range of coordinates the double-precision code handles: squares and products of
// coordinates and of their differences must neither overflow nor vanish. Inputs beyond it are
// refused up front (fuzzing found grid indices overflowing at 1e292).
#include <cmath>
#include <sstream>
#include <string>

#include "coremorph/errors.hpp"

namespace coremorph::detail {

constexpr double kMaxCoordinate = 1e100;
constexpr double kMinExtent = 1e-100;

/// what: e.g. "source polygon". max_abs: the largest |coordinate|; extent: the bounding box's
/// largest side.
inline void check_coordinate_range(double max_abs, double extent, const std::string& what) {
  if (max_abs > kMaxCoordinate || (extent < kMinExtent && extent > 0)) {
    std::ostringstream msg;
    msg << what << " has coordinates up to " << max_abs << " spanning " << extent
        << "; supported are coordinates up to 1e100 spanning at least 1e-100 (rescale the input)";
    throw InputError(msg.str());
  }
}

}  // namespace coremorph::detail

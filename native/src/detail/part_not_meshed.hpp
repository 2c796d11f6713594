#pragma once
// The one exception on which harmonic growing gives a part up: its caller grows that part by
// Projection and counts the reason. Any other exception is a defect and surfaces.
#include <stdexcept>
#include <string>

#include "coremorph/polygon_morph.hpp"

namespace coremorph::detail {

struct PartNotMeshed : std::runtime_error {
  PartNotMeshed(HarmonicFallback why, const std::string& what) : std::runtime_error(what), reason(why) {}
  HarmonicFallback reason;
};

}  // namespace coremorph::detail

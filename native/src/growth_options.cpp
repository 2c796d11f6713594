// The growth options' names, and parsing them back with an error that lists the valid ones.
#include "coremorph/growth_options.hpp"

#include <cstddef>

#include "coremorph/errors.hpp"

namespace coremorph {

const char* name(GrowthMethod method) { return kGrowthMethodNames[int(method)]; }
const char* name(Interpolation interpolation) { return kInterpolationNames[int(interpolation)]; }
const char* name(HarmonicTiming timing) { return kHarmonicTimingNames[int(timing)]; }

namespace {
// The enum value named `name` in `names`, or InputError listing them all.
template <class Enum, std::size_t N>
Enum parse_name(const std::string& name, const char* const (&names)[N], const char* what) {
  for (std::size_t k = 0; k < N; ++k)
    if (name == names[k]) return Enum(k);
  std::string expected;
  for (std::size_t k = 0; k < N; ++k) expected += std::string(k == 0 ? "" : k + 1 == N ? " or " : ", ") + names[k];
  throw InputError("unknown " + std::string(what) + " '" + name + "' (expected " + expected + ")");
}
}  // namespace

GrowthMethod parse_growth_method(const std::string& name) {
  return parse_name<GrowthMethod>(name, kGrowthMethodNames, "growth method");
}

HarmonicTiming parse_harmonic_timing(const std::string& name) {
  return parse_name<HarmonicTiming>(name, kHarmonicTimingNames, "harmonic timing");
}

Interpolation parse_interpolation(const std::string& name) {
  return parse_name<Interpolation>(name, kInterpolationNames, "interpolation");
}

}  // namespace coremorph

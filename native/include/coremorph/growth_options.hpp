#pragma once
// The growth options that the 2D and 3D morphs share: the growth methods, the harmonic timing and
// the interpolation along vertex paths, with their names and defaults.
#include <string>

namespace coremorph {

enum class GrowthMethod { Perimeter, Midpoint, Projection, Harmonic };
enum class Interpolation { Linear, Spline };
/// Harmonic growing: which level of u a part's front is at time t. Area: the one that has swept
/// the share t of the part's area (volume in 3D: even growth); Level: u = t (1 − t for 2D
/// outlines) exactly; Speed (3D): half by the share of the way its fastest point has gone (an
/// even pace, so no front jumps), half by volume.
enum class HarmonicTiming { Area, Level, Speed };

/// The options' names, in enum order: the one place they are spelled. The Python API, the CLI
/// and the Blender properties read them (and the defaults below) from the native module.
inline constexpr const char* kGrowthMethodNames[] = {"perimeter", "midpoint", "projection", "harmonic"};
inline constexpr const char* kInterpolationNames[] = {"linear", "spline"};
inline constexpr const char* kHarmonicTimingNames[] = {"area", "level", "speed"};

const char* name(GrowthMethod method);
const char* name(Interpolation interpolation);
const char* name(HarmonicTiming timing);
/// Parses "perimeter" | "midpoint" | "projection" | "harmonic"; throws InputError otherwise.
GrowthMethod parse_growth_method(const std::string& name);
/// Parses "linear" | "spline"; throws InputError otherwise.
Interpolation parse_interpolation(const std::string& name);
/// Parses "area" | "level" | "speed"; throws InputError otherwise.
HarmonicTiming parse_harmonic_timing(const std::string& name);

/// Interpolation along vertex paths when none is named (2D and 3D).
inline constexpr Interpolation kDefaultInterpolation = Interpolation::Linear;

}  // namespace coremorph

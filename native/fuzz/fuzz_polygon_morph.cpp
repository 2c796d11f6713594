// Fuzz target: the 2D growth morph on two polygons built from the bytes (random, degenerate,
// collinear, repeated, huge, tiny and non-finite coordinates). Bad input must come back as
// InputError; anything else escaping, a crash, or a non-finite frame from accepted input is a
// finding.
#include <cstdlib>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/polygon_morph.hpp"
#include "fuzz_input.hpp"

using namespace coremorph;

namespace {
std::vector<Vec2> polygon(fuzz::FuzzInput& in, double unit) {
  int n = 3 + in.below(14);
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    double x = in.coordinate(unit), y = in.coordinate(unit);
    p.push_back({x, y});
  }
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  std::uint8_t flags = in.byte();
  PolygonMorphOptions options;
  options.method = GrowthMethod(flags % 4);  // perimeter, midpoint, projection, harmonic
  options.spacing = (flags & 0x10) ? 0.5 * (1 + in.below(4)) : 0.0;
  // Dense outlines (about 1,000 vertices): harmonic growing then meshes its parts thinned.
  if ((flags & 0x30) == 0x20) options.spacing = 0.04 * (1 + in.below(2));
  double unit = in.scale();
  options.spacing *= unit;
  std::vector<Vec2> a = polygon(in, unit), b = polygon(in, unit);
  try {
    PolygonMorph m = morph_polygons(a, b, options);
    std::vector<double> frame(2 * m.vertex_count());
    for (double t : {0.0, 0.3, 0.5, 1.0})
      for (Interpolation i : {Interpolation::Linear, Interpolation::Spline}) {
        m.evaluate(t, i, frame.data());
        for (double v : frame)
          if (!std::isfinite(v)) std::abort();  // accepted input gave a non-finite frame
      }
  } catch (const InputError&) {
    // Expected for bad input.
  }
  return 0;
}

// Fuzz target: region growth on regions of several contours each, from the fuzzer's
// coordinates (a small grid most of the time, so contours touch, cross, nest and coincide;
// sometimes special values). A contour of B is, by mode, its own, or one of A's nudged by
// noise (near-identical outlines: slivers thinner than double precision).
// Accepted input must give finite frames, no triangle wound backwards, and ends whose part
// triangles have no area where they must not; bad input must come back as InputError.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/region_morph.hpp"
#include "fuzz_input.hpp"

using namespace coremorph;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  const std::uint8_t flags = in.byte();
  const double unit = in.scale(), level = in.noise_level();
  fuzz::Noise noise(std::uint64_t(in.u16()) | std::uint64_t(in.u16()) << 16);
  Region A, B;
  for (Region* r : {&A, &B}) {
    const int contours = 1 + in.below(4);
    for (int c = 0; c < contours; ++c) {
      if (r == &B && (flags & 1) && c < int(A.size())) {  // a nudged copy of one of A's
        std::vector<Vec2> p = A[std::size_t(c)];
        for (Vec2& v : p) v = v + level * unit * Vec2{noise.next(), noise.next()};
        r->push_back(p);
        continue;
      }
      const int n = 3 + in.below(12);
      std::vector<Vec2> p;
      for (int k = 0; k < n; ++k) p.push_back({in.coordinate(unit), in.coordinate(unit)});
      r->push_back(p);
    }
  }
  RegionMorphOptions options;
  options.timing = (flags & 2) ? HarmonicTiming::Level : HarmonicTiming::Area;
  try {
    const RegionMorph m = morph_regions(A, B, options);
    std::vector<double> v(2 * m.vertex_count());
    const auto& tri = m.triangles();
    double scale = 0;
    for (const Region* r : {&A, &B})
      for (const auto& c : *r)
        for (Vec2 p : c) scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
    for (double t : {0.0, 0.3, 1.0}) {
      m.evaluate(t, v.data());
      for (double x : v)
        if (!std::isfinite(x)) std::abort();  // accepted input gave a non-finite frame
      for (std::size_t f = 0; f < tri.size() / 3; ++f) {
        const Vec2 a{v[2 * tri[3 * f]], v[2 * tri[3 * f] + 1]}, b{v[2 * tri[3 * f + 1]], v[2 * tri[3 * f + 1] + 1]},
            c{v[2 * tri[3 * f + 2]], v[2 * tri[3 * f + 2] + 1]};
        const double area = 0.5 * cross(b - a, c - a);
        if (area < -1e-9 * scale * scale) std::abort();  // a triangle wound backwards: a fold
        const RegionPiece hidden = t == 0.0 ? RegionPiece::Grown : RegionPiece::Absorbed;
        if (t != 0.3 && m.pieces()[f] == hidden && area != 0.0) std::abort();  // an end is not exact
      }
    }
  } catch (const InputError&) {
    // Expected for bad input: collinear or non-finite contours, empty regions, huge ranges.
  }
  return 0;
}

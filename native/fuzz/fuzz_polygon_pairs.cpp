// Fuzz target: the 2D growth morph on pairs that users make by accident and that random
// polygons almost never hit. A is a star-shaped polygon (simple by construction, 3 … 50
// vertices); B is, by mode:
//   0  A plus relative noise (1e-5 … 1e-15): a duplicated and nudged object;
//   1  the same, reversed and with its start index shifted;
//   2  A turned by a tiny angle about a point, and scaled by 1 ± noise;
//   3  A with each vertex pushed along its normal by ±noise, alternating: one sliver part per
//      edge, dozens of them thinner than double precision can mesh.
// Accepted input must give finite frames whose ends lie on A and on B (within 1e-6 of the
// diagonal); bad input must come back as InputError. Anything else is a finding.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/polygon_morph.hpp"
#include "fuzz_input.hpp"

using namespace coremorph;

namespace {

std::vector<Vec2> star(fuzz::FuzzInput& in, fuzz::Noise& noise, int n) {
  std::vector<double> step(static_cast<std::size_t>(n));
  for (double& s : step) s = 1.0 + 0.4 * noise.next();  // every angular gap under π: simple
  double total = 0;
  for (double s : step) total += s;
  std::vector<Vec2> p;
  double angle = 0;
  for (int k = 0; k < n; ++k) {
    const double r = 0.3 + double(in.byte()) / 128.0;  // from the bytes while they last
    p.push_back({r * std::cos(angle), r * std::sin(angle)});
    angle += 2 * M_PI * step[std::size_t(k)] / total;
  }
  return p;
}

double distance_to_polygon(Vec2 q, const std::vector<Vec2>& poly) {
  double best = INFINITY;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n], e = b - a;
    const double len2 = dot(e, e);
    const double u = len2 > 0 ? std::clamp(dot(q - a, e) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, distance(q, a + u * e));
  }
  return best;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  const std::uint8_t flags = in.byte();
  PolygonMorphOptions options;
  options.method = GrowthMethod(flags % 4);  // perimeter, midpoint, projection, harmonic
  const int mode = (flags >> 2) % 4;
  const int n = 3 + in.below(48);  // small enough for 10^5 runs in 30 minutes under ASan
  const double unit = in.scale(), level = in.noise_level();
  fuzz::Noise noise(std::uint64_t(in.u16()) | std::uint64_t(in.u16()) << 16);
  std::vector<Vec2> a = star(in, noise, n);
  std::vector<Vec2> b = a;
  switch (mode) {
    case 0:
    case 1:
      for (Vec2& v : b) v = v + level * Vec2{noise.next(), noise.next()};
      if (mode == 1) {
        std::reverse(b.begin(), b.end());
        std::rotate(b.begin(), b.begin() + in.below(n), b.end());
      }
      break;
    case 2: {
      const Vec2 c{0.1 * noise.next(), 0.1 * noise.next()};
      const double turn = level * noise.next(), grow = 1 + level * noise.next();
      for (Vec2& v : b) {
        const Vec2 d = v - c;
        v = c + grow * Vec2{std::cos(turn) * d.x - std::sin(turn) * d.y, std::sin(turn) * d.x + std::cos(turn) * d.y};
      }
      break;
    }
    default:
      for (int k = 0; k < n; ++k) {
        const Vec2 e = a[std::size_t((k + 1) % n)] - a[std::size_t((k + n - 1) % n)];
        const double len = norm(e);
        if (len > 0) b[std::size_t(k)] = a[std::size_t(k)] + (k % 2 ? level : -level) / len * Vec2{e.y, -e.x};
      }
  }
  for (Vec2& v : a) v = unit * v;
  for (Vec2& v : b) v = unit * v;
  try {
    PolygonMorph m = morph_polygons(a, b, options);
    const std::size_t K = m.vertex_count();
    std::vector<double> frame(2 * K);
    const double tol = 1e-6 * 3.6 * unit;  // the pair's diagonal is at most 2·1.3·√2 units
    for (double t : {0.0, 0.5, 1.0}) {
      m.evaluate(t, Interpolation::Linear, frame.data());
      for (double v : frame)
        if (!std::isfinite(v)) std::abort();  // accepted input gave a non-finite frame
      if (t == 0.5) continue;
      for (std::size_t k = 0; k < K; ++k)
        if (distance_to_polygon({frame[2 * k], frame[2 * k + 1]}, t == 0 ? a : b) > tol) std::abort();  // an end is off
    }
  } catch (const InputError&) {
    // Expected for bad input (here: the two outlines equal within the tolerance).
  }
  return 0;
}

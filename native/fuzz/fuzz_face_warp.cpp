// Fuzz target: Beier–Neely and piecewise-affine warping, and the composite's remeshing, on
// random landmark sets.
// Two small height-field faces get landmarks from the bytes (repeated, collinear, off the
// surface, far away, non-finite); the warp maps points and a small image between random
// segment layouts, and the composite remeshes one face onto the other. Bad input must come
// back as InputError; a crash, another exception or a non-finite result is a finding.
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/face_composite.hpp"
#include "coremorph/image_warp.hpp"
#include "fuzz_input.hpp"
#include "grid_face.hpp"

using namespace coremorph;

namespace {

double height(double x, double y, double bump) { return test_inputs::grid_height(x, y, bump, 0.0); }

FaceScan grid_face(int n, double bump) {
  FaceScan f = test_inputs::grid_face_mesh(n, bump, 0.0);
  f.image = {16, 16, 3, std::vector<std::uint8_t>(16 * 16 * 3)};
  for (std::size_t k = 0; k < f.image.pixels.size(); ++k) f.image.pixels[k] = std::uint8_t(k * 7);
  return f;
}

Vec2 point(fuzz::FuzzInput& in) { return {in.coordinate(0.125), in.coordinate(0.125)}; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  std::uint8_t flags = in.byte();
  int segments = 1 + in.below(5);
  std::vector<Segment> from, to;
  for (int s = 0; s < segments; ++s) {
    from.push_back({point(in), point(in)});
    to.push_back({point(in), point(in)});
  }
  WarpParams params{1e-4 * (1 + in.below(1000)), 0.5 + 0.25 * in.below(8), 0.25 * in.below(5)};
  try {
    Vec2 x = warp_point(point(in), from, to, params);
    if (!std::isfinite(x.x) || !std::isfinite(x.y)) std::abort();
    if (flags & 1) {
      Image src{8 + in.below(24), 8 + in.below(24), 1 + 2 * in.below(2), {}};
      src.pixels.assign(std::size_t(src.width) * src.height * src.channels, 77);
      Image out = warp_image(src, from, to, 4 + in.below(20), 4 + in.below(20), params, in.below(4));
      if (out.pixels.size() != std::size_t(out.width) * out.height * out.channels) std::abort();
    }
  } catch (const InputError&) {
  }
  if (flags & 16) {
    // The triangle warp on the segments' endpoints (far, repeated, collinear points; any index).
    std::vector<Vec2> src_pts, dst_pts;
    for (int s = 0; s < segments; ++s) src_pts.push_back(from[s].p), src_pts.push_back(from[s].q);
    for (int s = 0; s < segments; ++s) dst_pts.push_back(to[s].p), dst_pts.push_back(to[s].q);
    std::vector<std::array<int, 3>> tris(std::size_t(1 + in.below(6)));
    for (auto& t : tris)
      for (int& v : t) v = int(in.below(2 * segments + 2)) - 1;
    Image src{4 + in.below(16), 4 + in.below(16), 3, {}};
    src.pixels.assign(std::size_t(src.width) * src.height * 3, 91);
    try {
      Image out = warp_image_triangles(src, src_pts, dst_pts, tris, 4 + in.below(40), 4 + in.below(40));
      if (out.pixels.size() != std::size_t(out.width) * out.height * 3) std::abort();
    } catch (const InputError&) {
    }
  }

  if (flags & 2) {
    // The composite of two faces with landmark sets from the bytes.
    std::vector<FaceScan> faces = {grid_face(8, 0.3), grid_face(8, 0.2 + 0.05 * in.below(4))};
    int landmarks = 3 + in.below(6);
    std::vector<std::pair<int, int>> pairs;
    for (int s = 0, ns = 1 + in.below(4); s < ns; ++s) pairs.push_back({in.below(landmarks + 1), in.below(landmarks)});
    for (FaceScan& f : faces)
      for (int l = 0; l < landmarks; ++l) {
        double x = in.coordinate(0.1), y = in.coordinate(0.1);
        double z = (in.byte() & 7) ? height(x, y, 0.3) : in.coordinate(0.1);
        f.landmarks.push_back({x, y, z});
      }
    CompositeOptions options;
    options.texture = flags & 4;
    if (flags & 8) options.weights = {double(in.below(3)), double(in.below(3)) - 0.5};
    try {
      CompositeResult r = composite(faces, pairs, nullptr, options);
      for (const Vec3& v : r.vertices)
        for (double c : v)
          if (!std::isfinite(c)) std::abort();
    } catch (const InputError&) {
    }
  }
  return 0;
}

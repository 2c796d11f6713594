#pragma once
// What every composite path shares: the checks of its inputs, image resizing and channels,
// and the walk over a triangle's texels in UV space.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "coremorph/face_composite.hpp"

namespace coremorph::detail {

/// Finite coordinates in range, valid indices, one UV triple per face; InputError naming `which`.
void check_scan(const FaceScan& f, const std::string& which);
/// Faces, reference, weights (returned normalised to sum 1) and landmark counts.
std::vector<double> checked_inputs(const std::vector<FaceScan>& faces, const CompositeOptions& opt);
/// The template's segments and the texture size.
void check_layout(const std::vector<std::pair<int, int>>& segments, std::size_t landmarks, const CompositeOptions& opt);
/// The image at another size (area-averaged when smaller).
Image resized(const Image& img, int width, int height);
/// The image with `channels` channels (grey spread, alpha opaque).
Image to_channels(const Image& in, int channels);

/// The UV at a point of a mesh, from its triangle's corner UVs.
inline Vec2 corner_uv(const MeshPoint& h, const std::vector<CornerUVs>& uvs) {
  const CornerUVs& c = uvs[std::size_t(h.tri)];
  return h.bary[0] * c[0] + h.bary[1] * c[1] + h.bary[2] * c[2];
}

/// Channel c of an image at pixel position px (bilinear, clamped to the image).
inline double bilinear(const Image& img, Vec2 px, int c) {
  const double x = std::clamp(px.x, 0.0, double(img.width - 1)), y = std::clamp(px.y, 0.0, double(img.height - 1));
  const int x0 = int(x), y0 = int(y), x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int xx, int yy) { return double(img.pixels[(std::size_t(yy) * img.width + xx) * img.channels + c]); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

/// A UV coordinate (v up) as a pixel position of a w × h image (x right, y down, texel centres
/// at integers).
inline Vec2 uv_to_pixel(Vec2 uv, int w, int h) { return {uv.x * w - 0.5, (1.0 - uv.y) * h - 0.5}; }

// Calls fn(x, y, l0, l1, l2) for every texel centre of a W × H image inside the triangle
// with these corner UVs, with the centre's barycentric coordinates.
template <class Fn>
void for_each_texel(const CornerUVs& uv, int W, int H, Fn&& fn) {
  Vec2 p[3];
  for (int k = 0; k < 3; ++k) p[k] = uv_to_pixel(uv[k], W, H);
  // Clamped in double first: far UVs must not overflow int.
  auto clamped = [](double v, int hi) { return int(std::clamp(v, 0.0, double(hi))); };
  int x0 = clamped(std::floor(std::min({p[0].x, p[1].x, p[2].x})), W - 1), x1 = clamped(std::ceil(std::max({p[0].x, p[1].x, p[2].x})), W - 1);
  int y0 = clamped(std::floor(std::min({p[0].y, p[1].y, p[2].y})), H - 1), y1 = clamped(std::ceil(std::max({p[0].y, p[1].y, p[2].y})), H - 1);
  double det = cross(p[1] - p[0], p[2] - p[0]);
  if (det == 0) return;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      Vec2 q{double(x), double(y)};
      double l1 = cross(q - p[0], p[2] - p[0]) / det, l2 = cross(p[1] - p[0], q - p[0]) / det, l0 = 1 - l1 - l2;
      if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
      fn(x, y, l0, l1, l2);
    }
}


}  // namespace coremorph::detail

#pragma once
// Beier–Neely feature-based warping (report §7.2.2) for points and images.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph {

/// A directed feature segment p → q.
struct Segment {
  Vec2 p, q;
};

/// Weights w = (length^p / (a + dist))^b. `a` is a fraction of the segments' extent, so
/// the warp does not depend on the units. A small `a` holds points on a segment to it
/// (feature points land within a pixel); b and p follow Beier and Neely's suggested ranges.
struct WarpParams {
  double a = 0.001, b = 2.0, p = 0.5;
};

/// An image: h rows of w pixels of c channels (uint8), row-major.
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;
};

/// Maps point x from the layout of segments `from` to the layout of segments `to`.
/// from, to: the same number of corresponding segments (≥ 1). Throws InputError for unequal
/// or no segments, a zero-length or non-finite segment, bad params, or a non-finite x.
Vec2 warp_point(Vec2 x, const std::vector<Segment>& from, const std::vector<Segment>& to, const WarpParams& params);

/// warp_point for every point of xs (#X×2), with the segments checked and prepared once.
std::vector<Vec2> warp_points(const std::vector<Vec2>& xs, const std::vector<Segment>& from,
                              const std::vector<Segment>& to, const WarpParams& params);

/// Reverse-mapping warp: the output (width×height) has its features on `dst`; each output
/// pixel takes its colour from `src` at the point whose features are `src_segments`.
/// The field is computed natively, in parallel, and applied with cv::remap (bilinear, border
/// replicated). field_step > 0: sampled every field_step pixels and interpolated; ≤ 0 (the
/// default): adaptively, in cells split until bilinear interpolation matches the exact field
/// within 0.1 px at each cell's centre and edge midpoints, down to single pixels.
/// Throws InputError for an empty src, a non-positive output size, or bad segments as above.
Image warp_image(const Image& src, const std::vector<Segment>& src_segments, const std::vector<Segment>& dst,
                 int width, int height, const WarpParams& params, int field_step = 0);

/// warp_image for several images of one size through one field (a texture and its mask):
/// the field, the costly part, is computed once. Throws InputError as warp_image does, and
/// for no images or images of different sizes.
std::vector<Image> warp_images(const std::vector<const Image*>& srcs, const std::vector<Segment>& src_segments,
                               const std::vector<Segment>& dst, int width, int height, const WarpParams& params,
                               int field_step = 0);

/// Piecewise-affine warp: each output pixel inside a target triangle (dst_points, triangles)
/// takes its colour from src at the same barycentric place in the source triangle
/// (src_points); pixels no triangle covers keep their own place. Bilinear, borders replicated.
/// src_points, dst_points: #P pixel positions (x right, y down), #P ≥ 3; triangles: #T index
/// triples. Throws InputError for an empty src, a non-positive size, unequal or non-finite
/// points, or an index out of range.
Image warp_image_triangles(const Image& src, const std::vector<Vec2>& src_points, const std::vector<Vec2>& dst_points,
                           const std::vector<std::array<int, 3>>& triangles, int width, int height);

}  // namespace coremorph

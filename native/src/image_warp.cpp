#include "coremorph/image_warp.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/parallel.hpp"

namespace coremorph {
namespace {

Vec2 perp(Vec2 d) { return {-d.y, d.x}; }

double extent(const std::vector<Segment>& segs) {
  Vec2 lo = segs[0].p, hi = segs[0].p;
  for (const Segment& s : segs)
    for (Vec2 v : {s.p, s.q}) lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)}, hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  return std::max(distance(lo, hi), 1e-300);
}

struct Warper {
  const std::vector<Segment>& from;
  const std::vector<Segment>& to;
  WarpParams params;
  double scale;

  std::vector<double> strength;  // length^p per segment

  Warper(const std::vector<Segment>& f, const std::vector<Segment>& t, const WarpParams& p)
      : from(f), to(t), params(p), scale(extent(f)) {
    if (f.size() != t.size() || f.empty()) throw InputError("warp needs the same number (≥ 1) of segments on both sides");
    if (!(params.a > 0) || !std::isfinite(params.a) || !std::isfinite(params.b) || !(params.b >= 0) ||
        !std::isfinite(params.p) || !(params.p >= 0))
      throw InputError("warp parameters must be finite with a > 0, b ≥ 0 and p ≥ 0");
    for (const auto* side : {&f, &t})
      for (std::size_t k = 0; k < side->size(); ++k)
        for (Vec2 v : {(*side)[k].p, (*side)[k].q})
          if (!std::isfinite(v.x) || !std::isfinite(v.y) || std::abs(v.x) > detail::kMaxCoordinate ||
              std::abs(v.y) > detail::kMaxCoordinate)
            throw InputError("feature segment " + std::to_string(k) + " has a non-finite or out-of-range coordinate");
    for (std::size_t k = 0; k < f.size(); ++k) {
      // Squared lengths divide: below 1e-100 they underflow (fuzzing found NaN at 1e-300).
      if (!(distance(f[k].p, f[k].q) >= detail::kMinExtent) || !(distance(t[k].p, t[k].q) >= detail::kMinExtent))
        throw InputError("feature segment " + std::to_string(k) + " has zero length (or is shorter than 1e-100)");
      strength.push_back(std::pow(distance(f[k].p, f[k].q), params.p));
      if (!std::isfinite(strength.back())) throw InputError("feature segment " + std::to_string(k) + ": length^p overflows");
    }
  }

  double segment_distance(Vec2 x, std::size_t k) const {
    Vec2 P = from[k].p, Q = from[k].q, d = Q - P;
    double u = dot(x - P, d) / dot(d, d);
    return u < 0 ? distance(x, P) : u > 1 ? distance(x, Q) : std::abs(dot(x - P, perp(d))) / norm(d);
  }

  // Report §7.2.2: (u, v) of x relative to each `from` segment, re-expressed on the `to`
  // segment; the displacements are blended with weights (len^p / (a + dist))^b.
  Vec2 operator()(Vec2 x) const {
    // Weights are taken relative to the largest one, so that (len^p / (a + dist))^b can
    // neither overflow nor underflow to an all-zero sum (fuzzing found NaN from both).
    Vec2 sum{0, 0};
    double wsum = 0;
    const double a = params.a * scale;
    double base_max = 0;
    for (std::size_t k = 0; k < from.size(); ++k) base_max = std::max(base_max, strength[k] / (a + segment_distance(x, k)));
    for (std::size_t k = 0; k < from.size(); ++k) {
      Vec2 P = from[k].p, Q = from[k].q, P2 = to[k].p, Q2 = to[k].q;
      Vec2 d = Q - P, d2 = Q2 - P2;
      double len2 = dot(d, d), len = std::sqrt(len2);
      double u = dot(x - P, d) / len2;
      double v = dot(x - P, perp(d)) / len;
      Vec2 x2 = P2 + u * d2 + (v / norm(d2)) * perp(d2);
      double dist = u < 0 ? distance(x, P) : u > 1 ? distance(x, Q) : std::abs(v);
      double base = strength[k] / (a + dist) / base_max;
      double w = params.b == 2.0 ? base * base : std::pow(base, params.b);
      sum = sum + w * (x2 - x);
      wsum += w;
    }
    return x + (1.0 / wsum) * sum;
  }
};

// src sampled at (map_x, map_y) per output pixel: bilinear, borders replicated.
Image remapped(const Image& src, const cv::Mat& map_x, const cv::Mat& map_y) {
  cv::Mat in(src.height, src.width, CV_8UC(src.channels), const_cast<std::uint8_t*>(src.pixels.data()));
  cv::Mat out;
  cv::remap(in, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  Image result{map_x.cols, map_x.rows, src.channels, {}};
  result.pixels.assign(out.data, out.data + std::size_t(map_x.cols) * map_x.rows * src.channels);
  return result;
}

}  // namespace

Vec2 warp_point(Vec2 x, const std::vector<Segment>& from, const std::vector<Segment>& to, const WarpParams& params) {
  if (!std::isfinite(x.x) || !std::isfinite(x.y)) throw InputError("cannot warp a non-finite point");
  return Warper(from, to, params)(x);
}

Image warp_image(const Image& src, const std::vector<Segment>& src_segments, const std::vector<Segment>& dst,
                 int width, int height, const WarpParams& params, int field_step) {
  if (src.width <= 0 || src.height <= 0 || src.channels <= 0) throw InputError("cannot warp an empty image");
  if (width <= 0 || height <= 0) throw InputError("warp output size must be positive");
  // field_step <= 0: one field sample per 512th of the image (the field is smooth at that
  // scale; feature points still land within a pixel).
  if (field_step <= 0) field_step = std::max(1, std::max(width, height) / 512);
  // Reverse mapping: an output pixel X (features on dst) comes from src at BN(X; dst → src).
  Warper origin(dst, src_segments, params);
  const int fw = (width + field_step - 1) / field_step + 1, fh = (height + field_step - 1) / field_step + 1;
  cv::Mat fx(fh, fw, CV_32F), fy(fh, fw, CV_32F);
  detail::parallel_for(std::size_t(fh), 4, [&](std::size_t row) {
    const int r = int(row);
    for (int c = 0; c < fw; ++c) {
      Vec2 o = origin({double(c * field_step), double(r * field_step)});
      fx.at<float>(r, c) = float(o.x), fy.at<float>(r, c) = float(o.y);
    }
  });
  // Full-resolution maps by bilinear interpolation of the coarse field (samples at pixel
  // positions 0, step, 2·step …, so feature points keep their exact place).
  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  detail::parallel_for(std::size_t(height), 16, [&](std::size_t row) {
      const int y = int(row);
      int r = y / field_step;
      float fr = float(y - r * field_step) / float(field_step);
      for (int x = 0; x < width; ++x) {
        int c = x / field_step;
        float fc = float(x - c * field_step) / float(field_step);
        auto bl = [&](const cv::Mat& f) {
          float top = (1 - fc) * f.at<float>(r, c) + fc * f.at<float>(r, c + 1);
          float bottom = (1 - fc) * f.at<float>(r + 1, c) + fc * f.at<float>(r + 1, c + 1);
          return (1 - fr) * top + fr * bottom;
        };
        map_x.at<float>(y, x) = field_step == 1 ? fx.at<float>(r, c) : bl(fx);
        map_y.at<float>(y, x) = field_step == 1 ? fy.at<float>(r, c) : bl(fy);
      }
  });
  return remapped(src, map_x, map_y);
}

Image warp_image_triangles(const Image& src, const std::vector<Vec2>& src_points, const std::vector<Vec2>& dst_points,
                           const std::vector<std::array<int, 3>>& triangles, int width, int height) {
  if (src.width <= 0 || src.height <= 0 || src.channels <= 0) throw InputError("cannot warp an empty image");
  if (width <= 0 || height <= 0) throw InputError("warp output size must be positive");
  if (src_points.size() != dst_points.size() || src_points.size() < 3)
    throw InputError("a triangle warp needs the same number (≥ 3) of source and target points");
  for (std::size_t k = 0; k < src_points.size(); ++k)
    if (!std::isfinite(src_points[k].x) || !std::isfinite(src_points[k].y) || !std::isfinite(dst_points[k].x) ||
        !std::isfinite(dst_points[k].y))
      throw InputError("warp point " + std::to_string(k) + " is not finite");
  const int n = int(src_points.size());
  for (const auto& t : triangles)
    for (int v : t)
      if (v < 0 || v >= n) throw InputError("a warp triangle refers to point " + std::to_string(v) + " of " + std::to_string(n));
  // Each output pixel inside a target triangle maps back by that triangle's affine map;
  // pixels no triangle covers keep the identity.
  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) map_x.at<float>(y, x) = float(x), map_y.at<float>(y, x) = float(y);
  for (const auto& t : triangles) {
    const Vec2 a = dst_points[t[0]], b = dst_points[t[1]], c = dst_points[t[2]];
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(std::abs(area) > 1e-12)) continue;
    const double eps = 1e-9;  // pixels on a shared edge go to one of its triangles, either is right
    // The bounding box, clamped to the image in double first (far points must not overflow int).
    auto clamped = [](double v, int hi) { return int(std::clamp(v, 0.0, double(hi))); };
    const int x0 = clamped(std::floor(std::min({a.x, b.x, c.x})), width - 1), x1 = clamped(std::ceil(std::max({a.x, b.x, c.x})), width - 1);
    const int y0 = clamped(std::floor(std::min({a.y, b.y, c.y})), height - 1), y1 = clamped(std::ceil(std::max({a.y, b.y, c.y})), height - 1);
    if (std::max({a.x, b.x, c.x}) < 0 || std::min({a.x, b.x, c.x}) > width - 1 || std::max({a.y, b.y, c.y}) < 0 ||
        std::min({a.y, b.y, c.y}) > height - 1)
      continue;  // off the image
    const Vec2 sa = src_points[t[0]], sb = src_points[t[1]], sc = src_points[t[2]];
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double u = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / area;
        const double v = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / area;
        const double w = 1 - u - v;
        if (u < -eps || v < -eps || w < -eps) continue;
        map_x.at<float>(y, x) = float(u * sa.x + v * sb.x + w * sc.x);
        map_y.at<float>(y, x) = float(u * sa.y + v * sb.y + w * sc.y);
      }
  }
  return remapped(src, map_x, map_y);
}

}  // namespace coremorph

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
  // Per segment, once: the `from` segment's direction scaled for u and its unit normal for v,
  // and the `to` segment's unit normal (a point costs a third less without the square roots).
  struct Frame {
    Vec2 P, Q, d_over_len2, n, P2, d2, n2;
  };
  std::vector<Frame> frames;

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
      const Vec2 d = f[k].q - f[k].p, d2 = t[k].q - t[k].p;
      frames.push_back({f[k].p, f[k].q, (1.0 / dot(d, d)) * d, (1.0 / norm(d)) * perp(d), t[k].p, d2, (1.0 / norm(d2)) * perp(d2)});
    }
  }

  // Report §7.2.2: (u, v) of x relative to each `from` segment, re-expressed on the `to`
  // segment; the displacements are blended with weights (len^p / (a + dist))^b.
  Vec2 operator()(Vec2 x) const {
    // Weights are taken relative to the largest one, so that (len^p / (a + dist))^b can
    // neither overflow nor underflow to an all-zero sum (fuzzing found NaN from both).
    constexpr std::size_t kOnStack = 128;
    const std::size_t n = frames.size();
    double stack_u[kOnStack], stack_v[kOnStack], stack_base[kOnStack];
    std::vector<double> heap(n > kOnStack ? 3 * n : 0);
    double *us = n > kOnStack ? heap.data() : stack_u, *vs = n > kOnStack ? us + n : stack_v,
           *bases = n > kOnStack ? vs + n : stack_base;
    const double a = params.a * scale;
    double base_max = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Frame& s = frames[k];
      const Vec2 r = x - s.P;
      const double u = dot(r, s.d_over_len2), v = dot(r, s.n);
      const double dist = u < 0 ? norm(r) : u > 1 ? distance(x, s.Q) : std::abs(v);
      us[k] = u, vs[k] = v, bases[k] = strength[k] / (a + dist);
      base_max = std::max(base_max, bases[k]);
    }
    Vec2 sum{0, 0};
    double wsum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Frame& s = frames[k];
      const Vec2 x2 = s.P2 + us[k] * s.d2 + vs[k] * s.n2;
      const double base = bases[k] / base_max;
      const double w = params.b == 2.0 ? base * base : std::pow(base, params.b);
      sum = sum + w * (x2 - x);
      wsum += w;
    }
    return x + (1.0 / wsum) * sum;
  }
};

// The field sampled every `step` pixels and interpolated bilinearly (samples at 0, step,
// 2·step …, so feature points keep their exact place).
template <class Field>
void uniform_field(const Field& field, int step, cv::Mat& map_x, cv::Mat& map_y) {
  const int width = map_x.cols, height = map_x.rows;
  const int fw = (width + step - 1) / step + 1, fh = (height + step - 1) / step + 1;
  cv::Mat fx(fh, fw, CV_32F), fy(fh, fw, CV_32F);
  detail::parallel_for(std::size_t(fh), 4, [&](std::size_t row) {
    const int r = int(row);
    for (int c = 0; c < fw; ++c) {
      Vec2 o = field({double(c * step), double(r * step)});
      fx.at<float>(r, c) = float(o.x), fy.at<float>(r, c) = float(o.y);
    }
  });
  detail::parallel_for(std::size_t(height), 16, [&](std::size_t row) {
    const int y = int(row);
    int r = y / step;
    float fr = float(y - r * step) / float(step);
    for (int x = 0; x < width; ++x) {
      int c = x / step;
      float fc = float(x - c * step) / float(step);
      auto bl = [&](const cv::Mat& f) {
        float top = (1 - fc) * f.at<float>(r, c) + fc * f.at<float>(r, c + 1);
        float bottom = (1 - fc) * f.at<float>(r + 1, c) + fc * f.at<float>(r + 1, c + 1);
        return (1 - fr) * top + fr * bottom;
      };
      map_x.at<float>(y, x) = step == 1 ? fx.at<float>(r, c) : bl(fx);
      map_y.at<float>(y, x) = step == 1 ? fy.at<float>(r, c) : bl(fy);
    }
  });
}

// The field where it is needed: cells of kCell pixels are split in four while bilinear
// interpolation of their corners misses the exact field by more than kFieldTolerance pixels
// at the cell's centre or an edge midpoint, down to single pixels. The field bends only near
// its segments, so most of the picture is interpolated from few samples.
constexpr int kCell = 32;
constexpr double kFieldTolerance = 0.1;

template <class Field>
void adaptive_field(const Field& field, cv::Mat& map_x, cv::Mat& map_y) {
  const int width = map_x.cols, height = map_x.rows;
  const int cols = (width + kCell - 1) / kCell, rows = (height + kCell - 1) / kCell;
  std::vector<Vec2> corner(std::size_t(cols + 1) * (rows + 1));
  detail::parallel_for(std::size_t(rows + 1), 1, [&](std::size_t r) {
    for (int c = 0; c <= cols; ++c) corner[r * (cols + 1) + c] = field({double(c * kCell), double(r * kCell)});
  });
  auto write = [&](int x0, int y0, int size, Vec2 v00, Vec2 v10, Vec2 v01, Vec2 v11) {
    const double inv = 1.0 / size;
    for (int y = y0; y < std::min(y0 + size, height); ++y) {
      const double fy = (y - y0) * inv;  // the row's ends, then a linear walk along it
      const Vec2 left = v00 + fy * (v01 - v00), step = inv * ((v10 + fy * (v11 - v10)) - left);
      float* mx = map_x.ptr<float>(y);
      float* my = map_y.ptr<float>(y);
      Vec2 o = left;
      for (int x = x0; x < std::min(x0 + size, width); ++x, o = o + step) mx[x] = float(o.x), my[x] = float(o.y);
    }
  };
  // An explicit stack per cell row: recursion depth is only log2(kCell), but this keeps the
  // worker's stack use flat.
  struct Cell { int x0, y0, size; Vec2 v00, v10, v01, v11; };
  detail::parallel_for(std::size_t(rows), 1, [&](std::size_t r) {
    std::vector<Cell> todo;
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = r * (cols + 1) + c;
      todo.push_back({c * kCell, int(r) * kCell, kCell, corner[i], corner[i + 1], corner[i + cols + 1], corner[i + cols + 2]});
      while (!todo.empty()) {
        const Cell cell = todo.back();
        todo.pop_back();
        if (cell.x0 >= width || cell.y0 >= height) continue;
        const int h = cell.size / 2;
        if (h == 0) {
          write(cell.x0, cell.y0, 1, cell.v00, cell.v10, cell.v01, cell.v11);
          continue;
        }
        const double x0 = cell.x0, y0 = cell.y0;
        const Vec2 top = field({x0 + h, y0}), bottom = field({x0 + h, y0 + cell.size}), left = field({x0, y0 + h}),
                   right = field({x0 + cell.size, y0 + h}), centre = field({x0 + h, y0 + h});
        auto miss = [](Vec2 exact, Vec2 guess) { return distance(exact, guess); };
        const double err = std::max({miss(top, 0.5 * (cell.v00 + cell.v10)), miss(bottom, 0.5 * (cell.v01 + cell.v11)),
                                     miss(left, 0.5 * (cell.v00 + cell.v01)), miss(right, 0.5 * (cell.v10 + cell.v11)),
                                     miss(centre, 0.25 * (cell.v00 + cell.v10 + cell.v01 + cell.v11))});
        if (err <= kFieldTolerance) {
          write(cell.x0, cell.y0, cell.size, cell.v00, cell.v10, cell.v01, cell.v11);
          continue;
        }
        todo.push_back({cell.x0, cell.y0, h, cell.v00, top, left, centre});
        todo.push_back({cell.x0 + h, cell.y0, h, top, cell.v10, centre, right});
        todo.push_back({cell.x0, cell.y0 + h, h, left, centre, cell.v01, bottom});
        todo.push_back({cell.x0 + h, cell.y0 + h, h, centre, right, bottom, cell.v11});
      }
    }
  });
}

// src sampled at (map_x, map_y) per output pixel: bilinear, borders replicated.
Image remapped(const Image& src, const cv::Mat& map_x, const cv::Mat& map_y) {
  cv::Mat in(src.height, src.width, CV_8UC(src.channels), const_cast<std::uint8_t*>(src.pixels.data()));
  Image result{map_x.cols, map_x.rows, src.channels,
               std::vector<std::uint8_t>(std::size_t(map_x.cols) * map_x.rows * src.channels)};
  cv::Mat out(result.height, result.width, CV_8UC(src.channels), result.pixels.data());  // remap writes here
  cv::remap(in, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return result;
}

}  // namespace

Vec2 warp_point(Vec2 x, const std::vector<Segment>& from, const std::vector<Segment>& to, const WarpParams& params) {
  return warp_points({x}, from, to, params)[0];
}

std::vector<Vec2> warp_points(const std::vector<Vec2>& xs, const std::vector<Segment>& from,
                              const std::vector<Segment>& to, const WarpParams& params) {
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (!std::isfinite(xs[k].x) || !std::isfinite(xs[k].y))
      throw InputError(xs.size() == 1 ? std::string("cannot warp a non-finite point")
                                      : "cannot warp a non-finite point (" + std::to_string(k) + ")");
  const Warper warper(from, to, params);  // validated and prepared once for all the points
  std::vector<Vec2> out(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) out[k] = warper(xs[k]);
  return out;
}

Image warp_image(const Image& src, const std::vector<Segment>& src_segments, const std::vector<Segment>& dst,
                 int width, int height, const WarpParams& params, int field_step) {
  return std::move(warp_images({&src}, src_segments, dst, width, height, params, field_step)[0]);
}

std::vector<Image> warp_images(const std::vector<const Image*>& srcs, const std::vector<Segment>& src_segments,
                               const std::vector<Segment>& dst, int width, int height, const WarpParams& params,
                               int field_step) {
  if (srcs.empty()) throw InputError("no image to warp");
  for (const Image* src : srcs) {
    if (src->width <= 0 || src->height <= 0 || src->channels <= 0) throw InputError("cannot warp an empty image");
    if (src->width != srcs[0]->width || src->height != srcs[0]->height)
      throw InputError("images warped by one field must have one size");
  }
  if (width <= 0 || height <= 0) throw InputError("warp output size must be positive");
  // Reverse mapping: an output pixel X (features on dst) comes from src at BN(X; dst → src).
  Warper origin(dst, src_segments, params);
  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  if (field_step > 0)
    uniform_field(origin, field_step, map_x, map_y);
  else
    adaptive_field(origin, map_x, map_y);
  std::vector<Image> out;
  for (const Image* src : srcs) out.push_back(remapped(*src, map_x, map_y));
  return out;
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

#include "coremorph/silhouette.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "coremorph/errors.hpp"

namespace coremorph {

std::vector<Vec2> silhouette(const std::vector<Vec2>& points, const std::vector<std::array<int, 3>>& triangles,
                             int resolution, double tolerance) {
  if (points.empty() || triangles.empty()) throw InputError("silhouette needs points and triangles");
  if (resolution < 16 || resolution > 8192) throw InputError("silhouette resolution must be in [16, 8192]");
  if (!(tolerance >= 0) || !std::isfinite(tolerance)) throw InputError("silhouette tolerance must be ≥ 0");
  Vec2 lo = points[0], hi = points[0];
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError("silhouette: point " + std::to_string(i) + " is not finite");
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  if (!(extent > 0)) throw InputError("silhouette: the points span no area");
  // Cell size and a two-cell margin, so the contour never touches the image border.
  const double cell = extent / (resolution - 4);
  const int w = int(std::ceil((hi.x - lo.x) / cell)) + 4, h = int(std::ceil((hi.y - lo.y) / cell)) + 4;
  auto to_pixel = [&](Vec2 p) { return cv::Point2d((p.x - lo.x) / cell + 2, (hi.y - p.y) / cell + 2); };
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8U);
  const int n = int(points.size());
  constexpr int shift = 8;  // sub-pixel vertex positions
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    cv::Point tri[3];
    for (int k = 0; k < 3; ++k) {
      int i = triangles[t][k];
      if (i < 0 || i >= n) throw InputError("silhouette: triangle " + std::to_string(t) + " refers to a missing point");
      cv::Point2d q = to_pixel(points[i]);
      tri[k] = cv::Point(int(std::lround(q.x * (1 << shift))), int(std::lround(q.y * (1 << shift))));
    }
    cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255), cv::LINE_8, shift);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) throw InputError("silhouette: the triangles cover no pixel");
  auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return std::abs(cv::contourArea(a)) < std::abs(cv::contourArea(b));
  });
  std::vector<cv::Point> simplified;
  cv::approxPolyDP(*largest, simplified, tolerance, true);
  if (simplified.size() < 3) throw InputError("silhouette: the outline is smaller than a pixel");
  std::vector<Vec2> out;
  for (const cv::Point& p : simplified) out.push_back({lo.x + (p.x - 2 + 0.5) * cell, hi.y - (p.y - 2 + 0.5) * cell});
  double area = 0;
  for (std::size_t i = 0; i < out.size(); ++i) area += cross(out[i], out[(i + 1) % out.size()]);
  if (area < 0) std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace coremorph

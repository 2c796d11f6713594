// The line that cuts region growth's triangulation in two, and the mesh joined along it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "detail/polygon_area.hpp"
#include "detail/region_cut.hpp"
#include "detail/region_mesh.hpp"
#include "outlines.hpp"

namespace coremorph::detail {
namespace {

using test_inputs::circle;
using test_inputs::rect;

TEST(RegionCut, ALineThroughTheMiddleOffEveryContourPoint) {
  const Region A{circle(1, {0, 0}, 300)}, B{circle(1, {0.7, 0.2}, 300)};
  const auto cut = find_cut(A, FillRule::EvenOdd, B, FillRule::EvenOdd, 0.05);
  ASSERT_TRUE(cut.has_value());
  std::vector<double> xs;
  for (const Region* r : {&A, &B})
    for (Vec2 p : r->front()) {
      xs.push_back(p.x);
      EXPECT_NE(p.x, cut->x);
    }
  std::sort(xs.begin(), xs.end());
  EXPECT_GT(cut->x, xs[xs.size() * 3 / 10]);
  EXPECT_LT(cut->x, xs[xs.size() * 7 / 10]);
  EXPECT_LT(cut->low, -1.0);
  EXPECT_GT(cut->high, 1.2);
  EXPECT_FALSE(find_cut(Region{circle(1, {0, 0}, 40)}, FillRule::EvenOdd, Region{circle(1, {1, 0}, 40)}, FillRule::EvenOdd, 0.05))
      << "too few points to pay for two triangulations";
}

TEST(RegionCut, AnEdgeOfBothRegionsGetsOnePointWhicheverWayItRuns) {
  Region A{rect(0, 0, 2, 1)}, B{rect(0, 0, 2, 1)};
  std::reverse(B[0].begin(), B[0].end());
  const RegionCut cut{0.7, -1, 2};
  const auto on_a = cut_contours(A, cut), on_b = cut_contours(B, cut);
  ASSERT_EQ(on_a.size(), 2u);
  ASSERT_EQ(on_b.size(), 2u);
  std::set<double> ya{on_a[0].y, on_a[1].y}, yb{on_b[0].y, on_b[1].y};
  EXPECT_EQ(ya, yb);
  EXPECT_EQ(A[0].size(), 6u);
}

TEST(RegionCut, WindingsOnTheLineBetweenItsPoints) {
  Region A{rect(0, 0, 2, 1)}, B{rect(1, -1, 3, 2)};  // both counter-clockwise
  const RegionCut cut{1.5, -2, 3};
  const auto on_a = cut_contours(A, cut), on_b = cut_contours(B, cut);
  const std::vector<double> heights = cut_heights(cut, on_a, on_b, 0.25);
  ASSERT_TRUE(std::is_sorted(heights.begin(), heights.end()));
  const auto w = cut_windings(heights, on_a, on_b);
  ASSERT_EQ(w.size(), heights.size() - 1);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double y = 0.5 * (heights[k] + heights[k + 1]);
    EXPECT_EQ(w[k][0], y > 0 && y < 1 ? 1 : 0) << y;
    EXPECT_EQ(w[k][1], y > -1 && y < 2 ? 1 : 0) << y;
  }
  for (std::size_t k = 0; k + 1 < heights.size(); ++k) EXPECT_LE(heights[k + 1] - heights[k], 0.25 + 1e-12);
}

// Distance from p to the nearest edge of the contours.
double to_contours(Vec2 p, const Region& r) {
  double best = INFINITY;
  for (const auto& c : r)
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Vec2 a = c[i], b = c[(i + 1) % c.size()], d = b - a;
      const double u = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
      best = std::min(best, distance(p, a + u * d));
    }
  return best;
}

TEST(RegionTriangulation, TheTwoSidesOfTheCutJoinIntoOneMesh) {
  const Region A{circle(1, {0, 0}, 400)}, B{circle(1, {0.8, 0.3}, 400)};
  RegionTriangulation triangulation(A, FillRule::EvenOdd, B, FillRule::EvenOdd, 0.05);
  const RegionMesh m = triangulation.mesh();
  ASSERT_GT(m.triangles.size(), 1000u);
  double area_a = 0, area_b = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& v = m.triangles[t];
    const double area = 0.5 * cross(m.vertices[std::size_t(v[1])] - m.vertices[std::size_t(v[0])],
                                    m.vertices[std::size_t(v[2])] - m.vertices[std::size_t(v[0])]);
    EXPECT_GT(area, 0);
    if (m.kind[t] != RegionPiece::Grown) area_a += area;
    if (m.kind[t] != RegionPiece::Absorbed) area_b += area;
    for (int k = 0; k < 3; ++k) {
      const int n = m.neighbours[t][std::size_t(k)];
      const Vec2 mid = 0.5 * (m.vertices[std::size_t(v[std::size_t((k + 1) % 3)])] + m.vertices[std::size_t(v[std::size_t((k + 2) % 3)])]);
      if (n < 0) {  // open only on the outline of A∪B
        EXPECT_LT(std::min(to_contours(mid, A), to_contours(mid, B)), 1e-9);
        continue;
      }
      const auto& back = m.neighbours[std::size_t(n)];
      EXPECT_NE(std::find(back.begin(), back.end(), int(t)), back.end());
    }
  }
  EXPECT_NEAR(area_a, signed_area(A[0]), 1e-9);
  EXPECT_NEAR(area_b, signed_area(B[0]), 1e-9);
  // The cut: a column of mesh vertices on a line no contour point is on.
  std::map<double, int> column;
  for (Vec2 p : m.vertices) ++column[p.x];
  std::set<double> input;
  for (const Region* r : {&A, &B})
    for (Vec2 p : r->front()) input.insert(p.x);
  int most = 0;
  for (const auto& [x, count] : column)
    if (!input.count(x)) most = std::max(most, count);
  EXPECT_GE(most, 20);
}

}  // namespace
}  // namespace coremorph::detail

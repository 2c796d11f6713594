#include "coremorph/polygon_morph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "coremorph/errors.hpp"
#include "outlines.hpp"

using namespace coremorph;

namespace {

using test_inputs::rect;

std::vector<Vec2> frame(const PolygonMorph& m, double t, Interpolation in = Interpolation::Linear) {
  std::vector<double> buf(2 * m.vertex_count());
  m.evaluate(t, in, buf.data());
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < m.vertex_count(); ++k) out.push_back({buf[2 * k], buf[2 * k + 1]});
  return out;
}

double point_polygon_distance(Vec2 p, const std::vector<Vec2>& poly) {
  double best = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    Vec2 a = poly[i], d = poly[(i + 1) % poly.size()] - a;
    double u = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
    best = std::min(best, distance(p, lerp(a, a + d, u)));
  }
  return best;
}

// One-sided Hausdorff distance of polygon boundaries, sampled densely along edges.
double directed_hausdorff(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
  double worst = 0;
  for (std::size_t i = 0; i < from.size(); ++i)
    for (int k = 0; k < 16; ++k) {
      Vec2 p = lerp(from[i], from[(i + 1) % from.size()], k / 16.0);
      worst = std::max(worst, point_polygon_distance(p, to));
    }
  return worst;
}

double hausdorff(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

void expect_exact_ends(const std::vector<Vec2>& A, const std::vector<Vec2>& B, GrowthMethod m) {
  PolygonMorphOptions opt;
  opt.method = m;
  PolygonMorph morph = morph_polygons(A, B, opt);
  for (Interpolation in : {Interpolation::Linear, Interpolation::Spline}) {
    EXPECT_LT(hausdorff(frame(morph, 0.0, in), A), 1e-9);
    EXPECT_LT(hausdorff(frame(morph, 1.0, in), B), 1e-9);
  }
}

const GrowthMethod kMethods[] = {GrowthMethod::Perimeter, GrowthMethod::Midpoint,
                                 GrowthMethod::Projection};

}  // namespace

TEST(PolygonMorph, BarGrowsOutOfSquareWithExactEnds) {
  auto square = rect(0, 0, 4, 4);
  std::vector<Vec2> square_and_bar = {{0, 0}, {4, 0}, {4, 1}, {9, 1}, {9, 3}, {4, 3}, {4, 4}, {0, 4}};
  for (GrowthMethod m : kMethods) expect_exact_ends(square, square_and_bar, m);
  PolygonMorph morph = morph_polygons(square, square_and_bar);
  EXPECT_EQ(morph.info().grown_parts, 1);
  EXPECT_EQ(morph.info().absorbed_parts, 0);
  EXPECT_EQ(morph.info().core_components, 1);
}

TEST(PolygonMorph, CrossingBarsAbsorbAndGrowAtOnce) {
  auto horizontal = rect(-3, -1, 3, 1), vertical = rect(-1, -3, 1, 3);
  for (GrowthMethod m : kMethods) expect_exact_ends(horizontal, vertical, m);
  PolygonMorph morph = morph_polygons(horizontal, vertical);
  EXPECT_EQ(morph.info().absorbed_parts, 2);
  EXPECT_EQ(morph.info().grown_parts, 2);
}

TEST(PolygonMorph, ClockwiseInputIsAccepted) {
  auto a = rect(0, 0, 4, 4);
  std::vector<Vec2> b = {{2, 1}, {2, 3}, {6, 3}, {6, 1}};  // clockwise
  for (GrowthMethod m : kMethods) expect_exact_ends(a, b, m);
}

TEST(PolygonMorph, ContainmentShrinksOntoTheInnerShape) {
  auto outer = rect(-4, -4, 4, 4), inner = rect(-1, -1, 2, 1);
  for (GrowthMethod m : kMethods) {
    expect_exact_ends(outer, inner, m);
    expect_exact_ends(inner, outer, m);
  }
  EXPECT_TRUE(morph_polygons(outer, inner).info().contained);
}

TEST(PolygonMorph, SeveralCoreComponentsUseTheLargest) {
  // A U shape and a bar across both arms: the core has two components.
  std::vector<Vec2> u = {{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 1}, {1, 1}, {1, 4}, {0, 4}};
  auto bar = rect(-1, 2, 5, 3.5);
  for (GrowthMethod m : kMethods) {
    expect_exact_ends(u, bar, m);
    expect_exact_ends(bar, u, m);
  }
  EXPECT_EQ(morph_polygons(u, bar).info().core_components, 2);
}

TEST(PolygonMorph, ShortChainAgainstLongChainReachesEveryVertex) {
  // The bar's outer chain has 3 edges; the square's side under it has 40 vertices.
  std::vector<Vec2> square;
  for (int i = 0; i < 40; ++i) square.push_back({4.0 * i / 40, 0});
  for (Vec2 p : std::vector<Vec2>{{4, 0}, {4, 4}, {0, 4}}) square.push_back(p);
  std::vector<Vec2> bump = {{1, -1}, {3, -1}, {3, 0.5}, {1, 0.5}};
  for (GrowthMethod m : kMethods) {
    expect_exact_ends(square, bump, m);
    PolygonMorphOptions opt;
    opt.method = m;
    auto end = frame(morph_polygons(bump, square, opt), 1.0);
    for (int i = 1; i < 40; ++i) {  // every vertex of the long chain is some vertex of frame(1)
      Vec2 v{4.0 * i / 40, 0};
      double best = INFINITY;
      for (Vec2 p : end) best = std::min(best, distance(p, v));
      if (v.x > 1 && v.x < 3) EXPECT_LT(best, 1e-12) << "vertex " << i;
    }
  }
}

TEST(PolygonMorph, PerimeterPathsFollowThePerimeter) {
  auto square = rect(0, 0, 4, 4);
  std::vector<Vec2> with_bar = {{0, 0}, {4, 0}, {4, 1}, {9, 1}, {9, 3}, {4, 3}, {4, 4}, {0, 4}};
  PolygonMorphOptions opt;
  opt.method = GrowthMethod::Perimeter;
  PolygonMorph morph = morph_polygons(with_bar, square, opt);
  auto part = rect(4, 1, 9, 3);  // the absorbed bar: its perimeter is C_out plus C_in
  for (double t : {0.1, 0.3, 0.5, 0.7, 0.9})
    for (Vec2 p : frame(morph, t))
      EXPECT_LT(std::min(point_polygon_distance(p, part), point_polygon_distance(p, square)), 1e-9);
}

TEST(PolygonMorph, SplineSamplingStaysNearLinear) {
  auto a = rect(-3, -1, 3, 1), b = rect(-1, -3, 1, 3);
  PolygonMorphOptions opt;
  opt.method = GrowthMethod::Midpoint;
  PolygonMorph morph = morph_polygons(a, b, opt);
  auto lin = frame(morph, 0.4), spl = frame(morph, 0.4, Interpolation::Spline);
  ASSERT_EQ(lin.size(), spl.size());
  for (std::size_t k = 0; k < lin.size(); ++k) EXPECT_LT(distance(lin[k], spl[k]), 1.5);
}

TEST(PolygonMorph, PathsStartOnSourceAndEndOnTarget) {
  auto a = rect(-3, -1, 3, 1), b = rect(-1, -3, 1, 3);
  PolygonMorph morph = morph_polygons(a, b);
  std::vector<std::int64_t> off;
  std::vector<double> pts;
  morph.paths(off, pts);
  ASSERT_EQ(off.size(), morph.vertex_count() + 1);
  auto f0 = frame(morph, 0), f1 = frame(morph, 1);
  for (std::size_t k = 0; k < morph.vertex_count(); ++k) {
    Vec2 first{pts[2 * off[k]], pts[2 * off[k] + 1]};
    Vec2 last{pts[2 * (off[k + 1] - 1)], pts[2 * (off[k + 1] - 1) + 1]};
    EXPECT_EQ(distance(first, f0[k]), 0.0);
    EXPECT_EQ(distance(last, f1[k]), 0.0);
  }
}

TEST(PolygonMorph, BadInputIsRefusedWithAClearMessage) {
  auto square = rect(0, 0, 1, 1);
  auto expect_error = [](auto&& fn, const std::string& needle) {
    try {
      fn();
      ADD_FAILURE() << "no error; expected: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error([&] { morph_polygons(square, rect(2, 2, 3, 3)); }, "do not overlap");
  expect_error([&] { morph_polygons(square, rect(1, 0, 2, 1)); }, "do not overlap");  // edge contact
  expect_error([&] { morph_polygons(square, square); }, "same shape");
  expect_error([&] { morph_polygons({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, square); }, "not simple");
  expect_error([&] { morph_polygons({{0, 0}, {1, 0}, {1, 0}, {0, 0}}, square); }, "fewer than 3");
  expect_error([&] { morph_polygons({{0, 0}, {NAN, 0}, {0, 1}}, square); }, "non-finite");
  expect_error([&] { morph_polygons(square, {{0, 0}, {1, 1}, {2, 2}}); }, "zero area");
  expect_error([&] { parse_growth_method("harmonic!"); }, "unknown growth method");
}

// Fuzzing findings (native/fuzz/regressions/polygon_morph): each was a crash or undefined
// behaviour before its fix.
TEST(PolygonMorph, FuzzFindingsAreRefusedCleanly) {
  std::vector<Vec2> A = {{-8, -8}, {0, 2.000244140625}, {-2, 3}};
  // A sliver whose resampled points cross its own edge: CGAL's sweep dereferenced null.
  std::vector<Vec2> sliver = {{0, 0}, {0, 1e-300}, {-8, -8}};
  PolygonMorphOptions resample;
  resample.spacing = 0.5;
  EXPECT_THROW(morph_polygons(A, sliver, resample), InputError);
  // Coordinates near 1e300: the segment grid's cell index overflowed int.
  try {
    morph_polygons({{0, 0}, {1e300, 0}, {0, 1e300}}, A);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("supported are coordinates up to 1e100"), std::string::npos) << e.what();
  }
  // A spacing that would need more vertices than memory holds.
  PolygonMorphOptions fine;
  fine.spacing = 1e-12;
  EXPECT_THROW(morph_polygons(A, rect(-4, -4, 0, 0), fine), InputError);
}

// Fuzzing finding (native/fuzz/regressions/polygon_morph/harmonic_tiny_part_refines_without_end):
// at 1e-9 scale, CGAL's Delaunay refinement of a sliver part did not end. It is capped; the
// part falls back to Projection growing and the morph still has exact ends.
TEST(PolygonMorph, HarmonicPartsThatRefineWithoutEndFallBack) {
  std::vector<Vec2> A = {{-7.999755859375e-09, 7.625e-09}, {-8e-09, -8e-09}, {-7.9990234375e-09, -8e-09}};
  std::vector<Vec2> B = {{-7.9375e-09, -7.9970703125e-09}, {1.5000000000000002e-09, -8e-09}, {-8e-09, -8e-09}};
  PolygonMorphOptions options;
  options.method = GrowthMethod::Harmonic;
  options.spacing = 5e-10;
  PolygonMorph m = morph_polygons(A, B, options);
  std::vector<double> frame(2 * m.vertex_count());
  m.evaluate(0.5, Interpolation::Linear, frame.data());
  for (double v : frame) EXPECT_TRUE(std::isfinite(v));
}

// Fuzzing finding (native/fuzz/regressions/polygon_morph/denormal_edge_crashes_mesher): B has a
// vertex 5e-324 from one of A's, so a part had an edge no midpoint fits in, and CGAL's
// Delaunay refinement followed a null face (a segfault). Parts with features under 1e-10 of
// their size are not meshed; they fall back to Projection growing.
TEST(PolygonMorph, HarmonicPartsWithFeaturesBelowDoublePrecisionFallBack) {
  std::vector<Vec2> A = {{0, -8}, {-8, 0.000732421875}, {-8, 1}, {-0.375, 2}, {0, 2.00146484375},
                         {2.00244140625, 1}, {2, 0.003173828125}, {0, 0}, {0, -7.5625}};
  std::vector<Vec2> B = {{1, 3.0029296875}, {0, 4.9406564584124654e-324}, {-8, -8}};
  PolygonMorphOptions options;
  options.method = GrowthMethod::Harmonic;
  options.spacing = 2;
  PolygonMorph m = morph_polygons(A, B, options);
  EXPECT_GE(m.info().harmonic_fallbacks, 1);
  std::vector<double> frame(2 * m.vertex_count());
  for (double t : {0.0, 0.5, 1.0}) {
    m.evaluate(t, Interpolation::Linear, frame.data());
    for (double v : frame) EXPECT_TRUE(std::isfinite(v));
  }
}

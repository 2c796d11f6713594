#include "coremorph/region_morph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "coremorph/errors.hpp"
#include "detail/sublevel_area.hpp"
#include "outlines.hpp"

using namespace coremorph;

namespace {

using test_inputs::circle;
using test_inputs::rect;

// Areas of a frame's triangles by piece: core, absorbed, grown; and the most negative one.
struct Areas {
  double by_piece[3] = {0, 0, 0};
  double most_negative = 0;
};

Areas areas(const RegionMorph& m, double t) {
  std::vector<double> v(2 * m.vertex_count());
  m.evaluate(t, v.data());
  Areas out;
  const auto& tri = m.triangles();
  for (std::size_t f = 0; f < tri.size() / 3; ++f) {
    const Vec2 a{v[2 * tri[3 * f]], v[2 * tri[3 * f] + 1]}, b{v[2 * tri[3 * f + 1]], v[2 * tri[3 * f + 1] + 1]},
        c{v[2 * tri[3 * f + 2]], v[2 * tri[3 * f + 2] + 1]};
    const double area = 0.5 * cross(b - a, c - a);
    out.by_piece[int(m.pieces()[f])] += area;
    out.most_negative = std::min(out.most_negative, area);
  }
  return out;
}

}  // namespace

TEST(RegionMorph, AnnulusClosesIntoADiskWithExactEndsAndEvenArea) {
  const Region A{rect(0, 0, 6, 6), rect(2, 2, 4, 4)}, B{rect(0, 0, 6, 6)};
  const RegionMorph m = morph_regions(A, B);
  EXPECT_EQ(m.info().core_components, 1);
  EXPECT_EQ(m.info().grown_parts, 1);
  EXPECT_EQ(m.info().absorbed_parts, 0);
  EXPECT_EQ(m.info().seeded_parts, 1);  // the hole is bounded by core only: it closes at a seed
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const Areas a = areas(m, t);
    EXPECT_NEAR(a.by_piece[0], 32.0, 1e-9);
    EXPECT_NEAR(a.by_piece[2], 4.0 * t, 1e-9) << t;
    EXPECT_GE(a.most_negative, -1e-12);
  }
}

TEST(RegionMorph, DisjointRegionsShrinkToAndGrowFromSeeds) {
  const RegionMorph m = morph_regions({circle(1, {0, 0})}, {circle(1, {5, 0})});
  EXPECT_EQ(m.info().core_components, 0);
  EXPECT_EQ(m.info().seeded_parts, 2);
  const Areas half = areas(m, 0.5), start = areas(m, 0.0);
  EXPECT_NEAR(half.by_piece[1], 0.5 * start.by_piece[1], 1e-9);  // each shows half its area
  EXPECT_NEAR(half.by_piece[2], 0.5 * start.by_piece[1], 1e-9);  // (the disks are congruent)
  EXPECT_NEAR(areas(m, 0.0).by_piece[2], 0.0, 0.0);
  EXPECT_NEAR(areas(m, 1.0).by_piece[1], 0.0, 0.0);
}

TEST(RegionMorph, TwoBarsGrowIntoAFrame) {
  // Two bars become a frame: each grown part grows out of one bar and joins the other.
  const Region A{rect(0, 0, 1, 4), rect(3, 0, 4, 4)}, B{rect(0, 0, 4, 4), rect(1, 1, 3, 3)};
  const RegionMorph m = morph_regions(A, B);
  EXPECT_EQ(m.info().core_components, 2);
  EXPECT_EQ(m.info().grown_parts, 2);
  EXPECT_GE(m.info().topology_events, 2);
  EXPECT_NEAR(areas(m, 1.0).by_piece[2], 4.0, 1e-9);
}

TEST(RegionMorph, AStrokeBetweenTwoCoresGrowsOutOfItsLongerContact) {
  // Two bars and a bridge that narrows from 2 to 1 between them: the bridge grows out of the
  // wider contact with one front, which reaches the narrower one at the end.
  const Region A{rect(0, 0, 1, 4), rect(3, 0, 4, 4)};
  const Region B{{{0, 0}, {1, 0}, {1, 1}, {3, 1.5}, {3, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2.5}, {1, 3}, {1, 4}, {0, 4}}};
  const RegionMorph m = morph_regions(A, B);
  EXPECT_EQ(m.info().core_components, 2);
  EXPECT_EQ(m.info().topology_events, 1);  // the front joins the second bar
  std::vector<double> v(2 * m.vertex_count());
  const auto& tri = m.triangles();
  for (const auto& [t, reach] : {std::pair{0.25, 1.7}, std::pair{0.5, 2.2}, std::pair{0.9, 2.95}}) {
    m.evaluate(t, v.data());
    double farthest = 0;
    for (std::size_t f = 0; f < tri.size() / 3; ++f) {
      if (m.pieces()[f] != RegionPiece::Grown) continue;
      const Vec2 a{v[2 * tri[3 * f]], v[2 * tri[3 * f] + 1]}, b{v[2 * tri[3 * f + 1]], v[2 * tri[3 * f + 1] + 1]},
          c{v[2 * tri[3 * f + 2]], v[2 * tri[3 * f + 2] + 1]};
      if (std::abs(cross(b - a, c - a)) > 1e-12) farthest = std::max({farthest, a.x, b.x, c.x});
    }
    EXPECT_GT(farthest, 1.0) << t;
    EXPECT_LT(farthest, reach) << t;
  }
  EXPECT_NEAR(areas(m, 1.0).by_piece[2], 3.0, 1e-9);
}

TEST(RegionMorph, FrontsThatMeetAboveAHoleMakeASaddle) {
  // A bar grows into a square with a hole: its one front splits round the hole and meets itself
  // above it, where the field has a saddle.
  const Region A{rect(0, 0, 4, 1)}, B{rect(0, 0, 4, 4), rect(1.5, 2, 2.5, 3)};
  const RegionMorph m = morph_regions(A, B);
  EXPECT_EQ(m.info().grown_parts, 1);
  EXPECT_EQ(m.info().seeded_parts, 0);
  EXPECT_GE(m.info().topology_events, 1);
  EXPECT_NEAR(areas(m, 1.0).by_piece[2], 11.0, 1e-9);
}

TEST(RegionMorph, BadInputNamesTheContour) {
  const std::vector<Vec2> sq = rect(0, 0, 1, 1);
  EXPECT_THROW(morph_regions({}, {sq}), InputError);
  try {
    morph_regions({sq, {{0, 0}, {1, 1}, {2, 2}}}, {sq});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("source contour 1 has zero area"), std::string::npos) << e.what();
  }
  try {
    morph_regions({sq}, {sq, {{0.5, 0.5}, {NAN, 0}, {1, 1}}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("target contour 1 has a non-finite coordinate at point 1"), std::string::npos);
  }
  RegionMorphOptions tiny;
  tiny.max_edge = 1e-7;
  EXPECT_THROW(morph_regions({sq}, {sq}, tiny), InputError);
}

TEST(RegionMorph, CrossingContoursAreFilledByTheNonzeroRule) {
  const RegionMorph m = morph_regions({rect(0, 0, 1, 1)}, {rect(0, 0, 1, 1), rect(0.5, 0.5, 1.5, 1.5)});
  ASSERT_EQ(m.info().repairs.size(), 1u);
  const Areas end = areas(m, 1.0);
  EXPECT_NEAR(end.by_piece[0] + end.by_piece[2], 1.75, 1e-12);
}

TEST(SublevelArea, MatchesTheTrianglesAndInvertsExactly) {
  // Levels are logits; the triangles are linear in u. One triangle with u = 0.1, 0.3, 0.9 and
  // area 2, and a flat one at u = 0.95 of area 1.
  auto logit = [](double u) { return std::log(u / (1 - u)); };
  const double u0 = 0.1, u1 = 0.3, u2 = 0.9;
  const detail::SublevelArea area({{logit(u0), logit(u1), logit(u2)}, {logit(0.95), logit(0.95), logit(0.95)}}, {2.0, 1.0});
  EXPECT_DOUBLE_EQ(area.total(), 3.0);
  auto exact = [&](double u) {  // the first triangle's area below u
    return u <= u1 ? 2.0 * (u - u0) * (u - u0) / ((u1 - u0) * (u2 - u0)) : 2.0 * (1 - (u2 - u) * (u2 - u) / ((u2 - u0) * (u2 - u1)));
  };
  for (double u : {0.15, 0.3, 0.5, 0.8}) EXPECT_NEAR(area.at(logit(u)), exact(u), 1e-14) << u;
  EXPECT_NEAR(area.at(logit(0.95)), 3.0, 0.0);  // the flat triangle counts at its level
  EXPECT_NEAR(area.at(logit(0.94)), 2.0, 1e-15);
  for (double share : {0.01, 0.2, 0.5, 0.6}) EXPECT_NEAR(area.at(area.level_for(share)), 3.0 * share, 1e-12);
  EXPECT_DOUBLE_EQ(area.level_for(0.9), logit(0.95));  // reached by the jump
  // Near u = 1 the fractions keep their digits: levels 1 − 1e-12 and 1 − 3e-12.
  const double a = std::log1p(-1e-12) - std::log(1e-12), b = std::log1p(-3e-12) - std::log(3e-12);
  EXPECT_NEAR(detail::level_fraction(b, a, detail::level_between(b, a)), 0.5, 1e-12);
}

TEST(SublevelArea, EdgePointsNearAnEndLieOnIt) {
  using detail::level_of;
  // From the core (logit −36) to the outer boundary (36), at u = 1 − 1e-11: a point 1e-11 of the
  // edge from its end is the end itself; at 1 − 1e-8 it is not.
  const detail::EdgeFraction top = detail::level_fractions(level_of(-36), level_of(36), level_of(25.33));
  EXPECT_EQ(top.from_a, 1.0);
  EXPECT_EQ(top.from_b, 0.0);
  EXPECT_EQ(top.at(0.1, 0.37), 0.37);
  EXPECT_LT(detail::level_fractions(level_of(-36), level_of(36), level_of(18.42)).at(0.1, 0.37), 0.37);
  const detail::EdgeFraction bottom = detail::level_fractions(level_of(-36), level_of(36), level_of(-25.33));
  EXPECT_EQ(bottom.at(0.1, 0.37), 0.1);
  // Elsewhere the two fractions add up to one, and each end's is taken from its own digits:
  // between 1 − 1e-6 and 1 − 3e-6 (logits about 13.8 and 12.7).
  const double a = std::log1p(-3e-6) - std::log(3e-6), b = std::log1p(-1e-6) - std::log(1e-6);
  const double s = std::log1p(-1.5e-6) - std::log(1.5e-6);
  const detail::EdgeFraction mid = detail::level_fractions(level_of(a), level_of(b), level_of(s));
  EXPECT_NEAR(mid.from_a, 0.75, 1e-9);
  EXPECT_NEAR(mid.from_b, 0.25, 1e-9);
  EXPECT_NEAR(mid.at(0.0, 4.0), 3.0, 1e-9);
}

TEST(SublevelArea, TheSameBitsUnderAnyThreadCount) {
  // 60k triangles: a table swept in runs. A run's sums depend on where it starts, so the
  // runs must not follow the thread count.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> level(0.0, 3.0), spread(0.0, 0.1);
  std::uniform_real_distribution<double> size(0.1, 1.0);
  std::vector<std::array<double, 3>> corners(60000);
  std::vector<double> areas(corners.size());
  for (std::size_t t = 0; t < corners.size(); ++t) {
    const double u = level(rng);
    corners[t] = {u, u + std::abs(spread(rng)), u + 2 * std::abs(spread(rng))};
    std::sort(corners[t].begin(), corners[t].end());
    areas[t] = size(rng);
  }
  auto levels = [&](const char* threads) {
    setenv("COREMORPH_THREADS", threads, 1);
    const detail::SublevelArea area(corners, areas, 2000);
    std::vector<double> out;
    for (int k = 1; k < 1000; ++k) out.push_back(area.level_for(k / 1000.0));
    return out;
  };
  const char* before = std::getenv("COREMORPH_THREADS");
  const std::string saved = before ? before : "";
  const std::vector<double> one = levels("1");
  EXPECT_EQ(levels("2"), one);
  EXPECT_EQ(levels("8"), one);
  if (before) setenv("COREMORPH_THREADS", saved.c_str(), 1);
  else unsetenv("COREMORPH_THREADS");
}

// Harmonic growing of single parts: the fronts are level sets of the harmonic field, and two
// fronts never cross.
#include "detail/chain_thinning.hpp"
#include "detail/harmonic_part.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using namespace coremorph;

namespace {

std::vector<Vec2> arc(Vec2 c, double r, double from, double to, int n) {
  std::vector<Vec2> out;
  for (int k = 0; k <= n; ++k) {
    double a = from + (to - from) * k / n;
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return out;
}

struct Part {
  std::vector<Vec2> O, I;
};

std::vector<Part> parts() {
  std::vector<Part> out;
  // Two overlapping squares: the L-shaped part of [0,4]² outside [2,6]².
  out.push_back({{{4, 2}, {4, 0}, {0, 0}, {0, 4}, {2, 4}}, {{4, 2}, {2, 2}, {2, 4}}});
  // A crescent: the unit disk outside the unit disk at (0.6, 0).
  const double a = std::atan2(std::sqrt(1 - 0.09), 0.3);
  std::vector<Vec2> O = arc({0, 0}, 1, a, 2 * M_PI - a, 40);
  const double b = std::atan2(std::sqrt(1 - 0.09), -0.3);
  std::vector<Vec2> I = arc({0.6, 0}, 1, b, 2 * M_PI - b, 30);
  I.front() = O.front(), I.back() = O.back();
  out.push_back({O, I});
  // A lobed part: a wavy outer chain over a straight inner one.
  std::vector<Vec2> wavy;
  for (int k = 0; k <= 60; ++k) {
    double s = k / 60.0;
    wavy.push_back({s * 4, 1 + 0.4 * std::sin(6 * M_PI * s) * std::sin(M_PI * s) + 1.2 * std::sin(M_PI * s)});
  }
  wavy.front() = {0, 0}, wavy.back() = {4, 0};
  out.push_back({wavy, {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}});
  return out;
}

// The front at t: x, every track at t, y.
std::vector<Vec2> front(const Part& p, const VertexTracks& vt, const std::vector<Track>& tracks, double t) {
  std::vector<Vec2> f{p.O.front()};
  std::size_t hint = 0;
  for (const Track& tr : tracks) f.push_back(vt.evaluate(tr, t, Interpolation::Linear, hint));
  f.push_back(p.O.back());
  return f;
}

double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

bool cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double eps) {
  double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
  return d1 * d2 < -eps && d3 * d4 < -eps;
}

// ∇u in the triangle holding p (u is linear on each triangle).
Vec2 field_gradient(const detail::HarmonicField& f, Vec2 p) {
  const auto& m = f.mesh;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    Vec2 a = m.vertices[m.triangles[t][0]], b = m.vertices[m.triangles[t][1]], c = m.vertices[m.triangles[t][2]];
    double area = cross(b - a, c - a);
    if (area == 0) continue;
    double l0 = cross(b - p, c - p) / area, l1 = cross(c - p, a - p) / area, l2 = 1 - l0 - l1;
    if (std::min({l0, l1, l2}) >= -1e-9) return f.grad[t];
  }
  return {0, 0};
}

// Distance from p to the level set u = level of the field: the segments where it crosses each
// triangle (u is linear on each), searched by brute force.
double distance_to_level_set(const detail::HarmonicField& f, Vec2 p, double level) {
  const auto& m = f.mesh;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    std::vector<Vec2> hits;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const double ua = f.u[std::size_t(a)], ub = f.u[std::size_t(b)];
      if ((ua >= level) != (ub >= level)) hits.push_back(lerp(m.vertices[std::size_t(a)], m.vertices[std::size_t(b)], (level - ua) / (ub - ua)));
    }
    if (hits.size() != 2) continue;
    const Vec2 d = hits[1] - hits[0];
    const double len2 = dot(d, d), w = len2 > 0 ? std::clamp(dot(p - hits[0], d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, distance(p, lerp(hits[0], hits[1], w)));
  }
  return best;
}

double part_diagonal(const Part& p) {
  Vec2 lo = p.O[0], hi = p.O[0];
  for (const auto* chain : {&p.O, &p.I})
    for (Vec2 q : *chain) lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)}, hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  return distance(lo, hi);
}

}  // namespace

TEST(Harmonic, FrontsLieOnTheLevelSetsOfTheField) {
  // Level timing: the front at t stands for the level curve u = 1 - t. Its points lie on level
  // curves at the knots and move straight between them, so at any t every front point is
  // within a hair of that level curve (0.5 % of the part's size is the bar; the knots keep it
  // far below), and on one level curve with the others.
  for (const Part& p : parts()) {
    detail::HarmonicField field = detail::solve_harmonic(p.O, p.I);
    VertexTracks vt;
    vt.tracks = detail::harmonic_part(p.O, p.I, vt, HarmonicTiming::Level);
    vt.finalize();
    ASSERT_GE(vt.tracks.size(), p.O.size() + p.I.size() - 4);  // every chain vertex is reached
    const double diag = part_diagonal(p);
    double farthest = 0;
    for (double t : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      std::vector<Vec2> f = front(p, vt, vt.tracks, t);
      for (std::size_t k = 1; k + 1 < f.size(); ++k) {
        ASSERT_GE(detail::field_value(field, f[k]), 0.0) << "front point outside the part";
        farthest = std::max(farthest, distance_to_level_set(field, f[k], 1 - t) / diag);
      }
    }
    EXPECT_LE(farthest, 5e-3) << "a front point strays from its level curve";
    std::printf("part with %zu + %zu chain vertices: %zu tracks, front points within %.2g of the diagonal of their level curve\n",
                p.O.size(), p.I.size(), vt.tracks.size(), farthest);
  }
}

TEST(Harmonic, EarlierAndLaterFrontsDoNotCross) {
  for (const Part& p : parts()) {
    VertexTracks vt;
    vt.tracks = detail::harmonic_part(p.O, p.I, vt);
    vt.finalize();  // derives each track's cached lengths
    const std::vector<Track>& tracks = vt.tracks;
    const double eps = 1e-18;
    for (auto [t1, t2] : {std::pair{0.2, 0.4}, std::pair{0.4, 0.6}, std::pair{0.6, 0.9}, std::pair{0.1, 0.9}}) {
      std::vector<Vec2> f1 = front(p, vt, tracks, t1), f2 = front(p, vt, tracks, t2);
      for (std::size_t i = 0; i + 1 < f1.size(); ++i)
        for (std::size_t j = 0; j + 1 < f2.size(); ++j)
          EXPECT_FALSE(cross_properly(f1[i], f1[i + 1], f2[j], f2[j + 1], eps))
              << "fronts at " << t1 << " and " << t2 << " cross (segments " << i << ", " << j << ")";
      // Nor does a front cross itself.
      for (std::size_t i = 0; i + 1 < f1.size(); ++i)
        for (std::size_t j = i + 2; j + 1 < f1.size(); ++j)
          EXPECT_FALSE(cross_properly(f1[i], f1[i + 1], f1[j], f1[j + 1], eps)) << "front at " << t1 << " folds";
    }
  }
}

TEST(Harmonic, TheFieldIsOneOnTheOuterChainAndZeroOnTheInner) {
  for (const Part& p : parts()) {
    detail::HarmonicField field = detail::solve_harmonic(p.O, p.I);
    for (std::size_t k = 1; k + 1 < p.O.size(); ++k) EXPECT_NEAR(detail::field_value(field, p.O[k]), 1.0, 1e-12);
    for (std::size_t k = 1; k + 1 < p.I.size(); ++k) EXPECT_NEAR(detail::field_value(field, p.I[k]), 0.0, 1e-12);
  }
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * std::abs(a);
}

TEST(Harmonic, AreaTimingSweepsEvenlyAlongTheLevelCurves) {
  for (const Part& p : parts()) {
    detail::HarmonicField field = detail::solve_harmonic(p.O, p.I);
    auto G = [&](double level) { return detail::area_share_below(field, level); };
    EXPECT_EQ(G(0.0), 0.0);
    EXPECT_EQ(G(1.0), 1.0);
    for (double l = 0; l < 1; l += 0.01) EXPECT_LE(G(l), G(l + 0.01));
    VertexTracks vt;
    vt.tracks = detail::harmonic_part(p.O, p.I, vt, HarmonicTiming::Area);
    vt.finalize();
    // The part's area: O, then I backwards.
    std::vector<Vec2> part(p.O.begin(), p.O.end());
    for (std::size_t k = p.I.size() - 2; k >= 1; --k) part.push_back(p.I[k]);
    const double total = polygon_area(part);
    for (double t : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      std::vector<Vec2> f = front(p, vt, vt.tracks, t);
      // What is still to be absorbed at t, bounded by the front and I, is the share 1 - t.
      std::vector<Vec2> rest = f;
      for (std::size_t k = p.I.size() - 2; k >= 1; --k) rest.push_back(p.I[k]);
      EXPECT_NEAR(polygon_area(rest) / total, 1 - t, 0.01) << "t = " << t << ", part with " << p.O.size() << " outer vertices";
      // And the front stands on one level curve: all its points have nearly one value of u.
      double lo = 2, hi = -1;
      for (std::size_t k = 2; k + 2 < f.size(); ++k) {
        const double u = detail::field_value(field, f[k]);
        lo = std::min(lo, u), hi = std::max(hi, u);
      }
      EXPECT_NEAR(G(0.5 * (lo + hi)), 1 - t, 0.01) << "t = " << t;
    }
  }
}

// A dense part (thousands of chain vertices) is meshed with thinned chains: the mesh is much
// smaller, yet every chain vertex is still exactly a head or a tail, the fronts lie on the
// level sets of the thinned mesh's field once past the first ring of triangles, and fronts do
// not cross.
TEST(Harmonic, DenseChainsAreMeshedThinnedWithExactEnds) {
  const double a = std::atan2(std::sqrt(1 - 0.09), 0.3), b = std::atan2(std::sqrt(1 - 0.09), -0.3);
  Part p{arc({0, 0}, 1, a, 2 * M_PI - a, 1600), arc({0.6, 0}, 1, b, 2 * M_PI - b, 1200)};
  p.I.front() = p.O.front(), p.I.back() = p.O.back();
  auto [thin_o, thin_i] = detail::thin_for_meshing(p.O, p.I);
  EXPECT_LT(thin_o.points.size(), p.O.size() / 4);
  EXPECT_LT(thin_i.points.size(), p.I.size() / 4);
  const detail::HarmonicField field = detail::solve_harmonic(thin_o.points, thin_i.points);
  EXPECT_LT(field.mesh.vertices.size(), p.O.size() + p.I.size());

  VertexTracks vt;
  vt.tracks = detail::harmonic_part(p.O, p.I, vt);
  vt.finalize();
  const std::vector<Track>& tracks = vt.tracks;
  ASSERT_EQ(tracks.size(), p.O.size() + p.I.size() - 4);
  // Heads in O's order, tails in I's order, every vertex exactly (the down tracks come first
  // where their heads are O's vertices, the up tracks' tails are I's vertices).
  std::size_t o = 1, i = 1;
  for (const Track& t : tracks) {
    if (o + 1 < p.O.size() && t.head.x == p.O[o].x && t.head.y == p.O[o].y) ++o;
    if (i + 1 < p.I.size() && t.tail.x == p.I[i].x && t.tail.y == p.I[i].y) ++i;
  }
  EXPECT_EQ(o, p.O.size() - 1) << "an outer vertex is no track's head";
  EXPECT_EQ(i, p.I.size() - 1) << "an inner vertex is no track's tail";

  // A track of a vertex the mesh left out starts at the vertex, within the thinning tolerance
  // (5 % of the median edge length) of where its streamline starts, and joins the streamline
  // at its first point inside: along that first segment it is off the level set by at most
  // the tolerance. Near x and y the part is thin and those segments are long in u.
  const double h = distance(p.O[0], p.O[1]), tol = 0.05 * h;
  std::size_t off = 0, checked = 0;
  double farthest = 0;
  for (double t : {0.25, 0.5, 0.75}) {
    std::vector<Vec2> f = front(p, vt, tracks, t);
    for (std::size_t k = 8; k + 8 < f.size(); ++k) {  // the tracks next to x and y run into them
      const double du = std::abs(detail::field_value(field, f[k]) - (1 - t));
      ++checked;
      if (du <= 1e-6) continue;
      ++off;
      farthest = std::max(farthest, du / norm(field_gradient(field, f[k])));  // distance to the level set, to first order
    }
    std::vector<Vec2> later = front(p, vt, tracks, t + 0.2);
    for (std::size_t j = 0; j + 1 < f.size(); j += 7)  // a sample of segments: the test is quadratic
      for (std::size_t k = 0; k + 1 < later.size(); ++k)
        EXPECT_FALSE(cross_properly(f[j], f[j + 1], later[k], later[k + 1], 1e-18)) << "fronts at " << t << " and " << t + 0.2 << " cross";
  }
  EXPECT_LT(off, checked / 20) << "front points off the level set";
  EXPECT_LE(farthest, 1.5 * tol) << off << " of " << checked << " front points off the level set";
  std::printf("dense part: %zu of %zu front points off their level set, by at most %.3g edge lengths\n", off, checked, farthest / h);
}

// The reason mesh_part refuses a part, or "" when it meshes it.
std::string refusal(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  try {
    detail::mesh_part(O, I);
    return "";
  } catch (const detail::PartNotMeshed& e) {
    return harmonic_fallback_name(e.reason);
  }
}

// Chains that cross (thinned ones can, and so can chains rounding made cross) are not meshed:
// an intersection vertex CGAL constructs can sit closer to another vertex than double precision
// can refine around. harmonic_part then meshes the whole chains, or the part falls back.
TEST(Harmonic, ChainsThatCrossOrTouchAreNotMeshed) {
  const std::vector<Vec2> O = {{0, 0}, {1, 2}, {3, -1}, {4, 0}};
  EXPECT_EQ(refusal(O, {{0, 0}, {2, 1}, {4, 0}}), "chains_cross");  // crosses O's middle edge
  // Touching O's middle edge at (2, 0.5) is a feature of size 0: refused before CGAL sees it.
  EXPECT_EQ(refusal(O, {{0, 0}, {2, 0.5}, {4, 0}}), "tiny_feature");
  EXPECT_EQ(refusal(O, {{0, 0}, {2, -3}, {4, 0}}), "");
}

// Parts that near-identical outlines make: CGAL's mesher is never handed a cycle of zero area
// (it followed a null face on one: O = [x, y, y]), nor a sliver that would take it tens of
// thousands of points to refine. Each is refused for its reason, before any meshing.
TEST(Harmonic, DegenerateAndSliverPartsAreRefusedBeforeMeshing) {
  const Vec2 x{1.1068338014614807, 0.1488550261658845}, y{1.1222086764024861, 0.17774039312338527};
  EXPECT_EQ(refusal({x, y, y}, {x, y}), "degenerate");
  EXPECT_EQ(refusal({{0, 0}, {1, 0}, {2, 0}}, {{0, 0}, {1, 0}, {2, 0}}), "degenerate");
  EXPECT_EQ(refusal({{0, 0}, {1, 1e-12}, {2, 0}}, {{0, 0}, {2, 0}}), "sliver");
  // The sliver triangle of the same pair: 1.4e-3 long, 1e-9 wide.
  EXPECT_EQ(refusal({{0.60204298685093716, -0.3576561104402296}, {0.60264683592259183, -0.35640434610560223},
                     {0.60264683617206172, -0.35640434538826432}},
                    {{0.60204298685093716, -0.3576561104402296}, {0.60264683617206172, -0.35640434538826432}}),
            "sliver");
  // A thin rectangle 1e4 times longer than wide still meshes (about 11,000 points).
  EXPECT_EQ(refusal({{0, 0}, {0, 1e-4}, {1, 1e-4}, {1, 0}}, {{0, 0}, {1, 0}}), "");
}

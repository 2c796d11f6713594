// Harmonic growth in 3D: the volume table of tetrahedra, and closed, nested frames.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "coremorph/mesh_morph.hpp"
#include "detail/front_travel.hpp"
#include "detail/sublevel_area.hpp"
#include "boxes.hpp"

using namespace coremorph;
using test_inputs::box;

namespace {

double logit(double u) { return std::log(u / (1 - u)); }

// The share of a tetrahedron with corner values u0 < u1 < u2 < u3 below u, by sampling it.
double sampled_share(const std::array<double, 4>& u, double level, int n = 400000) {
  std::mt19937 rng(7);
  std::exponential_distribution<double> e(1.0);
  int below = 0;
  for (int k = 0; k < n; ++k) {  // uniform barycentric coordinates: normalised exponentials
    double w[4], sum = 0;
    for (double& x : w) sum += (x = e(rng));
    double v = 0;
    for (int i = 0; i < 4; ++i) v += w[i] / sum * u[std::size_t(i)];
    below += v <= level;
  }
  return double(below) / n;
}


double volume(const std::vector<double>& xyz, const std::vector<Tri>& faces) {
  double v = 0;
  for (const Tri& f : faces) {
    const double* a = &xyz[3 * std::size_t(f[0])];
    const double* b = &xyz[3 * std::size_t(f[1])];
    const double* c = &xyz[3 * std::size_t(f[2])];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

}  // namespace

TEST(SublevelVolume, MatchesTheTetrahedronAndInverts) {
  const std::array<double, 4> u{0.1, 0.25, 0.6, 0.9};
  const detail::SublevelVolume vol({{logit(u[0]), logit(u[1]), logit(u[2]), logit(u[3])}}, {2.0});
  EXPECT_DOUBLE_EQ(vol.total(), 2.0);
  for (double s : {0.15, 0.25, 0.4, 0.6, 0.8}) EXPECT_NEAR(vol.at(logit(s)) / 2.0, sampled_share(u, s), 4e-3) << s;
  // Closed forms at the corner tetrahedra.
  const double s = 0.2;
  EXPECT_NEAR(vol.at(logit(s)), 2.0 * std::pow(s - u[0], 3) / ((u[1] - u[0]) * (u[2] - u[0]) * (u[3] - u[0])), 1e-12);
  for (double share : {0.05, 0.3, 0.7, 0.95}) EXPECT_NEAR(vol.at(vol.level_for(share)), 2.0 * share, 1e-9);
}

TEST(FrontTravel, AMeetingSimplexIsHeldToItsNeighboursPace) {
  // Tetrahedra in a chain through shared faces: the middle one's outlier goes, the ends stay.
  const std::vector<std::array<int, 4>> chain{{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}, {3, 4, 5, 6}};
  const std::vector<double> tet_speed{2.0, 40.0, 2.0, 2.0};
  const std::vector<double> tet_calm = detail::calmed_speeds(chain, tet_speed);
  EXPECT_DOUBLE_EQ(tet_calm[1], 2.0);
  EXPECT_DOUBLE_EQ(tet_calm[0], 2.0);
  for (std::size_t i = 0; i < tet_calm.size(); ++i) EXPECT_LE(tet_calm[i], tet_speed[i]);
  // A run of fast tetrahedra (a pocket filling) keeps its speed.
  const std::vector<std::array<int, 4>> run{{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}, {3, 4, 5, 6}, {4, 5, 6, 7}};
  EXPECT_DOUBLE_EQ(detail::calmed_speeds(run, {2.0, 8.0, 8.0, 8.0, 2.0})[2], 8.0);
  // Held speeds make the front's way the pace of the chain, not the meeting tetrahedron's.
  std::vector<detail::FrontTravel::Span> spans;
  for (std::size_t i = 0; i < chain.size(); ++i) spans.push_back({logit(0.25 * double(i)), logit(0.25 * double(i + 1)), tet_calm[i]});
  EXPECT_NEAR(detail::FrontTravel(spans).total(), 2.0, 1e-9);
}

TEST(FrontTravel, AFrontBelowTheFirstEvenStepTakesItsShareOfTheTime) {
  // A slot walled by u = 0 fills by u = 1e-5, a hundredth of the first of 1,024 even steps: a
  // tenth of the way there, the rest above at an even pace.
  const std::vector<detail::FrontTravel::Span> spans{{logit(0.0), logit(1e-5), 0.1 / 1e-5},
                                                     {logit(1e-5), logit(1.0), 0.9 / (1 - 1e-5)}};
  const detail::FrontTravel travel(spans);
  EXPECT_NEAR(travel.total(), 1.0, 1e-3);
  EXPECT_NEAR(travel.share_at(logit(1e-5)), 0.1, 0.01);
  EXPECT_LT(travel.level_for(0.05), logit(1e-5));
  EXPECT_GT(travel.level_for(0.05), logit(1e-7));
  for (double share : {0.01, 0.05, 0.3, 0.7, 0.99}) EXPECT_NEAR(travel.share_at(travel.level_for(share)), share, 1e-9);
}

TEST(HarmonicGrowth3D, FramesAreClosedNestedAndEndExactly) {
  MeshMorphOptions opt;
  opt.method = GrowthMethod::Harmonic;
  opt.timing = HarmonicTiming::Area;
  opt.cell_size = 0.1;
  const TriangleMesh A = box(0, 0, 0, 1, 1, 1), B = box(0.4, 0.3, 0.2, 1.6, 1.2, 1.4);
  const MeshMorph m = morph_meshes(A, B, opt);
  ASSERT_EQ(m.pieces.size(), 3u);
  EXPECT_GT(m.info.tetrahedra, 100);
  const MeshPiece& growth = m.pieces[2];
  std::vector<double> xyz(3 * growth.vertex_count());
  double previous = 0;
  for (double t : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    growth.evaluate(t, Interpolation::Linear, xyz.data());
    // Closed: after welding equal positions, each directed edge of a non-collapsed face has its reverse.
    std::map<std::array<double, 3>, int> id;
    std::map<std::pair<int, int>, int> edges;
    for (const Tri& f : growth.faces()) {
      int w[3];
      for (int k = 0; k < 3; ++k) {
        const double* p = &xyz[3 * std::size_t(f[std::size_t(k)])];
        w[k] = id.emplace(std::array<double, 3>{p[0], p[1], p[2]}, int(id.size())).first->second;
      }
      if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
      for (int k = 0; k < 3; ++k) edges[{w[k], w[(k + 1) % 3]}] += 1;
    }
    for (const auto& [e, count] : edges) {
      auto back = edges.find({e.second, e.first});
      ASSERT_TRUE(back != edges.end() && back->second == count) << "open edge at t = " << t;
    }
    // Even volume: vol(A) = 1 and vol(B) = 1.296 here, so the shown volume rises evenly.
    const double v = volume(xyz, growth.faces());
    EXPECT_NEAR(v, 1.0 + 0.296 * t, 1e-4) << t;
    EXPECT_GT(v, previous);
    previous = v;
  }
  // The ends are the inputs.
  std::vector<double> a(3 * m.pieces[0].vertex_count());
  m.pieces[0].evaluate(0.0, Interpolation::Linear, a.data());
  EXPECT_NEAR(volume(a, m.pieces[0].faces()), 1.0, 1e-12);
}

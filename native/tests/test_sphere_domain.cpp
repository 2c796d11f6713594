#include "coremorph/sphere_domain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "coremorph/errors.hpp"

using namespace coremorph;

namespace {

// A torus of n × m quads split in two: a closed surface of genus 1.
TriangleMesh torus(int n, int m) {
  TriangleMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.vertices.push_back({(1 + 0.4 * std::cos(v)) * std::cos(u), (1 + 0.4 * std::cos(v)) * std::sin(u), 0.4 * std::sin(v)});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      t.faces.push_back({a, b, c});
      t.faces.push_back({a, c, d});
    }
  return t;
}

// A box of 8 corners, stretched long (a thin part): genus 0.
TriangleMesh box(double length) {
  TriangleMesh b;
  for (int k = 0; k < 8; ++k) b.vertices.push_back({k & 1 ? length : 0.0, k & 2 ? 1.0 : 0.0, k & 4 ? 1.0 : 0.0});
  b.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return b;
}

}  // namespace

TEST(SphereDomain, GenusIsCountedAndOnlyGenusZeroIsMapped) {
  EXPECT_EQ(closed_genus(torus(12, 8), "torus"), 1);
  EXPECT_EQ(closed_genus(box(1), "box"), 0);
  try {
    sphere_map(torus(12, 8), "the torus");
    FAIL() << "a torus was mapped onto the sphere";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
  }
  TriangleMesh open = box(1);
  open.faces.pop_back();
  EXPECT_THROW(closed_genus(open, "open box"), InputError);
}

TEST(SphereDomain, ALongBoxMapsOntoTheSphereWithoutFolds) {
  SphereMap m = sphere_map(box(8), "box");
  ASSERT_EQ(m.points.size(), 8u);
  for (const Vec3& p : m.points) EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-12);
  EXPECT_EQ(m.flipped, 0);
}

TEST(SphereDomain, AWarpTakesLandmarksExactlyAndKeepsTheFarSide) {
  std::vector<Vec3> from{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6, 0.8, 0}}, to;
  for (const Vec3& p : from) {
    Vec3 q{p[0] + 0.05, p[1] - 0.03, p[2] + 0.02};
    double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    to.push_back({q[0] / n, q[1] / n, q[2] / n});
  }
  SphereWarp w(from, to);
  for (std::size_t k = 0; k < from.size(); ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w(from[k])[c], to[k][c], 1e-9);
  EXPECT_THROW(SphereWarp({{1, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}}), InputError);
}

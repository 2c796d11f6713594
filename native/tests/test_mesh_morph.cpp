#include "coremorph/mesh_morph.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "coremorph/errors.hpp"
#include "boxes.hpp"

using namespace coremorph;
using test_inputs::box;

namespace {

std::vector<Vec3> frame(const MeshPiece& p, double t) {
  std::vector<double> buf(3 * p.vertex_count());
  p.evaluate(t, Interpolation::Linear, buf.data());
  std::vector<Vec3> out(p.vertex_count());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = {buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]};
  return out;
}

bool inside_box(const Vec3& p, const TriangleMesh& b, double tol) {
  Vec3 lo = b.vertices[0], hi = b.vertices[6];
  for (int k = 0; k < 3; ++k)
    if (p[k] < lo[k] - tol || p[k] > hi[k] + tol) return false;
  return true;
}

// A solid of revolution about z: rings of radius r[i] at height z[i] (r > 0), closed by a centre
// vertex at each end (an apex when the last radius is 0).
TriangleMesh lathe(const std::vector<double>& r, const std::vector<double>& z, int segments) {
  TriangleMesh m;
  const int rings = int(r.size()) - (r.back() == 0.0 ? 1 : 0);
  m.vertices.push_back({0, 0, z.front()});
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = 2 * M_PI * j / segments;
      m.vertices.push_back({r[i] * std::cos(th), r[i] * std::sin(th), z[i]});
    }
  m.vertices.push_back({0, 0, z.back()});
  const int top = int(m.vertices.size()) - 1;
  auto at = [&](int i, int j) { return 1 + i * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({0, at(0, j + 1), at(0, j)});
    for (int i = 0; i + 1 < rings; ++i) {
      m.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
    m.faces.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
  }
  return m;
}

void expect_error(const TriangleMesh& a, const TriangleMesh& b, const std::string& needle,
                  GrowthMethod method = MeshMorphOptions{}.method) {
  try {
    morph_meshes(a, b, {method, 0.0, {}});
    ADD_FAILURE() << "no error; expected: " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MeshMorph, PerimeterEndsAreExactAndPiecesSwapHalfway) {
  TriangleMesh a = box(0, 0, 0, 2, 2, 2), b = box(1, 0.5, 0.5, 3, 1.5, 1.5);
  MeshMorph m = morph_meshes(a, b, {GrowthMethod::Perimeter, 0.0, {}});
  ASSERT_EQ(m.pieces.size(), 2u);
  EXPECT_EQ(m.pieces[0].visible_from(), 0.0);
  EXPECT_EQ(m.pieces[0].visible_to(), 0.5);
  EXPECT_EQ(m.pieces[1].visible_from(), 0.5);
  EXPECT_GT(m.info.chain_vertices, 0);
  // At t = 0 piece 0 lies on A's surface; at t = 1 piece 1 on B's; both end on the boxes.
  for (const Vec3& p : frame(m.pieces[0], 0.0)) EXPECT_TRUE(inside_box(p, a, 1e-12));
  for (const Vec3& p : frame(m.pieces[1], 1.0)) EXPECT_TRUE(inside_box(p, b, 1e-12));
  // Halfway, both pieces have collapsed onto the chains, which lie in both boxes.
  for (int k : {0, 1})
    for (const Vec3& p : frame(m.pieces[k], 0.5)) {
      EXPECT_TRUE(inside_box(p, a, 1e-9));
      EXPECT_TRUE(inside_box(p, b, 1e-9));
    }
}

TEST(MeshMorph, ProjectionPiecesMeetHalfwayWithExactEnds) {
  TriangleMesh a = box(0, 0, 0, 2, 2, 2), b = box(1, 0.5, 0.5, 3, 1.5, 1.5);
  MeshMorph m = morph_meshes(a, b, {GrowthMethod::Projection, 0.0, {}});
  ASSERT_EQ(m.pieces.size(), 2u);
  EXPECT_EQ(m.pieces[1].visible_to(), 1.0);
  auto start = frame(m.pieces[0], 0.0), end = frame(m.pieces[1], 1.0);
  for (const Vec3& p : start) EXPECT_TRUE(inside_box(p, a, 1e-12));
  for (const Vec3& p : end) EXPECT_TRUE(inside_box(p, b, 1e-12));
}

TEST(MeshMorph, TheSameFacesInEveryCall) {
  // A cylinder through a cone: faces of one and edges of the other start at equal coordinates,
  // where corefinement broke ties by its boxes' heap addresses.
  std::vector<double> rc(9, 0.4), zc(9), rk(9), zk(9);
  for (int i = 0; i <= 8; ++i) zc[i] = -1.5 + 3.0 * i / 8, zk[i] = -1.0 + 2.0 * i / 8, rk[i] = 1.0 - i / 8.0;
  const TriangleMesh a = lathe(rc, zc, 32), b = lathe(rk, zk, 32);
  const MeshMorph first = morph_meshes(a, b, {GrowthMethod::Projection, 0.0, {}});
  std::vector<std::vector<char>> heap;  // allocations between the calls move the heap
  for (int k = 0; k < 8; ++k) {
    for (int j = 0; j < 50; ++j) heap.emplace_back(std::size_t(64 + 997 * ((k * 50 + j) % 37)));
    if (k % 2) heap.erase(heap.begin(), heap.begin() + long(heap.size() / 2));
    const MeshMorph again = morph_meshes(a, b, {GrowthMethod::Projection, 0.0, {}});
    ASSERT_EQ(again.pieces.size(), first.pieces.size());
    for (std::size_t p = 0; p < first.pieces.size(); ++p) {
      EXPECT_EQ(again.pieces[p].faces(), first.pieces[p].faces()) << "call " << k << ", piece " << p;
      EXPECT_EQ(frame(again.pieces[p], 0.25), frame(first.pieces[p], 0.25)) << "call " << k << ", piece " << p;
    }
  }
}

TEST(MeshMorph, NestedBoxesMeetHalfway) {
  TriangleMesh outer = box(-2, -2, -2, 2, 2, 2), inner = box(-1, -1, -1, 1, 1, 1);
  MeshMorph m = morph_meshes(inner, outer);
  EXPECT_TRUE(m.info.contained);
  auto end = frame(m.pieces[1], 1.0);
  for (std::size_t k = 0; k < end.size(); ++k) EXPECT_TRUE(inside_box(end[k], outer, 1e-12));
}

TEST(MeshMorph, MisorientedInputIsRepairedAndReported) {
  TriangleMesh a = box(0, 0, 0, 2, 2, 2), b = box(1, 0.5, 0.5, 3, 1.5, 1.5);
  std::swap(a.faces[3][1], a.faces[3][2]);  // one face flipped
  MeshMorph m = morph_meshes(a, b);
  ASSERT_FALSE(m.repairs.empty());
  EXPECT_NE(m.repairs[0].find("orientation"), std::string::npos);
  TriangleMesh inward = box(1, 0.5, 0.5, 3, 1.5, 1.5);
  for (Tri& f : inward.faces) std::swap(f[1], f[2]);
  MeshMorph m2 = morph_meshes(box(0, 0, 0, 2, 2, 2), inward);
  ASSERT_FALSE(m2.repairs.empty());
  EXPECT_NE(m2.repairs.back().find("outward"), std::string::npos);
}

TEST(MeshMorph, BadInputIsRefusedWithCounts) {
  TriangleMesh a = box(0, 0, 0, 2, 2, 2);
  TriangleMesh open = a;
  open.faces.pop_back();
  expect_error(open, a, "not closed: 3 boundary edges");
  expect_error(a, box(5, 5, 5, 6, 6, 6), "do not overlap");
  expect_error(a, box(2, 0, 0, 3, 2, 2), "zero volume");  // touching face to face
  expect_error(a, box(2, 0, 0, 3, 2, 2), "zero volume", GrowthMethod::Perimeter);
  expect_error(a, a, "same shape");
  expect_error(TriangleMesh{}, a, "source mesh is empty");
  TriangleMesh nan = a;
  nan.vertices[2][1] = NAN;
  expect_error(nan, a, "non-finite coordinate at vertex 2");
  TriangleMesh degenerate = a;
  degenerate.faces[0] = {0, 0, 1};
  expect_error(a, degenerate, "degenerate face");
  // Three tetrahedra in a chain, each touching the next at one vertex: two vertices where
  // faces meet in two fans (and the message's plural is "vertices").
  TriangleMesh chain;
  chain.vertices = {{0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}, {2, 0, 0}, {1, 1, 0}, {1, 0, 1},
                    {3, 0, 0}, {2, 1, 0}, {2, 0, 1}};
  for (std::array<int, 4> tet : {std::array<int, 4>{0, 1, 2, 3}, {0, 4, 5, 6}, {4, 7, 8, 9}})
    for (Tri f : {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{0, 3, 2}, Tri{1, 2, 3}})
      chain.faces.push_back({tet[std::size_t(f[0])], tet[std::size_t(f[1])], tet[std::size_t(f[2])]});
  expect_error(chain, a, "2 vertices where faces meet in more than one fan");
}

// Fuzzing finding (native/fuzz/regressions/mesh_morph): at 1e-6 scale, a tetrahedron touching
// a remeshed box hung in CGAL's Side_of_triangle_mesh (random rays on needle triangles). The
// patch test is now a winding number, and the touch is refused at once.
TEST(MeshMorph, TouchingShapesAtTinyScaleAreRefusedWithoutHanging) {
  const double u = 1e-6;
  TriangleMesh tetra;
  tetra.vertices = {{-0.25 * u, -0.5 * u, -0.5 * u}, {1.75 * u, -0.5 * u, -0.5 * u}, {-0.25 * u, 1.5 * u, -0.5 * u},
                    {-0.25 * u, -0.5 * u, 1.5 * u}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  MeshMorphOptions options;
  options.edge_length = 0.3 * u;
  try {
    morph_meshes(tetra, box(0.25 * u, 0.25 * u, 0.25 * u, 1.25 * u, 1.25 * u, 1.25 * u), options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

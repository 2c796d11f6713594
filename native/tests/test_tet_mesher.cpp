// TetGen behind tet_mesher.hpp: the surface's faces kept, neighbours across the right corners,
// and TetGen's failures as TetMeshFailed, whether or not a child is left to end later; and the
// inside of a solid with a cavity (tet_inside.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "boxes.hpp"
#include "detail/tet_faces.hpp"
#include "detail/tet_inside.hpp"
#include "detail/tet_mesher.hpp"

using namespace coremorph;
using namespace coremorph::detail;
using test_inputs::box;

namespace {

// Every face of the surface is a face of exactly one tetrahedron, facing out of it; every
// listed neighbour shares the face across from its corner and lists this tetrahedron back.
void expect_consistent(const TetMesh& m, const TriangleMesh& surface) {
  ASSERT_EQ(m.neighbours.size(), m.tets.size());
  std::map<std::array<int, 3>, int> on_tets;
  std::set<std::array<int, 3>> hull;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Tri f = outward_face(m.tets[t], i);
      on_tets[sorted_key(f).v] += 1;
      const int n = m.neighbours[t][std::size_t(i)];
      if (n < 0) {
        hull.insert(sorted_key(f).v);
        continue;
      }
      const auto& other = m.tets[std::size_t(n)];
      for (int v : f) EXPECT_NE(std::find(other.begin(), other.end(), v), other.end());
      const auto& back = m.neighbours[std::size_t(n)];
      EXPECT_NE(std::find(back.begin(), back.end(), int(t)), back.end());
    }
  for (const Tri& f : surface.faces) {
    EXPECT_EQ(on_tets[sorted_key(f).v], 1);
    EXPECT_TRUE(hull.count(sorted_key(f).v));
  }
  EXPECT_EQ(hull.size(), surface.faces.size());  // a convex solid: its hull is its surface
}

TEST(TetMesher, KeepsTheFacesAndGivesNeighbours) {
  const TriangleMesh cube = box(0, 0, 0, 1, 2, 3);
  TetMeshOptions options;
  options.interior = {{0.5, 1.0, 1.5}, {0.4, 0.7, 2.2}, {5, 5, 5}};  // the last one is outside
  const TetMesh m = tetrahedralise_surface(cube.vertices, cube.faces, options);
  expect_consistent(m, cube);
  for (std::size_t i = 0; i < cube.vertices.size(); ++i) EXPECT_EQ(m.points[i], cube.vertices[i]);
  TetGenChild ending;
  const TetMesh again = tetrahedralise_surface(cube.vertices, cube.faces, options, &ending);
  ending.reset();
  EXPECT_EQ(again.tets, m.tets);
  EXPECT_EQ(again.neighbours, m.neighbours);
}

TEST(TetMesher, RefusesASurfaceThatCrossesItself) {
  TriangleMesh two = box(0, 0, 0, 1, 1, 1);
  const TriangleMesh other = box(0.5, 0.5, 0.5, 1.5, 1.5, 1.5);
  const int base = int(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Tri f : other.faces) two.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  for (bool later : {false, true}) {
    TetGenChild ending;
    try {
      tetrahedralise_surface(two.vertices, two.faces, {}, later ? &ending : nullptr);
      ADD_FAILURE() << "a surface crossing itself was meshed";
    } catch (const TetMeshFailed& e) {
      EXPECT_NE(std::string(e.what()).find("TetGen"), std::string::npos) << e.what();
    }
  }
}

TEST(TetInside, DropsACavityAndFindsEveryFace) {
  TriangleMesh solid = box(0, 0, 0, 3, 3, 3);
  const TriangleMesh hole = box(1, 1, 1, 2, 2, 2);
  const int base = int(solid.vertices.size());
  solid.vertices.insert(solid.vertices.end(), hole.vertices.begin(), hole.vertices.end());
  for (Tri f : hole.faces) solid.faces.push_back({f[0] + base, f[2] + base, f[1] + base});  // facing into the hole
  const TetMesh m = tetrahedralise_surface(solid.vertices, solid.faces);
  const int surface = int(solid.vertices.size());
  const auto inside = inside_tets(m, solid.faces, surface);
  double all = 0, kept = 0;
  for (const auto& t : m.tets) all += tet_volume(m.points, t);
  for (const auto& t : inside) kept += tet_volume(m.points, t);
  EXPECT_NEAR(all, 27, 1e-9);  // TetGen fills the hole too
  EXPECT_NEAR(kept, 26, 1e-9);
  const auto at = locate_faces(inside, solid.faces, surface);
  for (std::size_t f = 0; f < at.size(); ++f) {
    ASSERT_GE(at[f].first, 0) << "face " << f;
    const Tri g = outward_face(inside[std::size_t(at[f].first)], at[f].second);
    EXPECT_TRUE(same_orientation(g, solid.faces[f])) << "face " << f;
  }
  EXPECT_EQ(locate_faces(inside, {{0, 1, base}}, surface)[0].first, -1);  // not a face of any
}

}  // namespace

// Fuzz target: the 3D growth morph on near-identical closed meshes. A is a star-shaped
// icosphere (12 or 42 vertices on rays from the origin, so it is embedded by
// construction) with radii from the bytes; B is, by mode:
//   0  A plus relative noise (1e-5 … 1e-15): a duplicated and nudged object;
//   1  the same with its vertices renumbered and its faces shuffled;
//   2  A turned by a tiny angle and scaled by 1 ± noise;
//   3  A with each vertex pushed along its ray by ±noise, at random: many sliver parts.
// Accepted input must give finite frames whose ends lie on A and on B (within 1e-6 of the
// diagonal); bad input must come back as InputError. Anything else is a finding.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/mesh_morph.hpp"
#include "coremorph/mesh_queries.hpp"
#include "fuzz_input.hpp"

using namespace coremorph;

namespace {

Vec3 unit_vector(Vec3 v) {
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / len, v[1] / len, v[2] / len};
}

// Unit icosphere: the icosahedron, each face split into four `levels` times.
TriangleMesh icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  for (Vec3 v : std::vector<Vec3>{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}})
    m.vertices.push_back(unit_vector(v));
  m.faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
             {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const Vec3 p = m.vertices[std::size_t(a)], q = m.vertices[std::size_t(b)];
      m.vertices.push_back(unit_vector({p[0] + q[0], p[1] + q[1], p[2] + q[2]}));
      return mid[key] = int(m.vertices.size() - 1);
    };
    std::vector<Tri> faces;
    for (const Tri& f : m.faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      faces.insert(faces.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    m.faces = std::move(faces);
  }
  return m;
}

double diagonal(const TriangleMesh& m) {
  Vec3 lo = m.vertices[0], hi = lo;
  for (const Vec3& v : m.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// Whether every point lies within tol of the mesh's surface.
bool on_surface(const TriangleMesh& mesh, const std::vector<Vec3>& points, double tol) {
  const std::vector<Vec3> nearest = closest_points(mesh, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (points[i][k] - nearest[i][k]) * (points[i][k] - nearest[i][k]);
    if (!(d2 <= tol * tol)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  const std::uint8_t flags = in.byte();
  MeshMorphOptions options;
  options.method = (flags & 1) ? GrowthMethod::Projection : GrowthMethod::Perimeter;
  const int mode = (flags >> 1) % 4;
  TriangleMesh a = icosphere(in.below(2));  // 12 or 42 vertices: fast enough to fuzz under ASan
  const double unit = in.scale(), level = in.noise_level();
  fuzz::Noise noise(std::uint64_t(in.u16()) | std::uint64_t(in.u16()) << 16);
  for (Vec3& v : a.vertices) {
    const double r = 0.5 + double(in.byte()) / 256.0;  // from the bytes while they last
    for (double& c : v) c *= r;
  }
  TriangleMesh b = a;
  switch (mode) {
    case 0:
    case 1:
      for (Vec3& v : b.vertices)
        for (double& c : v) c += level * noise.next();
      if (mode == 1) {
        std::vector<int> order(b.vertices.size());
        std::iota(order.begin(), order.end(), 0);
        for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[std::size_t((noise.next() + 1) / 2 * double(i)) % i]);
        std::vector<Vec3> moved(b.vertices.size());
        for (std::size_t i = 0; i < order.size(); ++i) moved[std::size_t(order[i])] = b.vertices[i];
        b.vertices = moved;
        for (Tri& f : b.faces)
          for (int& i : f) i = order[std::size_t(i)];
        std::reverse(b.faces.begin(), b.faces.end());
      }
      break;
    case 2: {
      const double turn = level * noise.next(), grow = 1 + level * noise.next();
      for (Vec3& v : b.vertices)
        v = {grow * (std::cos(turn) * v[0] - std::sin(turn) * v[1]), grow * (std::sin(turn) * v[0] + std::cos(turn) * v[1]), grow * v[2]};
      break;
    }
    default:
      for (Vec3& v : b.vertices) {
        const double f = 1 + level * (noise.next() < 0 ? -1 : 1);
        for (double& c : v) c *= f;
      }
  }
  for (TriangleMesh* m : {&a, &b})
    for (Vec3& v : m->vertices)
      for (double& c : v) c *= unit;
  try {
    MeshMorph m = morph_meshes(a, b, options);
    const double tol = 1e-6 * diagonal(a);
    for (const MeshPiece& piece : m.pieces) {
      std::vector<double> frame(3 * piece.vertex_count());
      for (const Tri& f : piece.faces())
        for (int i : f)
          if (i < 0 || std::size_t(i) >= piece.vertex_count()) std::abort();
      for (double t : {0.0, 0.5, 1.0}) {
        piece.evaluate(t, Interpolation::Linear, frame.data());
        for (double v : frame)
          if (!std::isfinite(v)) std::abort();  // accepted input gave a non-finite frame
        const bool shown = piece.visible_from() <= t && t <= piece.visible_to();
        if (!shown || t == 0.5) continue;
        std::vector<Vec3> points(piece.vertex_count());
        for (std::size_t k = 0; k < points.size(); ++k) points[k] = {frame[3 * k], frame[3 * k + 1], frame[3 * k + 2]};
        if (!on_surface(t == 0 ? a : b, points, tol)) std::abort();  // an end is off its input
      }
    }
  } catch (const InputError&) {
    // Expected for bad input (here: the two meshes equal within the tolerance).
  }
  return 0;
}

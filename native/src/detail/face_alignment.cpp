// Aligning faces for a composite (face_alignment.hpp).
#include "detail/face_alignment.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <limits>

#include "coremorph/errors.hpp"
#include "detail/parallel.hpp"
#include "detail/principal_axes.hpp"

namespace coremorph::detail {

using Eigen::Vector3d;

Frame view_frame(const FaceScan& ref, const std::vector<std::pair<int, int>>& segments,
                 const std::optional<Vec3>& view) {
  Frame f;
  const PrincipalAxes pca = principal_axes(ref.landmarks);
  f.o = pca.centroid;
  // Toward the viewer: the side the surface faces (area-weighted mean face normal).
  Vector3d facing = Vector3d::Zero();
  for (const Tri& t : ref.faces)
    facing += (ev(ref.vertices[t[1]]) - ev(ref.vertices[t[0]])).cross(ev(ref.vertices[t[2]]) - ev(ref.vertices[t[0]]));
  if (view) {
    f.n = ev(*view).normalized();
  } else {
    if (pca.variances(1) <= 1e-9 * pca.variances(2))
      throw InputError("reference landmarks are collinear: give a view direction");
    f.n = pca.axes.col(0);
    if (f.n.dot(facing) < 0) f.n = -f.n;
  }
  const auto& s0 = segments.front();
  Vector3d along = ev(ref.landmarks[s0.second]) - ev(ref.landmarks[s0.first]);
  f.u = (along - along.dot(f.n) * f.n);
  if (f.u.norm() < 1e-12) f.u = pca.axes.col(2) - pca.axes.col(2).dot(f.n) * f.n;
  f.u.normalize();
  f.v = f.n.cross(f.u);
  return f;
}

Similarity fit_similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t k = 0; k < from.size(); ++k) a.col(Eigen::Index(k)) = ev(from[k]), b.col(Eigen::Index(k)) = ev(to[k]);
  Eigen::Matrix4d m = Eigen::umeyama(a, b, true);
  Similarity s;
  s.sR = m.topLeftCorner<3, 3>();
  s.t = m.topRightCorner<3, 1>();
  return s;
}

namespace {
// The closest point of triangle k of m to x (Ericson, Real-Time Collision Detection, 5.1.5).
Hit closest_on_triangle(const Vector3d& x, const FaceScan& m, std::size_t k, double& dist) {
  Vector3d a = ev(m.vertices[m.faces[k][0]]), b = ev(m.vertices[m.faces[k][1]]), c = ev(m.vertices[m.faces[k][2]]);
  Vector3d ab = b - a, ac = c - a, ap = x - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  std::array<double, 3> l;
  if (d1 <= 0 && d2 <= 0) l = {1, 0, 0};
  else {
    Vector3d bp = x - b;
    double d3 = ab.dot(bp), d4 = ac.dot(bp);
    Vector3d cp = x - c;
    double d5 = ab.dot(cp), d6 = ac.dot(cp);
    double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3) l = {0, 1, 0};
    else if (d6 >= 0 && d5 <= d6) l = {0, 0, 1};
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) { double t = d1 / (d1 - d3); l = {1 - t, t, 0}; }
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) { double t = d2 / (d2 - d6); l = {1 - t, 0, t}; }
    else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) { double t = (d4 - d3) / ((d4 - d3) + (d5 - d6)); l = {0, 1 - t, t}; }
    else { double den = 1 / (va + vb + vc); l = {1 - (vb + vc) * den, vb * den, vc * den}; }
  }
  Vector3d q = l[0] * a + l[1] * b + l[2] * c;
  dist = (q - x).norm();
  return {int(k), l};
}
}  // namespace

// Closest points of the landmarks on the mesh: triangle and barycentric coordinates, and the
// distance. A scan of every triangle per landmark, but one whose bounding box lies farther
// than the best so far (first: the nearest vertex) is skipped without the exact test; the
// landmarks run side by side. (A tree would be built for a few dozen queries per mesh.)
std::vector<Hit> closest_on_mesh(const std::vector<Vec3>& points, const FaceScan& m, std::vector<double>& dists) {
  std::vector<Eigen::AlignedBox3d> boxes(m.faces.size());
  for (std::size_t k = 0; k < m.faces.size(); ++k)
    for (int c = 0; c < 3; ++c) boxes[k].extend(ev(m.vertices[m.faces[k][c]]));
  std::vector<Hit> hits(points.size());
  dists.assign(points.size(), 0.0);
  parallel_for(points.size(), 1, [&](std::size_t i) {
    const Vector3d x = ev(points[i]);
    double bound = std::numeric_limits<double>::infinity();
    for (const Vec3& v : m.vertices) bound = std::min(bound, (ev(v) - x).squaredNorm());
    double dist = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < m.faces.size(); ++k) {
      if (boxes[k].squaredExteriorDistance(x) > bound) continue;
      double d = 0;
      const Hit h = closest_on_triangle(x, m, k, d);
      if (d < dist) dist = d, hits[i] = h, bound = std::min(bound, d * d);
    }
    dists[i] = dist;
  });
  return hits;
}

}  // namespace coremorph::detail

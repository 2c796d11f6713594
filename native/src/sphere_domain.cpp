// The sphere domain of closed genus-0 meshes: conformalized mean curvature flow, a Möbius
// normalisation, point location on the mapped mesh and landmark warps of the sphere.
#include "coremorph/sphere_domain.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/mesh_cgal.hpp"
#include "detail/union_find.hpp"

namespace coremorph {
namespace {

using V3 = Eigen::Vector3d;

V3 ev(const Vec3& p) { return {p[0], p[1], p[2]}; }
Vec3 vec(const V3& p) { return {p.x(), p.y(), p.z()}; }

double area(const V3& a, const V3& b, const V3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

// Cotangent stiffness matrix (positive semi-definite): for each edge, the half-sum of the
// cotangents opposite it, off the diagonal with a minus sign.
Eigen::SparseMatrix<double> stiffness(const std::vector<V3>& x, const std::vector<Tri>& faces) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(faces.size() * 12);
  for (const Tri& f : faces)
    for (int k = 0; k < 3; ++k) {
      const int i = f[k], j = f[(k + 1) % 3], o = f[(k + 2) % 3];
      const V3 u = x[std::size_t(i)] - x[std::size_t(o)], v = x[std::size_t(j)] - x[std::size_t(o)];
      const double s = u.cross(v).norm();
      // A degenerate corner adds nothing: its cotangent would be infinite.
      const double w = s > 1e-300 ? 0.5 * u.dot(v) / s : 0.0;
      t.emplace_back(i, j, -w), t.emplace_back(j, i, -w), t.emplace_back(i, i, w), t.emplace_back(j, j, w);
    }
  Eigen::SparseMatrix<double> L(Eigen::Index(x.size()), Eigen::Index(x.size()));
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

// Lumped (barycentric) vertex areas.
Eigen::VectorXd vertex_areas(const std::vector<V3>& x, const std::vector<Tri>& faces) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(Eigen::Index(x.size()));
  for (const Tri& f : faces) {
    const double a = area(x[std::size_t(f[0])], x[std::size_t(f[1])], x[std::size_t(f[2])]) / 3.0;
    for (int v : f) m(v) += a;
  }
  return m;
}

// Centres the points on their area-weighted centroid and scales them to unit total area.
void normalise(std::vector<V3>& x, const Eigen::VectorXd& m) {
  V3 c = V3::Zero();
  const double total = m.sum();
  for (std::size_t v = 0; v < x.size(); ++v) c += m(Eigen::Index(v)) * x[v];
  c /= total;
  const double s = 1.0 / std::sqrt(total);
  for (V3& p : x) p = (p - c) * s;
}

// The ball automorphism that takes a to the origin; it maps the unit sphere onto itself.
V3 mobius(const V3& x, const V3& a) {
  const V3 d = x - a;
  return ((1 - a.squaredNorm()) * d - d.squaredNorm() * a) / (1 - 2 * a.dot(x) + a.squaredNorm() * x.squaredNorm());
}

// Conjugate gradients on A X = B, column by column, preconditioned by a factor of a nearby
// matrix, from the X given; false if a column has not converged in 30 iterations.
bool preconditioned_solve(const Eigen::SparseMatrix<double>& A, const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& P,
                          const Eigen::MatrixXd& B, Eigen::MatrixXd& X) {
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    Eigen::VectorXd x = X.col(c), r = B.col(c) - A * x;
    const double target = 1e-7 * B.col(c).norm();  // a flow step need not be exact: the next one corrects
    Eigen::VectorXd z = P.solve(r), p = z;
    double rz = r.dot(z);
    bool done = r.norm() <= target;
    for (int k = 0; k < 30 && !done; ++k) {
      const Eigen::VectorXd Ap = A * p;
      const double alpha = rz / p.dot(Ap);
      x += alpha * p;
      r -= alpha * Ap;
      if (r.norm() <= target) done = true;
      z = P.solve(r);
      const double rz_next = r.dot(z);
      p = z + (rz_next / rz) * p;
      rz = rz_next;
    }
    if (!done) return false;
    X.col(c) = x;
  }
  return true;
}

// Where projecting the flow's nearly round result onto the sphere folds a few triangles (at
// thin parts, squeezed hardest), each vertex of a folded triangle moves to the centre of its
// neighbours, round after round, until nothing is folded.
void untangle(std::vector<V3>& x, const std::vector<Tri>& faces, double orientation) {
  std::vector<std::vector<int>> adj(x.size());
  for (const Tri& f : faces)
    for (int k = 0; k < 3; ++k) adj[std::size_t(f[k])].push_back(f[(k + 1) % 3]), adj[std::size_t(f[(k + 1) % 3])].push_back(f[k]);
  for (int round = 0; round < 200; ++round) {
    std::vector<int> moving;
    for (const Tri& f : faces)
      if (orientation * x[std::size_t(f[0])].dot(x[std::size_t(f[1])].cross(x[std::size_t(f[2])])) <= 0)
        moving.insert(moving.end(), f.begin(), f.end());
    if (moving.empty()) return;
    // The folded triangles' vertices and their neighbours: a ring wide enough to unfold.
    const std::size_t direct = moving.size();
    for (std::size_t i = 0; i < direct; ++i)
      for (int w : adj[std::size_t(moving[i])]) moving.push_back(w);
    std::sort(moving.begin(), moving.end());
    moving.erase(std::unique(moving.begin(), moving.end()), moving.end());
    for (int v : moving) {
      V3 c = V3::Zero();
      for (int w : adj[std::size_t(v)]) c += x[std::size_t(w)];
      if (c.norm() > 0) x[std::size_t(v)] = c.normalized();
    }
  }
}

}  // namespace

int closed_genus(const TriangleMesh& mesh, const std::string& which) {
  const std::size_t nv = mesh.vertices.size();
  if (mesh.faces.empty()) throw InputError(which + " has no triangles");
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const Tri& t : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a < 0 || b < 0 || std::size_t(a) >= nv || std::size_t(b) >= nv) throw InputError(which + ": a triangle refers to a missing vertex");
      edges.push_back(std::uint64_t(std::min(a, b)) << 32 | std::uint64_t(std::max(a, b)));
    }
  std::sort(edges.begin(), edges.end());
  std::size_t unique = 0, border = 0, crowded = 0;
  detail::UnionFind pieces(nv);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    ++unique;
    if (j - i == 1) ++border;
    if (j - i > 2) ++crowded;
    pieces.join(int(edges[i] >> 32), int(edges[i] & 0xffffffffu));
    i = j;
  }
  if (border) throw InputError(which + " is not closed: " + std::to_string(border) + " edges border one triangle only");
  if (crowded) throw InputError(which + " is not a surface: " + std::to_string(crowded) + " edges have more than two triangles");
  std::vector<char> used(nv, 0);
  for (const Tri& t : mesh.faces)
    for (int v : t) used[std::size_t(v)] = 1;
  std::size_t vertices = 0, roots = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) ++vertices, roots += pieces.find(int(v)) == int(v);
  if (roots > 1) throw InputError(which + " has " + std::to_string(roots) + " separate pieces; one closed surface is needed");
  const long chi = long(vertices) - long(unique) + long(mesh.faces.size());
  return int((2 - chi) / 2);
}

namespace {
// Möbius normalisation: move the centre of the original areas, placed on the sphere, to the
// origin. Damped steps; a handful suffice.
void centre_areas(std::vector<V3>& x, const std::vector<Tri>& faces, const std::vector<double>& original_area,
                  double total_area) {
  for (int it = 0; it < 100; ++it) {
    V3 c = V3::Zero();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const V3 centre = (x[std::size_t(faces[f][0])] + x[std::size_t(faces[f][1])] + x[std::size_t(faces[f][2])]).normalized();
      c += original_area[f] * centre;
    }
    c /= total_area;
    if (c.norm() < 1e-6) break;
    for (V3& p : x) p = mobius(p, 0.5 * c).normalized();
  }
}

// The map's flipped triangles and its worst |ln area ratio| against the input's shares.
void measure_distortion(const std::vector<V3>& x, const std::vector<Tri>& faces, const std::vector<double>& original_area,
                        double total_area, double orientation, SphereMap& out) {
  double sphere_total = 0;
  std::vector<double> sphere_area(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const V3 &a = x[std::size_t(faces[f][0])], &b = x[std::size_t(faces[f][1])], &c = x[std::size_t(faces[f][2])];
    sphere_total += sphere_area[f] = area(a, b, c);
    if (orientation * a.dot(b.cross(c)) <= 0) ++out.flipped;
  }
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (original_area[f] > 1e-12 * total_area && sphere_area[f] > 0)
      out.worst_area_distortion =
          std::max(out.worst_area_distortion, std::abs(std::log((sphere_area[f] / sphere_total) / (original_area[f] / total_area))));
}
}  // namespace

SphereMap sphere_map(const TriangleMesh& mesh, const std::string& which) {
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k)
    for (double c : mesh.vertices[k])
      if (!std::isfinite(c) || std::abs(c) > detail::kMaxCoordinate)
        throw InputError(which + ": vertex " + std::to_string(k) + " is not a finite point");
  if (int g = closed_genus(mesh, which); g != 0)
    throw InputError(which + " is a closed surface of genus " + std::to_string(g) + "; the sphere domain needs genus 0");
  const std::size_t n = mesh.vertices.size();
  std::vector<V3> x(n);
  for (std::size_t v = 0; v < n; ++v) x[v] = ev(mesh.vertices[v]);
  Eigen::VectorXd m = vertex_areas(x, mesh.faces);
  normalise(x, m);
  std::vector<double> original_area(mesh.faces.size());
  double total_area = 0, volume = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const V3 &a = x[std::size_t(mesh.faces[f][0])], &b = x[std::size_t(mesh.faces[f][1])], &c = x[std::size_t(mesh.faces[f][2])];
    total_area += original_area[f] = area(a, b, c);
    volume += a.dot(b.cross(c));
  }
  const double orientation = volume >= 0 ? 1.0 : -1.0;  // inward-facing meshes map just as well
  // The flow: (M_t + δ L) x_{t+1} = M_t x_t with the cotangent weights of the input (the
  // "conformalized" flow does not degenerate as plain mean curvature flow does).
  const Eigen::SparseMatrix<double> L = stiffness(x, mesh.faces);
  const double delta = 0.5;  // in units of the unit-area mesh: large implicit steps stay stable
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  SphereMap out;
  Eigen::MatrixXd X(Eigen::Index(n), 3), B(Eigen::Index(n), 3);
  double previous = 1e300;
  for (int it = 0; it < 60; ++it) {
    m = vertex_areas(x, mesh.faces);
    Eigen::SparseMatrix<double> A = delta * L;
    for (std::size_t v = 0; v < n; ++v) A.coeffRef(Eigen::Index(v), Eigen::Index(v)) += m(Eigen::Index(v));
    for (std::size_t v = 0; v < n; ++v) B.row(Eigen::Index(v)) = m(Eigen::Index(v)) * x[v].transpose(), X.row(Eigen::Index(v)) = x[v].transpose();
    // Only the masses change between steps: the first step's factor preconditions conjugate
    // gradients for the others (a few iterations each), and is refactored if they stall.
    if (it == 0 || !preconditioned_solve(A, solver, B, X)) {
      if (it == 0) solver.analyzePattern(A);
      solver.factorize(A);
      if (solver.info() != Eigen::Success) throw InputError(which + ": the sphere map's flow could not be solved");
      X = solver.solve(B);
    }
    if (!X.allFinite()) throw InputError(which + ": the sphere map's flow diverged");
    for (std::size_t v = 0; v < n; ++v) x[v] = X.row(Eigen::Index(v)).transpose();
    m = vertex_areas(x, mesh.faces);
    normalise(x, m);
    out.iterations = it + 1;
    double mean = 0;
    for (const V3& p : x) mean += p.norm();
    mean /= double(n);
    double worst = 0;
    for (const V3& p : x) worst = std::max(worst, std::abs(p.norm() - mean) / mean);
    // Round, or as round as the input's cotangent weights allow (the flow's discrete fixed
    // point is a sphere to within a fraction of a per cent).
    if (worst < 1e-3 || (worst < 0.05 && worst > 0.95 * previous)) break;
    previous = worst;
  }
  for (V3& p : x) p.normalize();
  untangle(x, mesh.faces, orientation);
  centre_areas(x, mesh.faces, original_area, total_area);
  out.points.resize(n);
  for (std::size_t v = 0; v < n; ++v) out.points[v] = vec(x[v]);
  measure_distortion(x, mesh.faces, original_area, total_area, orientation, out);
  return out;
}

std::vector<MeshPoint> locate_on_sphere(const std::vector<Vec3>& mapped, const std::vector<Tri>& faces,
                                        const std::vector<Vec3>& queries) {
  return detail::closest_on_triangles(TriangleMesh{mapped, faces}, queries);
}

SphereWarp::SphereWarp(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool exact) {
  if (from.size() != to.size() || from.size() < 3)
    throw InputError("a sphere warp needs the same number (at least 3) of points on both sides");
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) H += ev(from[k]).normalized() * ev(to[k]).normalized().transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) < 1e-9 * std::max(svd.singularValues()(0), 1e-300))
    throw InputError("the landmarks lie on one great circle of the sphere: no rotation aligns them");
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_[std::size_t(r * 3 + c)] = R(r, c);
  if (!exact) return;  // no displacement: the rotation alone
  const std::size_t k = from.size();
  std::vector<V3> c(k);
  for (std::size_t i = 0; i < k; ++i) c[i] = R * ev(from[i]).normalized();
  // Each landmark's reach: the distance to its nearest neighbour, so that the displacements
  // of neighbouring landmarks blend and the far side of the sphere stays put.
  std::vector<double> nearest(k, 4.0);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      if (i != j) nearest[i] = std::min(nearest[i], (c[i] - c[j]).norm());
  std::vector<double> sorted = nearest;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k / 2), sorted.end());
  width_ = std::max(1.5 * sorted[k / 2], 1e-6);
  const auto K = Eigen::Index(k);
  Eigen::MatrixXd Phi(K, K), rhs(K, 3);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) Phi(Eigen::Index(i), Eigen::Index(j)) = std::exp(-(c[i] - c[j]).squaredNorm() / (width_ * width_));
    Phi(Eigen::Index(i), Eigen::Index(i)) += 1e-12;
    rhs.row(Eigen::Index(i)) = (ev(to[i]).normalized() - c[i]).transpose();
  }
  Eigen::MatrixXd W = Phi.ldlt().solve(rhs);
  if (!W.allFinite()) throw InputError("two landmarks coincide on the sphere");
  for (std::size_t i = 0; i < k; ++i) centres_.push_back(vec(c[i])), weights_.push_back({W(Eigen::Index(i), 0), W(Eigen::Index(i), 1), W(Eigen::Index(i), 2)});
}

Vec3 SphereWarp::operator()(const Vec3& p) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(R_.data());
  V3 y = R * ev(p);
  const V3 base = y;
  for (std::size_t i = 0; i < centres_.size(); ++i)
    y += std::exp(-(base - ev(centres_[i])).squaredNorm() / (width_ * width_)) * ev(weights_[i]);
  return vec(y.normalized());
}

}  // namespace coremorph

// Point location on 2D triangles and the remeshing of the supermesh onto one scan.
#include "detail/supermesh_remesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Sparse>

#include "coremorph/errors.hpp"
#include "detail/scan_holes.hpp"

namespace coremorph::detail {
namespace {

// Uniform grid over 2D triangles: the point location of remeshing, expected O(1) per query.
class TriangleGrid {
 public:
  TriangleGrid(const std::vector<Vec2>& pts, const std::vector<Tri>& tris) : pts_(pts), tris_(tris) {
    lo_ = hi_ = pts.empty() ? Vec2{} : pts[0];
    for (Vec2 p : pts) lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)}, hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
    double w = std::max(hi_.x - lo_.x, 1e-300), h = std::max(hi_.y - lo_.y, 1e-300);
    n_ = std::max(1, int(std::sqrt(double(tris.size()) / 2.0)));
    cw_ = w / n_, ch_ = h / n_;
    cells_.assign(std::size_t(n_) * n_, {});
    for (std::size_t k = 0; k < tris.size(); ++k) {
      Vec2 a = pts[tris[k][0]], b = pts[tris[k][1]], c = pts[tris[k][2]];
      int x0 = cx(std::min({a.x, b.x, c.x})), x1 = cx(std::max({a.x, b.x, c.x}));
      int y0 = cy(std::min({a.y, b.y, c.y})), y1 = cy(std::max({a.y, b.y, c.y}));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[std::size_t(y) * n_ + x].push_back(int(k));
    }
  }
  // Every triangle holding p (with a small tolerance), with barycentric coordinates.
  template <class Fn>
  void locate(Vec2 p, Fn&& fn) const {
    if (p.x < lo_.x - cw_ || p.x > hi_.x + cw_ || p.y < lo_.y - ch_ || p.y > hi_.y + ch_) return;
    for (int k : cells_[std::size_t(cy(p.y)) * n_ + cx(p.x)]) {
      Vec2 a = pts_[tris_[k][0]], b = pts_[tris_[k][1]], c = pts_[tris_[k][2]];
      double det = cross(b - a, c - a);
      if (det == 0) continue;
      double l1 = cross(p - a, c - a) / det, l2 = cross(b - a, p - a) / det, l0 = 1 - l1 - l2;
      const double eps = -1e-10;
      if (l0 >= eps && l1 >= eps && l2 >= eps) fn(k, std::array<double, 3>{l0, l1, l2});
    }
  }

 private:
  int cx(double x) const { return std::clamp(int((x - lo_.x) / cw_), 0, n_ - 1); }
  int cy(double y) const { return std::clamp(int((y - lo_.y) / ch_), 0, n_ - 1); }
  const std::vector<Vec2>& pts_;
  const std::vector<Tri>& tris_;
  Vec2 lo_, hi_;
  int n_ = 1;
  double cw_ = 1, ch_ = 1;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

std::vector<Hit> locate_all(const std::vector<Vec2>& queries, const std::vector<double>& query_depth,
                            const std::vector<Vec2>& pts2d, const std::vector<double>& depth, const std::vector<Tri>& tris) {
  TriangleGrid grid(pts2d, tris);
  std::vector<Hit> out(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    double best = std::numeric_limits<double>::infinity();
    grid.locate(queries[q], [&](int k, const std::array<double, 3>& l) {
      double d = l[0] * depth[tris[k][0]] + l[1] * depth[tris[k][1]] + l[2] * depth[tris[k][2]];
      if (std::abs(d - query_depth[q]) < best) best = std::abs(d - query_depth[q]), out[q] = {k, l};
    });
  }
  return out;
}

Hit nearest_triangle(Vec2 q, const std::vector<Vec2>& pts2d, const std::vector<Tri>& tris, double& distance) {
  Hit best;
  distance = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const Vec2 a = pts2d[tris[f][0]], b = pts2d[tris[f][1]], c = pts2d[tris[f][2]];
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(std::abs(area) > 0)) continue;
    // Inside (barycentrics ≥ 0): distance 0; else the nearest point on one of the edges.
    const double u = ((b.x - q.x) * (c.y - q.y) - (b.y - q.y) * (c.x - q.x)) / area;
    const double v = ((c.x - q.x) * (a.y - q.y) - (c.y - q.y) * (a.x - q.x)) / area;
    std::array<double, 3> bary{u, v, 1 - u - v};
    double d = 0;
    if (bary[0] < 0 || bary[1] < 0 || bary[2] < 0) {
      d = std::numeric_limits<double>::infinity();
      const Vec2 corner[3] = {a, b, c};
      for (int e = 0; e < 3; ++e) {
        const Vec2 p = corner[e], r = corner[(e + 1) % 3];
        const double len2 = (r.x - p.x) * (r.x - p.x) + (r.y - p.y) * (r.y - p.y);
        const double t = len2 > 0 ? std::clamp(((q.x - p.x) * (r.x - p.x) + (q.y - p.y) * (r.y - p.y)) / len2, 0.0, 1.0) : 0.0;
        const double dx = p.x + t * (r.x - p.x) - q.x, dy = p.y + t * (r.y - p.y) - q.y;
        if (const double de = std::sqrt(dx * dx + dy * dy); de < d) {
          d = de;
          bary = {0, 0, 0};
          bary[e] = 1 - t, bary[(e + 1) % 3] = t;
        }
      }
    }
    if (d < distance) distance = d, best.tri = int(f), best.bary = bary;
  }
  return best;
}

Vec3 lift(const Hit& h, const std::vector<Vec3>& v, const std::vector<Tri>& tris) {
  const Tri& t = tris[h.tri];
  Vec3 p{0, 0, 0};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) p[c] += h.bary[k] * v[t[k]][c];
  return p;
}

namespace {

// Offsets of the `unknown` vertices (one connected set) as the biharmonic extension of the
// placed ones: least squares on the uniform Laplacian rows that reach only placed or unknown
// vertices, so the fill meets the rim with its slope. False when no row ties it to the rim.
bool fill_biharmonic(const std::vector<int>& unknown, const std::vector<std::vector<int>>& adj, const std::vector<char>& placed,
                     std::vector<Vec3>& offset) {
  std::vector<int> local(adj.size(), -1);
  for (std::size_t k = 0; k < unknown.size(); ++k) local[std::size_t(unknown[k])] = int(k);
  std::vector<int> rows = unknown;  // the unknowns' rows and their placed neighbours'
  for (int v : unknown)
    for (int w : adj[std::size_t(v)])
      if (placed[std::size_t(w)]) rows.push_back(w);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<Eigen::Vector3d> rhs;
  bool tied = false;
  for (int r : rows) {
    const auto& nb = adj[std::size_t(r)];
    if (nb.empty() || std::any_of(nb.begin(), nb.end(), [&](int w) { return !placed[std::size_t(w)] && local[std::size_t(w)] < 0; }))
      continue;
    // (L x)_r = mean of the neighbours − x_r; known terms move to the right-hand side.
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    const double share = 1.0 / double(nb.size());
    bool touches_unknown = false, touches_known = false;
    auto term = [&](int v, double c) {
      if (local[std::size_t(v)] >= 0) {
        entries.emplace_back(int(rhs.size()), local[std::size_t(v)], c), touches_unknown = true;
      } else {
        b -= c * Eigen::Vector3d(offset[std::size_t(v)][0], offset[std::size_t(v)][1], offset[std::size_t(v)][2]), touches_known = true;
      }
    };
    term(r, -1.0);
    for (int w : nb) term(w, share);
    if (!touches_unknown) continue;  // a row of known values alone: nothing to fit
    tied = tied || touches_known;
    rhs.push_back(b);
  }
  if (!tied) return false;
  Eigen::SparseMatrix<double> L(Eigen::Index(rhs.size()), Eigen::Index(unknown.size()));
  L.setFromTriplets(entries.begin(), entries.end());
  Eigen::MatrixXd B(Eigen::Index(rhs.size()), 3);
  for (std::size_t r = 0; r < rhs.size(); ++r) B.row(Eigen::Index(r)) = rhs[r].transpose();
  Eigen::SparseMatrix<double> A = L.transpose() * L;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return false;
  Eigen::MatrixXd X = solver.solve(L.transpose() * B);
  if (solver.info() != Eigen::Success || !X.allFinite()) return false;
  for (std::size_t k = 0; k < unknown.size(); ++k)
    offset[std::size_t(unknown[k])] = {X(Eigen::Index(k), 0), X(Eigen::Index(k), 1), X(Eigen::Index(k), 2)};
  return true;
}

}  // namespace

// Supermesh vertex → triangle of the warped scan → barycentric lift onto the scan's own
// (aligned) triangle; holes filled from their rims; then the waves of neighbours' offsets.
std::vector<Vec3> remesh(const std::vector<Vec2>& super2d, const std::vector<double>& super_depth,
                         const std::vector<Vec3>& super3d, const std::vector<std::vector<int>>& super_adj,
                         const std::vector<Vec2>& scan2d, const std::vector<double>& scan_depth, const FaceScan& scan,
                         const std::vector<Vec3>& scan3d, const std::vector<std::vector<Vec2>>& holes, double& placed_share,
                         double& in_holes_share, std::vector<char>& on_scan) {
  std::vector<Hit> hits = locate_all(super2d, super_depth, scan2d, scan_depth, scan.faces);
  const std::size_t n = super2d.size();
  const std::vector<char> in_hole = inside_any(super2d, holes);
  std::vector<Vec3> out(n);
  std::vector<char> placed(n, 0);
  std::size_t count = 0, holed = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (in_hole[v]) ++holed;
    else if (hits[v].tri >= 0) out[v] = lift(hits[v], scan3d, scan.faces), placed[v] = 1, ++count;
  }
  placed_share = n ? double(count) / double(n) : 0.0;
  in_holes_share = n ? double(holed) / double(n) : 0.0;
  if (count == 0) throw InputError("a face does not overlap the reference at all after warping");
  on_scan = placed;
  std::vector<Vec3> offset(n, Vec3{0, 0, 0});
  for (std::size_t v = 0; v < n; ++v)
    if (placed[v])
      for (int c = 0; c < 3; ++c) offset[v][c] = out[v][c] - super3d[v][c];
  if (holed) {  // each connected set of hole vertices on its own: small systems
    std::vector<char> seen(n, 0);
    std::vector<int> group, stack;
    for (std::size_t s = 0; s < n; ++s) {
      if (!in_hole[s] || seen[s]) continue;
      group.clear();
      stack.assign(1, int(s));
      seen[s] = 1;
      while (!stack.empty()) {
        int v = stack.back();
        stack.pop_back();
        group.push_back(v);
        for (int w : super_adj[std::size_t(v)])
          if (in_hole[std::size_t(w)] && !seen[std::size_t(w)]) seen[std::size_t(w)] = 1, stack.push_back(w);
      }
      if (!fill_biharmonic(group, super_adj, placed, offset)) continue;  // not tied to the rim: the waves take it
      for (int v : group) {
        for (int c = 0; c < 3; ++c) out[std::size_t(v)][c] = super3d[std::size_t(v)][c] + offset[std::size_t(v)][c];
        placed[std::size_t(v)] = 1, ++count;
      }
    }
  }
  std::vector<std::size_t> wave;
  while (count < n) {
    wave.clear();
    for (std::size_t v = 0; v < n; ++v)
      if (!placed[v])
        for (int w : super_adj[v])
          if (placed[w]) { wave.push_back(v); break; }
    if (wave.empty()) break;  // parts of the supermesh not connected to any placed vertex
    std::vector<Vec3> moved(wave.size());
    for (std::size_t k = 0; k < wave.size(); ++k) {
      std::size_t v = wave[k];
      Vec3 shift{0, 0, 0};
      int m = 0;
      for (int w : super_adj[v])
        if (placed[w]) {
          for (int c = 0; c < 3; ++c) shift[c] += out[w][c] - super3d[w][c];
          ++m;
        }
      for (int c = 0; c < 3; ++c) moved[k][c] = super3d[v][c] + shift[c] / m;
    }
    for (std::size_t k = 0; k < wave.size(); ++k) out[wave[k]] = moved[k], placed[wave[k]] = 1, ++count;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!placed[v]) out[v] = super3d[v];
  return out;
}

}  // namespace coremorph::detail

// The 3D growth morph: validation, corefinement, then the pieces of each method (see
// mesh_morph.hpp for the two-piece Perimeter scheme and the Projection supermesh).
#include "coremorph/mesh_morph.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <exception>

#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "coremorph/errors.hpp"
#include "detail/mesh_box.hpp"
#include "detail/mesh_cgal.hpp"
#include "detail/piece_tracks.hpp"
#include "detail/point_search.hpp"
#include "detail/point_hash.hpp"
#include "detail/principal_axes.hpp"
#include "detail/sample_frames.hpp"
#include "detail/solid_growth.hpp"
#include "detail/stage_timer.hpp"
#include "detail/union_find.hpp"
#include "detail/vertex_neighbours.hpp"

namespace coremorph {
namespace {

using detail::CorefinedPair;
using detail::FaceSide;

double dist2(const Vec3& a, const Vec3& b) {
  double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}


// Perimeter growing on one corefined mesh: multi-source BFS from the chain vertices gives the
// topological distance; each vertex's path follows BFS parents (the nearest vertex one level
// closer) down to a chain. Vertices no chain reaches (containment) go halfway to their
// closest point on the other mesh.
std::shared_ptr<PieceTracks> perimeter_piece(const TriangleMesh& m, const std::vector<char>& chain,
                                             const std::vector<FaceSide>& side, const TriangleMesh& other,
                                             bool growing, double t0, double t1) {
  const int n = int(m.vertices.size());
  auto tracks = std::make_shared<PieceTracks>();
  tracks->pos = m.vertices;
  tracks->mode.assign(n, PieceTracks::kFixed);
  tracks->parent.assign(n, -1);
  tracks->grows.assign(n, growing);
  tracks->t0 = t0, tracks->t1 = t1;

  auto adj = detail::vertex_neighbours(m.vertices.size(), m.faces, [&side](std::size_t f) { return side[f] != detail::kShared; });
  std::vector<int> level(n, -1), frontier, next;
  for (int v = 0; v < n; ++v)
    if (chain[v] && !adj[v].empty()) level[v] = 0, frontier.push_back(v);
  for (int d = 1; !frontier.empty(); ++d) {
    next.clear();
    for (int u : frontier)
      for (int w : adj[u])
        if (level[w] < 0) level[w] = d, next.push_back(w);
    for (int w : next) {  // parent: the nearest neighbour one level closer to the chains
      int best = -1;
      for (int u : adj[w])
        if (level[u] == d - 1 && (best < 0 || dist2(m.vertices[u], m.vertices[w]) < dist2(m.vertices[best], m.vertices[w])))
          best = u;
      tracks->parent[w] = best;
      tracks->mode[w] = PieceTracks::kTree;
    }
    std::swap(frontier, next);
  }
  // Signed distances: a vertex takes the side of any of its non-shared faces.
  tracks->distance.assign(n, 0);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (side[f] != detail::kShared)
      for (int v : m.faces[f])
        if (level[v] > 0) tracks->distance[v] = side[f] == detail::kOutside ? level[v] : -level[v];
  std::vector<Vec3> lost;
  std::vector<int> lost_index;
  for (int v = 0; v < n; ++v)
    if (level[v] < 0 && !adj[v].empty()) lost.push_back(m.vertices[v]), lost_index.push_back(v);
  if (!lost.empty()) {
    tracks->target.assign(n, Vec3{});
    std::vector<Vec3> near = detail::closest_points(other, lost);
    for (std::size_t k = 0; k < lost.size(); ++k) {
      int v = lost_index[k];
      tracks->mode[v] = PieceTracks::kStraight;
      for (int c = 0; c < 3; ++c) tracks->target[v][c] = 0.5 * (m.vertices[v][c] + near[k][c]);
    }
  }
  tracks->finalize();
  return tracks;
}

// Plane through a part's chains (PCA). A chain whose points are nearly collinear does not
// define a plane; then the plane is fitted to all of the part's vertices instead.
void fit_plane(const std::vector<Vec3>& chain_pts, const std::vector<Vec3>& all_pts, Eigen::Vector3d& origin,
               Eigen::Vector3d& u, Eigen::Vector3d& v) {
  detail::PrincipalAxes pca = detail::principal_axes(chain_pts);
  if (chain_pts.size() < 3 || pca.variances(1) <= 1e-6 * pca.variances(2)) pca = detail::principal_axes(all_pts);
  origin = pca.centroid;
  u = pca.axes.col(2), v = pca.axes.col(1);
}

struct Projected {
  std::vector<Vec2> pts;
};

Projected project(const std::vector<Vec3>& pts, const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                  const Eigen::Vector3d& v) {
  Projected out;
  for (const Vec3& p : pts) {
    Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - o;
    out.pts.push_back({d.dot(u), d.dot(v)});
  }
  return out;
}

// The correspondence of one part (report §4.3.1, Fig. 4.13). Both chains' sides are projected
// on a plane fitted to the part's chains, and Voronoi cells of the C_out vertices are built
// there (2D Delaunay). A C_out vertex goes to the C_in vertex of its cell that is nearest in 3D;
// with none in its cell, it goes to the nearest C_in vertex on the plane. A C_in vertex goes
// to the C_out vertex whose cell holds it.
struct PartMatch {
  std::vector<int> outer_to_inner, inner_to_outer;
};

PartMatch match_part(const std::vector<Vec3>& outer, const std::vector<Vec3>& inner, const std::vector<Vec3>& chain_pts) {
  std::vector<Vec3> all(outer);
  all.insert(all.end(), inner.begin(), inner.end());
  Eigen::Vector3d o, u, v;
  fit_plane(chain_pts.empty() ? all : chain_pts, all, o, u, v);
  Projected po = project(outer, o, u, v), pi = project(inner, o, u, v);
  PartMatch m;
  m.inner_to_outer = detail::nearest_sites(po.pts, pi.pts);
  m.outer_to_inner.assign(outer.size(), -1);
  for (std::size_t k = 0; k < inner.size(); ++k) {
    int c = m.inner_to_outer[k];
    int& best = m.outer_to_inner[c];
    if (best < 0 || dist2(inner[k], outer[c]) < dist2(inner[best], outer[c])) best = int(k);
  }
  std::vector<Vec2> empty_cells;
  std::vector<std::size_t> empty_index;
  for (std::size_t k = 0; k < outer.size(); ++k)
    if (m.outer_to_inner[k] < 0) empty_cells.push_back(po.pts[k]), empty_index.push_back(k);
  if (!empty_cells.empty()) {
    std::vector<int> near = detail::nearest_sites(pi.pts, empty_cells);
    for (std::size_t j = 0; j < empty_index.size(); ++j) m.outer_to_inner[empty_index[j]] = near[j];
  }
  return m;
}

// A part joins the patches that meet at its chains: A-outside with B-inside (absorbed), or
// B-outside with A-inside (grown); with each part (by its root patch), its chain points.
// Chain points are bit-identical in A and B. Patches of B are numbered from na.
struct ProjectionParts {
  detail::UnionFind parts;
  std::unordered_map<int, std::vector<Vec3>> chain_of;
};
ProjectionParts projection_parts(const CorefinedPair& cp, const std::vector<FaceSide>& patch_side, int na) {
  const TriangleMesh &A = cp.A, &B = cp.B;
  detail::UnionFind parts(patch_side.size());
  std::unordered_map<Vec3, std::vector<int>, detail::ExactPointHash, detail::ExactPointEqual> chain_patches;
  auto note_chain = [&](const TriangleMesh& m, const std::vector<char>& chain, const std::vector<int>& patch, int offset) {
    for (std::size_t f = 0; f < m.faces.size(); ++f)
      for (int v : m.faces[f])
        if (chain[v]) chain_patches[m.vertices[v]].push_back(offset + patch[f]);
  };
  note_chain(A, cp.chain_a, cp.patch_a, 0);
  note_chain(B, cp.chain_b, cp.patch_b, na);
  std::unordered_map<int, std::vector<Vec3>> chain_of;
  for (auto& [pt, ps] : chain_patches) {
    std::sort(ps.begin(), ps.end());
    ps.erase(std::unique(ps.begin(), ps.end()), ps.end());
    for (int p : ps)
      for (int q : ps)
        if ((p < na) != (q < na) && patch_side[p] != detail::kShared && patch_side[q] != detail::kShared &&
            patch_side[p] != patch_side[q])
          parts.join(p, q);
  }
  for (auto& [pt, ps] : chain_patches)
    for (int p : ps)
      if (patch_side[p] != detail::kShared) {
        auto& c = chain_of[parts.find(p)];
        if (c.empty() || c.back() != pt) c.push_back(pt);
      }
  return {std::move(parts), std::move(chain_of)};
}

// Projection growing. Every moving vertex of A and of B gets a partner vertex on the other
// mesh through its part's correspondence. A single supermesh with one path per vertex cannot
// show C_in exactly at the ends (a C_out vertex reaches one C_in vertex only; measured 2–18 %
// of the diagonal on the test pairs), so the pieces meet halfway instead: piece 0 (A) moves
// each vertex halfway to its partner during [0, ½], piece 1 (B) comes from halfway during [½, 1].
void projection_partners(const CorefinedPair& cp, std::vector<Vec3>& partner_a, std::vector<Vec3>& partner_b,
                         std::vector<char>& moves_a, std::vector<char>& moves_b) {
  const TriangleMesh &A = cp.A, &B = cp.B;
  int na = 0, nb = 0;
  for (int p : cp.patch_a) na = std::max(na, p + 1);
  for (int p : cp.patch_b) nb = std::max(nb, p + 1);
  std::vector<FaceSide> patch_side(na + nb, detail::kShared);
  for (std::size_t f = 0; f < A.faces.size(); ++f) patch_side[cp.patch_a[f]] = cp.side_a[f];
  for (std::size_t f = 0; f < B.faces.size(); ++f) patch_side[na + cp.patch_b[f]] = cp.side_b[f];

  ProjectionParts grouped = projection_parts(cp, patch_side, na);
  detail::UnionFind& parts = grouped.parts;
  auto& chain_of = grouped.chain_of;

  // Each part's C_out (the outside patch vertices) and C_in (the inside patch vertices).
  struct Side { std::vector<Vec3> pts; std::vector<std::pair<int, int>> owner; };  // (mesh 0/1, vertex)
  std::unordered_map<int, Side> outer_of, inner_of;
  auto collect = [&](const TriangleMesh& m, const std::vector<FaceSide>& side, const std::vector<int>& patch,
                     const std::vector<char>& chain, int offset, int which, std::vector<char>& moves) {
    moves.assign(m.vertices.size(), 0);
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      if (side[f] == detail::kShared) continue;
      int part = parts.find(offset + patch[f]);
      for (int v : m.faces[f]) {
        if (chain[v] || moves[v]) continue;
        moves[v] = 1;
        Side& s = (side[f] == detail::kOutside ? outer_of : inner_of)[part];
        s.pts.push_back(m.vertices[v]);
        s.owner.push_back({which, v});
      }
    }
  };
  collect(A, cp.side_a, cp.patch_a, cp.chain_a, 0, 0, moves_a);
  collect(B, cp.side_b, cp.patch_b, cp.chain_b, na, 1, moves_b);
  partner_a = A.vertices;
  partner_b = B.vertices;
  auto set_partner = [&](std::pair<int, int> who, const Vec3& p) { (who.first == 0 ? partner_a : partner_b)[who.second] = p; };
  auto nearest_of = [](const std::vector<Vec3>& pts, const Vec3& p) {
    return *std::min_element(pts.begin(), pts.end(), [&](const Vec3& a, const Vec3& b) { return dist2(a, p) < dist2(b, p); });
  };
  std::vector<int> keys;
  for (auto& [part, s] : outer_of) keys.push_back(part);
  for (auto& [part, s] : inner_of) keys.push_back(part);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (int part : keys) {
    Side& out = outer_of[part];
    Side& in = inner_of[part];
    const std::vector<Vec3>& chain_pts = chain_of[part];
    if (out.pts.empty() || in.pts.empty()) {
      // One side of the part is nothing but chain vertices: the other side goes to them.
      Side& moving = out.pts.empty() ? in : out;
      if (chain_pts.empty()) throw std::runtime_error("projection growing: a part has no chain");
      for (std::size_t k = 0; k < moving.pts.size(); ++k) set_partner(moving.owner[k], nearest_of(chain_pts, moving.pts[k]));
      continue;
    }
    PartMatch m = match_part(out.pts, in.pts, chain_pts);
    for (std::size_t k = 0; k < out.pts.size(); ++k) set_partner(out.owner[k], in.pts[m.outer_to_inner[k]]);
    for (std::size_t k = 0; k < in.pts.size(); ++k) set_partner(in.owner[k], out.pts[m.inner_to_outer[k]]);
  }
}

std::shared_ptr<PieceTracks> halfway_piece(const TriangleMesh& m, const std::vector<Vec3>& partner,
                                           const std::vector<char>& moves, bool growing, double t0, double t1) {
  const std::size_t n = m.vertices.size();
  auto tracks = std::make_shared<PieceTracks>();
  tracks->pos = m.vertices;
  tracks->mode.assign(n, PieceTracks::kFixed);
  tracks->parent.assign(n, -1);
  tracks->grows.assign(n, growing);
  tracks->target.assign(n, Vec3{});
  tracks->t0 = t0, tracks->t1 = t1;
  for (std::size_t v = 0; v < n; ++v) {
    if (!moves[v]) continue;
    tracks->mode[v] = PieceTracks::kStraight;
    for (int c = 0; c < 3; ++c) tracks->target[v][c] = 0.5 * (m.vertices[v][c] + partner[v][c]);
  }
  tracks->finalize();
  return tracks;
}

}  // namespace

MeshPiece::MeshPiece(std::vector<Tri> faces, double t0, double t1, std::shared_ptr<const PieceMotion> motion,
                     std::vector<int> source_faces)
    : faces_(std::move(faces)), source_faces_(std::move(source_faces)), t0_(t0), t1_(t1), motion_(std::move(motion)) {
  if (source_faces_.empty()) source_faces_.assign(faces_.size(), -1);
}

MeshPiece::MeshPiece(std::vector<Tri> faces, double t0, double t1, std::shared_ptr<const PieceMotion> motion,
                     std::vector<int> source_faces, std::vector<signed char> source_inputs, std::vector<Vec3> rest)
    : MeshPiece(std::move(faces), t0, t1, std::move(motion), std::move(source_faces)) {
  source_inputs_ = std::move(source_inputs);
  rest_ = std::move(rest);
}

std::size_t MeshPiece::vertex_count() const { return motion_->vertex_count(); }

const std::vector<int>& MeshPiece::topological_distance() const { return motion_->topological_distance(); }

void MeshPiece::evaluate(double t, Interpolation interpolation, double* out) const {
  motion_->evaluate(t, interpolation, out);
}

void MeshPiece::sample(const double* times, std::size_t count, Interpolation interpolation, double* out) const {
  detail::sample_frames(times, count, 3 * vertex_count(), out,
                        [&](double t, double* frame) { evaluate(t, interpolation, frame); });
}

MeshMorph morph_meshes(const TriangleMesh& source, const TriangleMesh& target, const MeshMorphOptions& options) {
  if (options.method == GrowthMethod::Midpoint)
    throw InputError("midpoint growing is 2D only (report §4.3.1); use perimeter or projection");
  if (!(options.cell_size >= 0) || !std::isfinite(options.cell_size))
    throw InputError("cell_size must be a finite number ≥ 0");
  if (!(options.edge_length >= 0) || !std::isfinite(options.edge_length))
    throw InputError("edge_length must be a finite number ≥ 0");
  auto progress = [&](double lo, double hi) {
    return std::function<void(double)>([&, lo, hi](double f) {
      if (options.progress) options.progress(lo + (hi - lo) * f);
    });
  };
  MeshMorph out;
  detail::StageTimer timer;
  auto lap = [&timer](const char* what) { timer.report("%-28s %7.3f s\n", what, timer.lap()); };
  // Harmonic growth spends most of its time after corefinement, the others before.
  const double split = options.method == GrowthMethod::Harmonic ? 0.3 : 0.8;
  CorefinedPair cp = detail::prepare_and_corefine(source, target, options.edge_length, out.repairs, progress(0.0, split));
  lap("validation and corefinement");

  auto count = [](const std::vector<FaceSide>& side, FaceSide s) { return std::count(side.begin(), side.end(), s); };
  const auto a_in = count(cp.side_a, detail::kInside), b_in = count(cp.side_b, detail::kInside);
  const auto a_shared = count(cp.side_a, detail::kShared), b_shared = count(cp.side_b, detail::kShared);
  const bool chains = std::find(cp.chain_a.begin(), cp.chain_a.end(), 1) != cp.chain_a.end();
  if (a_shared == std::ptrdiff_t(cp.A.faces.size()) && b_shared == std::ptrdiff_t(cp.B.faces.size()))
    throw InputError("source and target are the same shape: nothing to morph");
  if (a_in == 0 && b_in == 0)
    throw InputError(chains ? "source and target touch but do not overlap: their core has zero volume"
                            : "source and target do not overlap");
  if (options.method == GrowthMethod::Harmonic) {
    out.pieces = detail::harmonic_growth(cp, options.timing, options.cell_size, out.info, progress(split, 1.0));
    lap("harmonic growth");
    if (options.progress) options.progress(1.0);
    return out;
  }
  out.info.contained = !chains;
  out.info.chain_vertices = int(std::count(cp.chain_a.begin(), cp.chain_a.end(), 1));
  auto patches = [](const std::vector<FaceSide>& side, const std::vector<int>& patch) {
    std::vector<int> ids;
    for (std::size_t f = 0; f < side.size(); ++f)
      if (side[f] == detail::kOutside) ids.push_back(patch[f]);
    std::sort(ids.begin(), ids.end());
    return int(std::unique(ids.begin(), ids.end()) - ids.begin());
  };
  out.info.absorbed_parts = patches(cp.side_a, cp.patch_a);
  out.info.grown_parts = patches(cp.side_b, cp.patch_b);

  if (options.method == GrowthMethod::Projection && chains) {
    std::vector<Vec3> partner_a, partner_b;
    std::vector<char> moves_a, moves_b;
    projection_partners(cp, partner_a, partner_b, moves_a, moves_b);
    out.pieces.emplace_back(cp.A.faces, 0.0, 0.5, halfway_piece(cp.A, partner_a, moves_a, false, 0.0, 0.5), cp.origin_a);
    out.pieces.emplace_back(cp.B.faces, 0.5, 1.0, halfway_piece(cp.B, partner_b, moves_b, true, 0.5, 1.0), cp.origin_b);
  } else {
    auto a = perimeter_piece(cp.A, cp.chain_a, cp.side_a, cp.B, false, 0.0, 0.5);
    progress(0.8, 1.0)(0.5);
    auto b = perimeter_piece(cp.B, cp.chain_b, cp.side_b, cp.A, true, 0.5, 1.0);
    out.pieces.emplace_back(cp.A.faces, 0.0, 0.5, a, cp.origin_a);
    out.pieces.emplace_back(cp.B.faces, 0.5, 1.0, b, cp.origin_b);
  }
  lap("paths");
  if (options.progress) options.progress(1.0);
  return out;
}

}  // namespace coremorph

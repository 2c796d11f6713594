#include "detail/vertex_track.hpp"

#include <algorithm>
#include <cmath>

namespace coremorph {
namespace {

// Centripetal Catmull–Rom on the segment p1→p2 at u in [0,1] (Barry–Goldman form).
// Missing or coincident neighbours are replaced by reflections, so path ends stay exact.
Vec2 catmull_rom(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double u) {
  const double eps = 1e-14 * (1.0 + norm(p1) + norm(p2));
  double d12 = distance(p1, p2);
  if (d12 <= eps || u <= 0.0) return p1;
  if (u >= 1.0) return p2;
  if (distance(p0, p1) <= eps) p0 = p1 - (p2 - p1);
  if (distance(p2, p3) <= eps) p3 = p2 + (p2 - p1);
  double t0 = 0.0;
  double t1 = t0 + std::sqrt(distance(p0, p1));
  double t2 = t1 + std::sqrt(d12);
  double t3 = t2 + std::sqrt(distance(p2, p3));
  double t = t1 + u * (t2 - t1);
  auto mix = [](Vec2 a, Vec2 b, double ta, double tb, double tt) {
    return lerp(a, b, (tt - ta) / (tb - ta));
  };
  Vec2 a1 = mix(p0, p1, t0, t1, t), a2 = mix(p1, p2, t1, t2, t), a3 = mix(p2, p3, t2, t3, t);
  Vec2 b1 = mix(a1, a2, t0, t2, t), b2 = mix(a2, a3, t1, t3, t);
  return mix(b1, b2, t1, t2, t);
}

// A track's path seen as a point sequence: head, spine(a), spine vertices strictly
// between a and b in walking order, spine(b), tail.
struct PathView {
  const Track& tr;
  const detail::Polyline* spine;
  std::size_t first = 0, count = 0;  // spine vertex indices strictly inside (a,b)
  bool forward = true;

  PathView(const Track& track, const VertexTracks& vt) : tr(track), spine(nullptr) {
    if (tr.spine < 0) return;
    spine = &vt.spines[tr.spine];
    forward = tr.b >= tr.a;
    first = tr.first, count = tr.count;
  }
  std::size_t size() const { return spine ? count + 4 : 2; }
  Vec2 operator[](std::ptrdiff_t k) const {
    const std::ptrdiff_t n = std::ptrdiff_t(size());
    k = std::clamp<std::ptrdiff_t>(k, 0, n - 1);
    if (k == 0) return tr.head;
    if (k == n - 1) return tr.tail;
    if (k == 1) return tr.sa;
    if (k == n - 2) return tr.sb;
    std::size_t j = std::size_t(k - 2);
    return spine->pts[forward ? first + j : first + count - 1 - j];
  }
};

}  // namespace

void VertexTracks::finalize() {
  for (Track& tr : tracks) {
    if (tr.spine < 0) continue;
    const detail::Polyline& sp = spines[tr.spine];
    tr.sa = sp.point_at(tr.a), tr.sb = sp.point_at(tr.b);
    tr.lh = distance(tr.head, tr.sa), tr.ls = std::abs(tr.b - tr.a), tr.lt = distance(tr.sb, tr.tail);
    double lo = std::min(tr.a, tr.b), hi = std::max(tr.a, tr.b);
    double eps = 1e-12 * (1.0 + sp.length());
    auto b = std::upper_bound(sp.cum.begin(), sp.cum.end(), lo + eps);
    auto e = std::lower_bound(sp.cum.begin(), sp.cum.end(), hi - eps);
    tr.first = std::uint32_t(b - sp.cum.begin());
    tr.count = e > b ? std::uint32_t(e - b) : 0;
  }
}

void VertexTracks::evaluate_all(double t, Interpolation interpolation, double* out) const {
  std::size_t hint = 0;
  int last_spine = -1;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& tr = tracks[k];
    if (tr.spine != last_spine) hint = 0, last_spine = tr.spine;
    Vec2 p = evaluate(tr, t, interpolation, hint);
    out[2 * k] = p.x, out[2 * k + 1] = p.y;
  }
}

Vec2 VertexTracks::evaluate(const Track& tr, double t, Interpolation interpolation,
                            std::size_t& hint) const {
  t = std::clamp(t, 0.0, 1.0);
  if (t <= 0.0) return tr.head;
  if (t >= 1.0) return tr.tail;
  if (tr.spine < 0 && interpolation == Interpolation::Linear) return lerp(tr.head, tr.tail, t);
  if (interpolation == Interpolation::Linear) {
    double s = t * (tr.lh + tr.ls + tr.lt);
    if (s < tr.lh) return lerp(tr.head, tr.sa, s / tr.lh);
    if (s >= tr.lh + tr.ls) return tr.lt > 0 ? lerp(tr.sb, tr.tail, (s - tr.lh - tr.ls) / tr.lt) : tr.tail;
    return spines[tr.spine].point_at(tr.b >= tr.a ? tr.a + (s - tr.lh) : tr.a - (s - tr.lh), hint);
  }

  PathView path(tr, *this);
  // Locate arc length t·L on the path: the head piece, the spine interval, or the tail piece.
  std::ptrdiff_t seg = 0;  // segment path[seg] → path[seg+1]
  double u = t;
  if (path.spine) {
    const detail::Polyline& sp = *path.spine;
    const double lh = tr.lh, ls = tr.ls, lt = tr.lt;
    double s = t * (lh + ls + lt);
    std::ptrdiff_t n = std::ptrdiff_t(path.size());
    if (s < lh) {
      seg = 0, u = s / lh;
    } else if (s >= lh + ls) {
      seg = n - 2, u = lt > 0 ? (s - lh - ls) / lt : 1.0;
    } else {
      double pos = path.forward ? tr.a + (s - lh) : tr.a - (s - lh);
      // Which interior segment: k counts the spine vertices passed so far.
      std::size_t i = sp.segment_near(pos, hint);  // pos lies in spine segment [i, i+1]
      std::ptrdiff_t k;
      if (path.forward) k = std::ptrdiff_t(i + 1) - std::ptrdiff_t(path.first);
      else k = std::ptrdiff_t(path.first + path.count) - std::ptrdiff_t(i + 1);
      k = std::clamp<std::ptrdiff_t>(k, 0, std::ptrdiff_t(path.count));
      seg = 1 + k;
      Vec2 p1 = path[seg], p2 = path[seg + 1];
      double len = distance(p1, p2);
      u = len > 0 ? std::clamp(distance(p1, sp.point_on_segment(i, pos)) / len, 0.0, 1.0) : 0.0;
    }
  }
  return catmull_rom(path[seg - 1], path[seg], path[seg + 1], path[seg + 2], u);
}

void VertexTracks::path_points(const Track& tr, std::vector<Vec2>& out) const {
  PathView path(tr, *this);
  const std::size_t n = path.size();
  const double eps = 1e-13 * (1.0 + norm(tr.head) + norm(tr.tail));
  std::size_t start = out.size();
  for (std::size_t k = 0; k < n; ++k) {
    Vec2 p = path[std::ptrdiff_t(k)];
    if (out.size() > start && distance(out.back(), p) <= eps) {
      if (k == n - 1) out.back() = p;  // keep the exact tail
      continue;
    }
    out.push_back(p);
  }
}

}  // namespace coremorph

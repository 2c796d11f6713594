// Vertex paths for one part (report §4.2.1). Every method is built on one idea: a monotone
// correspondence between the outer chain O and the inner chain I of the part, where every
// vertex of O is some track's head and every vertex of I some track's tail.
#include "detail/part_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/polyline.hpp"

namespace coremorph::detail {
namespace {

// Sorted, de-duplicated parameters in (0, upper] (or (0, upper) when `closed_top` is false).
std::vector<double> unique_params(std::vector<double> v, bool closed_top) {
  const double eps = 1e-12;
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double s : v) {
    if (s <= eps) continue;
    if (s >= 1.0 - eps) {
      if (!closed_top) continue;
      s = 1.0;
    }
    if (out.empty() || s - out.back() > eps) out.push_back(s);
  }
  return out;
}

// One half of a part seen from intersection vertex x: O and I measured from x up to half of
// their lengths. `from_end` measures from y instead.
struct Half {
  const Polyline& chain;
  bool from_end;
  double half() const { return 0.5 * chain.length(); }
  Vec2 at(double s) const {  // s in [0,1]: normalized arc length from this half's end vertex
    double d = s * half();
    return chain.point_at(from_end ? chain.length() - d : d);
  }
  // Normalized parameters of the chain's interior vertices that fall in this half.
  void params(std::vector<double>& out) const {
    const double L = chain.length(), h = half();
    if (h <= 0) return;
    // A vertex within rounding of the midpoint belongs to the x half, whose parameters keep
    // s = 1; the y half drops s ≈ 1 (it would duplicate the midpoint track). Splitting at h
    // exactly lost a vertex that rounding put a hair past h (a symmetric crescent).
    const double split = h * (1 + 1e-12);
    for (std::size_t i = 1; i + 1 < chain.pts.size(); ++i) {
      double c = chain.cum[i];
      if (!from_end && c <= split) out.push_back(c / h);
      if (from_end && c > split) out.push_back((L - c) / h);
    }
  }
  // The half as a polyline starting at its end vertex: x (or y) → the chain's midpoint.
  std::vector<Vec2> points_from_end() const {
    const double h = half();
    std::vector<Vec2> pts;
    if (!from_end) {
      for (std::size_t i = 0; i < chain.pts.size() && chain.cum[i] < h; ++i) pts.push_back(chain.pts[i]);
    } else {
      const double L = chain.length();
      for (std::size_t i = chain.pts.size(); i-- > 0 && L - chain.cum[i] < h;) pts.push_back(chain.pts[i]);
    }
    pts.push_back(chain.point_at(h));
    return pts;
  }
};

// Perimeter growing: a vertex of O slides back along O to its nearer intersection vertex and
// on along I. The folded half-perimeter (I's half reversed, then O's half) is the spine.
void perimeter_half(const Half& o, const Half& i, const std::vector<double>& S, bool reverse_order,
                    std::vector<Track>& tracks, VertexTracks& out) {
  std::vector<Vec2> in_half = i.points_from_end();
  std::vector<Vec2> pts(in_half.rbegin(), in_half.rend());  // I midpoint … x
  std::vector<Vec2> out_half = o.points_from_end();       // x … O midpoint
  pts.insert(pts.end(), out_half.begin() + 1, out_half.end());
  int id = int(out.spines.size());
  out.spines.emplace_back(std::move(pts));
  const double hi = i.half(), ho = o.half();
  std::vector<Track> half;
  for (double s : S) half.push_back(Track::make(o.at(s), i.at(s), id, hi + s * ho, hi - s * hi));
  if (reverse_order) std::reverse(half.begin(), half.end());
  tracks.insert(tracks.end(), half.begin(), half.end());
}

std::vector<Track> perimeter(const Polyline& O, const Polyline& I, VertexTracks& out) {
  Half ox{O, false}, oy{O, true}, ix{I, false}, iy{I, true};
  std::vector<double> px, py;
  ox.params(px), ix.params(px);
  oy.params(py), iy.params(py);
  std::vector<Track> tracks;
  perimeter_half(ox, ix, unique_params(px, true), false, tracks, out);
  perimeter_half(oy, iy, unique_params(py, false), true, tracks, out);
  return tracks;
}

// Midpoint growing: paths run through the midpoints of the pairs of vertices with equal
// topological distance on the same chain, down to the midpoint of x and y and back up on I.
// Both halves share one parameter set, so the pairs exist; the midpoint spine is shared.
std::vector<Track> midpoint(const Polyline& O, const Polyline& I, VertexTracks& out) {
  Half ox{O, false}, oy{O, true}, ix{I, false}, iy{I, true};
  std::vector<double> all;
  ox.params(all), oy.params(all), ix.params(all), iy.params(all);
  std::vector<double> S = unique_params(all, true);
  const std::size_t K = S.size();

  std::vector<Vec2> pts(2 * K + 1);  // M_O(s_K) … M_O(s_1), m0, M_I(s_1) … M_I(s_K)
  pts[K] = lerp(O.pts.front(), O.pts.back(), 0.5);
  for (std::size_t k = 0; k < K; ++k) {
    pts[K - 1 - k] = lerp(ox.at(S[k]), oy.at(S[k]), 0.5);
    pts[K + 1 + k] = lerp(ix.at(S[k]), iy.at(S[k]), 0.5);
  }
  int id = int(out.spines.size());
  out.spines.emplace_back(std::move(pts));
  const auto& cum = out.spines.back().cum;

  std::vector<Track> tracks, back;
  for (std::size_t k = 0; k < K; ++k) {
    double a = cum[K - k], b = cum[K + k];  // M_O(s_{k-1}) → M_I(s_{k-1}); s_0 is m0
    tracks.push_back(Track::make(ox.at(S[k]), ix.at(S[k]), id, a, b));
    if (S[k] < 1.0) back.push_back(Track::make(oy.at(S[k]), iy.at(S[k]), id, a, b));
  }
  tracks.insert(tracks.end(), back.rbegin(), back.rend());
  return tracks;
}

// Projection growing: both chains are mapped equidistantly onto the segment x–y; each vertex
// of O goes to the most recent vertex of I in that order (or the first one, before any).
// Vertices of I that no vertex of O reaches get a track from the same place on O.
std::vector<Track> projection(const Polyline& O, const Polyline& I) {
  const std::size_t no = O.pts.size() - 2, ni = I.pts.size() - 2;
  auto o_at = [&](double p) {  // equidistant parameter along O's vertex sequence
    double f = p * double(no + 1);
    std::size_t j = std::min<std::size_t>(std::size_t(f), no);
    return lerp(O.pts[j], O.pts[j + 1], f - double(j));
  };
  struct Event { double p; bool inner; std::size_t idx; };
  std::vector<Event> ev;
  for (std::size_t j = 1; j <= no; ++j) ev.push_back({double(j) / double(no + 1), false, j});
  for (std::size_t j = 1; j <= ni; ++j) ev.push_back({double(j) / double(ni + 1), true, j});
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    return a.p < b.p || (a.p == b.p && a.inner && !b.inner);
  });

  std::vector<Track> tracks;
  if (ni == 0) {
    // I is a single edge: the report's order has no inner vertex to pick, so each vertex
    // of O goes to the nearer intersection vertex (by the same equidistant parameter).
    for (const Event& e : ev)
      tracks.push_back(Track::straight(O.pts[e.idx], e.p <= 0.5 ? I.pts.front() : I.pts.back()));
    return tracks;
  }
  std::size_t recent = 0;  // last inner vertex passed; 0: none yet
  std::size_t first_inner = 1;
  std::vector<bool> reached(ni + 1, false);
  // Pass 1: targets. Pass 2 (below): emit in order, inserting tracks for unreached vertices.
  std::vector<std::size_t> target(ev.size(), 0);
  for (std::size_t k = 0; k < ev.size(); ++k) {
    if (ev[k].inner) { recent = ev[k].idx; continue; }
    target[k] = recent ? recent : first_inner;
    reached[target[k]] = true;
  }
  for (std::size_t k = 0; k < ev.size(); ++k) {
    const Event& e = ev[k];
    if (e.inner) {
      if (!reached[e.idx]) tracks.push_back(Track::straight(o_at(e.p), I.pts[e.idx]));
    } else {
      tracks.push_back(Track::straight(O.pts[e.idx], I.pts[target[k]]));
    }
  }
  return tracks;
}

}  // namespace

std::vector<Track> absorb_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I,
                               GrowthMethod method, VertexTracks& out) {
  Polyline po(O), pi(I);
  switch (method) {
    case GrowthMethod::Perimeter: return perimeter(po, pi, out);
    case GrowthMethod::Midpoint: return midpoint(po, pi, out);
    case GrowthMethod::Projection: return projection(po, pi);
    case GrowthMethod::Harmonic: break;  // built by harmonic_part
  }
  return {};
}

std::vector<Track> absorb_loop(const std::vector<Vec2>& outer, const std::vector<Vec2>& inner) {
  // Anchor: the inner vertex closest to the outer loop, and its closest outer point.
  auto closest_on = [](const std::vector<Vec2>& loop, Vec2 p, std::size_t& edge, double& u) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < loop.size(); ++e) {
      Vec2 a = loop[e], d = loop[(e + 1) % loop.size()] - a;
      double len2 = dot(d, d);
      double w = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
      double dist = distance(p, lerp(a, a + d, w));
      if (dist < best) best = dist, edge = e, u = w;
    }
    return best;
  };
  // The closest pair is searched on a bounded sample of inner vertices: O(sample · n).
  const std::size_t step = std::max<std::size_t>(1, inner.size() / 64);
  std::size_t anchor = 0, edge = 0;
  double u = 0, best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < inner.size(); i += step) {
    std::size_t e = 0;
    double w = 0;
    double d = closest_on(outer, inner[i], e, w);
    if (d < best) best = d, anchor = i, edge = e, u = w;
  }
  // Both loops as open polylines that start and end at their anchors.
  std::vector<Vec2> in_pts, out_pts;
  for (std::size_t k = 0; k <= inner.size(); ++k) in_pts.push_back(inner[(anchor + k) % inner.size()]);
  Vec2 start = lerp(outer[edge], outer[(edge + 1) % outer.size()], u);
  out_pts.push_back(start);
  for (std::size_t k = 1; k <= outer.size(); ++k) out_pts.push_back(outer[(edge + k) % outer.size()]);
  out_pts.push_back(start);
  Polyline pin(in_pts), pout(out_pts);

  std::vector<double> params;
  for (std::size_t k = 0; k + 1 < pin.pts.size(); ++k) params.push_back(pin.cum[k] / pin.length());
  for (std::size_t k = 1; k + 1 < pout.pts.size(); ++k) params.push_back(pout.cum[k] / pout.length());
  std::sort(params.begin(), params.end());
  std::vector<Track> tracks;
  double last = -1;
  for (double s : params) {
    if (s - last <= 1e-12 || s >= 1.0 - 1e-12) continue;
    last = s;
    tracks.push_back(Track::straight(pout.point_at(s * pout.length()), pin.point_at(s * pin.length())));
  }
  return tracks;
}

}  // namespace coremorph::detail

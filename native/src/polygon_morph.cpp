// The 2D growth morph: validation, the core, the walk along the core's boundary that finds
// the parts and their chains, and the merge into one superpolygon (report Fig. 4.5, 4.9).
//
// Merge. The superpolygon walks the boundary of the core C counter-clockwise. Each run of
// core edges that lies on ∂B only is the inner chain C_in of a part of A; each run on ∂A only
// is C_in of a part of B; runs on both stay fixed. Each part's tracks replace its C_in run.
// At t = 0 the walk is ∂A (parts of A at their outer chains, parts of B collapsed onto their
// inner chains, which lie on ∂A); at t = 1 it is ∂B. This is the Weiler–Atherton traversal of
// Fig. 4.9 written around the core, and it needs no search for the next part.
//
// Several core components. With a disconnected core no single cyclic order serves ∂A and ∂B
// at once (a part then has 4+ intersection vertices). The largest component is the core; the
// smaller ones are absorbed together with the parts of A and regrown with the parts of B. Each
// part is then a disk bounded by one outer and one inner chain (report §4.1 assumes exactly
// this: "without loss of generality, the core C consists of a single object").
#include "coremorph/polygon_morph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/harmonic_part.hpp"
#include "detail/part_not_meshed.hpp"
#include "detail/part_tracks.hpp"
#include "detail/polygon_core.hpp"
#include "detail/segment_grid.hpp"
#include "detail/parallel.hpp"
#include "detail/polygon_area.hpp"
#include "detail/sample_frames.hpp"
#include "detail/vertex_track.hpp"

namespace coremorph {
namespace {

using detail::SegmentGrid;

// Finite values, ≥ 3 distinct vertices, simple, non-zero area; returned counter-clockwise
// without consecutive repeats. These checks are the preconditions of CGAL's Booleans.
std::vector<Vec2> validated(const std::vector<Vec2>& in, const std::string& which) {
  for (std::size_t i = 0; i < in.size(); ++i)
    if (!std::isfinite(in[i].x) || !std::isfinite(in[i].y)) {
      std::ostringstream msg;
      msg << which << " polygon has a non-finite coordinate at vertex " << i;
      throw InputError(msg.str());
    }
  if (!in.empty()) {
    double max_abs = 0, lo_x = in[0].x, hi_x = in[0].x, lo_y = in[0].y, hi_y = in[0].y;
    for (const Vec2& v : in) {
      max_abs = std::max({max_abs, std::abs(v.x), std::abs(v.y)});
      lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x), lo_y = std::min(lo_y, v.y), hi_y = std::max(hi_y, v.y);
    }
    detail::check_coordinate_range(max_abs, std::max(hi_x - lo_x, hi_y - lo_y), which + " polygon");
  }
  std::vector<Vec2> p;
  for (const Vec2& v : in)
    if (p.empty() || v.x != p.back().x || v.y != p.back().y) p.push_back(v);
  while (p.size() > 1 && p.back().x == p.front().x && p.back().y == p.front().y) p.pop_back();
  std::vector<Vec2> sorted = p;
  std::sort(sorted.begin(), sorted.end(), lexicographically_less);
  auto same = [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; };
  std::size_t distinct = std::size_t(std::unique(sorted.begin(), sorted.end(), same) - sorted.begin());
  if (distinct < 3) {
    std::ostringstream msg;
    msg << which << " polygon has fewer than 3 distinct vertices (" << distinct << ")";
    throw InputError(msg.str());
  }
  bool collinear = true;
  for (const Vec2& v : p) collinear = collinear && cross(p[1] - p[0], v - p[0]) == 0.0;
  if (collinear) throw InputError(which + " polygon has zero area: all its vertices are collinear");
  detail::check_simple(p, which);
  double area = detail::signed_area(p);
  if (area < 0) std::reverse(p.begin(), p.end());
  return p;
}

std::vector<Vec2> resampled(const std::vector<Vec2>& p, double h) {
  if (h <= 0) return p;
  // The count is checked in floating point first: a spacing far below the outline's size would
  // otherwise overflow the integer piece count or exhaust memory.
  constexpr double kMaxVertices = 1e7;
  double total = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) total += std::max(1.0, std::ceil(distance(p[i], p[(i + 1) % n]) / h - 1e-9));
  if (!(total <= kMaxVertices))
    throw InputError("spacing " + std::to_string(h) + " would resample the outline into more than 10,000,000 vertices; "
                     "choose a larger spacing");
  std::vector<Vec2> out;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    Vec2 a = p[i], b = p[(i + 1) % n];
    int pieces = std::max(1, int(std::ceil(distance(a, b) / h - 1e-9)));
    for (int k = 0; k < pieces; ++k) out.push_back(lerp(a, b, double(k) / pieces));
  }
  return out;
}

// One part for harmonic growing, and where its tracks go in the superpolygon.
struct HarmonicJob {
  std::vector<Vec2> O, I;
  bool absorbed;
  std::size_t insert_at;
};

// Harmonic tracks for every job, parts side by side (meshing dominates and parts are
// independent), largest first. Each job fills its own spines, appended below with an offset.
void run_harmonic_jobs(const std::vector<HarmonicJob>& jobs, HarmonicTiming timing, VertexTracks& vt,
                       PolygonMorphInfo& info) {
  struct Result {
    VertexTracks local;
    std::vector<Track> tracks;
    int fallback = -1;  // a HarmonicFallback, when the part fell back
  };
  std::vector<Result> results(jobs.size());
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {  // largest first
    return jobs[a].O.size() + jobs[a].I.size() > jobs[b].O.size() + jobs[b].I.size();
  });
  detail::parallel_for(order.size(), 1, [&](std::size_t k) {
      const HarmonicJob& job = jobs[order[k]];
      Result& r = results[order[k]];
      try {
        r.tracks = detail::harmonic_part(job.O, job.I, r.local, timing);
      } catch (const detail::PartNotMeshed& e) {
        // A part CGAL cannot mesh in double precision, or a stuck streamline: Projection
        // growing instead. Any other exception is a defect and surfaces.
        if (std::getenv("COREMORPH_DEBUG")) std::fprintf(stderr, "coremorph: harmonic part falls back: %s\n", e.what());
        r.local = VertexTracks();
        r.tracks = detail::absorb_part(job.O, job.I, GrowthMethod::Projection, r.local);
        r.fallback = int(e.reason);
      }
  });
  for (std::size_t j = jobs.size(); j-- > 0;) {  // back to front: earlier positions stay valid
    Result& r = results[j];
    if (r.fallback >= 0) ++info.harmonic_fallbacks, ++info.harmonic_fallback_reasons[std::size_t(r.fallback)];
    const int offset = int(vt.spines.size());
    for (auto& sp : r.local.spines) vt.spines.push_back(std::move(sp));
    for (Track& t : r.tracks) {
      if (t.spine >= 0) t.spine += offset;
      if (!jobs[j].absorbed) t = t.reversed();
    }
    vt.tracks.insert(vt.tracks.begin() + std::ptrdiff_t(jobs[j].insert_at), r.tracks.begin(), r.tracks.end());
  }
}

// Validated, then resampled. CGAL's intersection (detail::intersect) requires simple polygons:
// on a crossing its sweep dereferences a null node. Resampled points are rounded, so on a
// sliver they can cross the neighbouring edge; the resampled outline is checked again (found
// by fuzzing: native/fuzz/regressions/polygon_morph/resampled_sliver_crosses_itself).
std::vector<Vec2> prepared(const std::vector<Vec2>& in, double spacing, const std::string& which) {
  std::vector<Vec2> p = resampled(validated(in, which), spacing);
  if (spacing > 0) detail::check_simple(p, which + " (resampled)");
  return p;
}

// The chain of polygon `poly` from position `from` forward to position `to` (positions from
// detail::polygon_position), with the exact end points x and y. from == to: the whole loop.
// The vertices strictly between are counted in integers: a span computed as
// fmod(to - from + n, n) loses low bits to the + n, and then took in the vertex at `to` itself,
// so that y stood twice at the chain's end (a zero-area part, on which CGAL's mesher crashed).
std::vector<Vec2> chain(const std::vector<Vec2>& poly, double from, double to, Vec2 x, Vec2 y) {
  const std::int64_t n = std::int64_t(poly.size());
  const double end = to > from ? to : to + double(n);  // unwrapped: from < end ≤ from + n
  const std::int64_t first = std::int64_t(std::floor(from)) + 1, last = std::int64_t(std::ceil(end)) - 1;
  std::vector<Vec2> out{x};
  for (std::int64_t v = first; v <= last; ++v) out.push_back(poly[std::size_t(v % n)]);
  out.push_back(y);
  return out;
}

enum class EdgeSide { Shared, OnBOnly, OnAOnly };

struct Inputs {
  const std::vector<Vec2>& A;
  const std::vector<Vec2>& B;
  SegmentGrid ga, gb;
  double tol;
};

}  // namespace

const char* harmonic_fallback_name(HarmonicFallback reason) {
  static const char* const names[kHarmonicFallbackReasons] = {
      "degenerate", "sliver", "tiny_feature", "chains_cross", "refinement_cap", "boundary_lost", "solver", "streamline"};
  return names[int(reason)];
}

PolygonMorph::PolygonMorph(std::shared_ptr<const VertexTracks> tracks, PolygonMorphInfo info)
    : tracks_(std::move(tracks)), info_(info) {}

std::size_t PolygonMorph::vertex_count() const { return tracks_->tracks.size(); }

void PolygonMorph::evaluate(double t, Interpolation interpolation, double* out) const {
  tracks_->evaluate_all(t, interpolation, out);
}

void PolygonMorph::sample(const double* times, std::size_t count, Interpolation interpolation,
                          double* out) const {
  detail::sample_frames(times, count, 2 * vertex_count(), out,
                        [&](double t, double* frame) { evaluate(t, interpolation, frame); });
}

void PolygonMorph::paths(std::vector<std::int64_t>& offsets, std::vector<double>& points) const {
  offsets.assign(1, 0);
  points.clear();
  std::vector<Vec2> buf;
  for (const Track& t : tracks_->tracks) {
    buf.clear();
    tracks_->path_points(t, buf);
    for (Vec2 p : buf) points.push_back(p.x), points.push_back(p.y);
    offsets.push_back(offsets.back() + std::int64_t(buf.size()));
  }
}

namespace {

// The diagonal of the box round A and B.
double bounding_diagonal(const std::vector<Vec2>& A, const std::vector<Vec2>& B) {
  Vec2 lo = A[0], hi = A[0];
  for (const auto* p : {&A, &B})
    for (Vec2 v : *p) lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)}, hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  return distance(lo, hi);
}

// Every core edge classified by the input boundaries it lies on (its midpoint decides). An
// edge is shared only if its ends lie on both boundaries too: traced outlines touch at a
// vertex of one that sits on the middle of an edge of the other, and that edge's far end,
// fixed as shared, would stand off the other outline at the end of the morph.
std::vector<EdgeSide> core_edge_sides(const std::vector<Vec2>& C, const Inputs& in) {
  const std::size_t m = C.size();
  std::vector<EdgeSide> side(m);
  auto on_both = [&](Vec2 p) { return in.ga.nearest_within(p, in.tol).edge >= 0 && in.gb.nearest_within(p, in.tol).edge >= 0; };
  for (std::size_t i = 0; i < m; ++i) {
    Vec2 mid = lerp(C[i], C[(i + 1) % m], 0.5);
    bool on_a = in.ga.nearest_within(mid, in.tol).edge >= 0;
    bool on_b = in.gb.nearest_within(mid, in.tol).edge >= 0;
    if (on_a && on_b && !(on_both(C[i]) && on_both(C[(i + 1) % m]))) on_a ? on_b = false : on_a = false;
    side[i] = on_a && on_b ? EdgeSide::Shared : on_a ? EdgeSide::OnAOnly : EdgeSide::OnBOnly;
  }
  return side;
}

// The morph when one shape holds the other (the core's edges all on one side).
PolygonMorph contained_morph(const std::vector<Vec2>& A, const std::vector<Vec2>& B, const std::vector<Vec2>& C, EdgeSide side,
                             PolygonMorphInfo info) {
  if (side == EdgeSide::Shared)
    throw InputError("source and target are the same shape (to 1e-10 of their size): nothing to morph");
  auto vt = std::make_shared<VertexTracks>();
  info.contained = true;
  if (side == EdgeSide::OnBOnly) {  // B inside A: A shrinks onto B
    info.absorbed_parts = 1;
    vt->tracks = detail::absorb_loop(A, C);
  } else {  // A inside B: B grows out of A
    info.grown_parts = 1;
    for (const Track& t : detail::absorb_loop(B, C)) vt->tracks.push_back(t.reversed());
  }
  vt->finalize();
  return PolygonMorph(vt, info);
}

}  // namespace

PolygonMorph morph_polygons(const std::vector<Vec2>& source, const std::vector<Vec2>& target,
                            const PolygonMorphOptions& options) {
  if (!(options.spacing >= 0) || !std::isfinite(options.spacing))
    throw InputError("spacing must be a finite number ≥ 0");
  if (options.harmonic_timing == HarmonicTiming::Speed) throw InputError("speed timing is for 3D growth; 2D takes area or level");
  const std::vector<Vec2> A = prepared(source, options.spacing, "source");
  const std::vector<Vec2> B = prepared(target, options.spacing, "target");

  auto cores = detail::intersect(A, B);
  if (cores.empty()) throw InputError("source and target do not overlap");
  PolygonMorphInfo info;
  info.core_components = int(cores.size());
  const std::vector<Vec2>& C = *std::max_element(cores.begin(), cores.end(), [](auto& a, auto& b) {
    return detail::signed_area(a) < detail::signed_area(b);
  });

  Inputs in{A, B, SegmentGrid(A), SegmentGrid(B), 1e-10 * bounding_diagonal(A, B)};
  const std::size_t m = C.size();
  const std::vector<EdgeSide> side = core_edge_sides(C, in);
  std::size_t start = m;
  for (std::size_t i = 0; i < m; ++i)
    if (side[i] != side[(i + m - 1) % m]) { start = i; break; }
  // No intersection vertices: one shape holds the other, or they are the same shape.
  if (start == m) return contained_morph(A, B, C, side[0], info);

  auto vt = std::make_shared<VertexTracks>();

  // Walk the runs of equal side, starting at a change of side.
  std::vector<HarmonicJob> jobs;
  for (std::size_t done = 0; done < m;) {
    std::size_t i = (start + done) % m, len = 1;
    while (len < m - done && side[(i + len) % m] == side[i]) ++len;
    const Vec2 x = C[i], y = C[(i + len) % m];
    vt->tracks.push_back(Track::fixed(x));
    if (side[i] == EdgeSide::Shared) {
      for (std::size_t k = 1; k < len; ++k) vt->tracks.push_back(Track::fixed(C[(i + k) % m]));
    } else {
      const bool absorbed = side[i] == EdgeSide::OnBOnly;
      const auto& outer_poly = absorbed ? in.A : in.B;
      const auto& grid = absorbed ? in.ga : in.gb;
      double px = detail::polygon_position(grid, outer_poly, x, in.tol);
      double py = detail::polygon_position(grid, outer_poly, y, in.tol);
      std::vector<Vec2> O = chain(outer_poly, px, py, x, y);
      std::vector<Vec2> I(len + 1);
      for (std::size_t k = 0; k <= len; ++k) I[k] = C[(i + k) % m];
      if (options.method == GrowthMethod::Harmonic) {
        // Deferred: the parts are meshed and solved side by side below.
        jobs.push_back({std::move(O), std::move(I), absorbed, vt->tracks.size()});
        ++(absorbed ? info.absorbed_parts : info.grown_parts);
        done += len;
        continue;
      }
      std::vector<Track> part = detail::absorb_part(O, I, options.method, *vt);
      for (const Track& t : part) vt->tracks.push_back(absorbed ? t : t.reversed());
      ++(absorbed ? info.absorbed_parts : info.grown_parts);
    }
    done += len;
  }
  run_harmonic_jobs(jobs, options.harmonic_timing, *vt, info);
  vt->finalize();
  return PolygonMorph(vt, info);
}

}  // namespace coremorph

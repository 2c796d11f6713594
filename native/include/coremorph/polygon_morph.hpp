#pragma once
// 2D core-based growth morph between two simple polygons (report §4.1–4.2, Fig. 4.5, 4.9).
//
// The morph is a superpolygon of K vertices. Every vertex has a vertex path; sampling the
// paths at t gives one frame. Frame(0) traces the source A, frame(1) the target B. The parts
// of A outside the core C = A∩B are absorbed into C while the parts of B outside A grow out
// of it, all at once.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "coremorph/growth_options.hpp"
#include "coremorph/vec2.hpp"

namespace coremorph {

struct PolygonMorphOptions {
  /// Harmonic: the front is a level curve of a harmonic field, so it never folds, never
  /// uncovers the core and never leaves A∪B.
  GrowthMethod method = GrowthMethod::Harmonic;
  /// Equidistant resampling: every edge is split into equal pieces no longer than this.
  /// Corners are kept, so the ends of the morph stay exact. 0 disables it.
  double spacing = 0.0;
  HarmonicTiming harmonic_timing = HarmonicTiming::Area;
};

/// Why harmonic growing left a part to Projection growing. Near-identical outlines make many
/// parts thinner than double precision can mesh; each is counted by its reason.
enum class HarmonicFallback {
  Degenerate,     ///< zero area: fewer than 3 distinct boundary points, or all collinear
  Sliver,         ///< so thin for its length that refinement would need more points than allowed
  TinyFeature,    ///< an edge, or a vertex near an edge, below 1e-10 of the part's size
  ChainsCross,    ///< its chains cross or touch beyond their ends (rounded intersection vertices)
  RefinementCap,  ///< Delaunay refinement did not finish within its point budget
  BoundaryLost,   ///< a refinement point on the boundary matched no chain edge
  Solver,         ///< the Laplace system could not be solved
  Streamline,     ///< a level curve (a front) was lost in the part's mesh
};
constexpr int kHarmonicFallbackReasons = 8;
/// "degenerate", "sliver", "tiny_feature", "chains_cross", "refinement_cap", "boundary_lost",
/// "solver", "streamline".
const char* harmonic_fallback_name(HarmonicFallback reason);

/// What the decomposition found, for reports and tests.
struct PolygonMorphInfo {
  int core_components = 0;  ///< components of A∩B; the largest one is the morph's core
  int absorbed_parts = 0;   ///< parts of A outside the core
  int grown_parts = 0;      ///< parts of B outside the core
  bool contained = false;   ///< one shape contains the other: no intersection vertices
  int harmonic_fallbacks = 0;  ///< harmonic parts grown by Projection instead (the sum of the reasons)
  std::array<int, kHarmonicFallbackReasons> harmonic_fallback_reasons{};  ///< by HarmonicFallback
};

class VertexTracks;  // detail: the compact vertex paths

/// The result of morph_polygons: K vertex paths in superpolygon order (counter-clockwise).
class PolygonMorph {
 public:
  PolygonMorph(std::shared_ptr<const VertexTracks> tracks, PolygonMorphInfo info);

  std::size_t vertex_count() const;
  const PolygonMorphInfo& info() const { return info_; }

  /// Frame at time t in [0,1] (clamped): out is K×2, row-major.
  /// Every vertex moves at constant speed along its path.
  void evaluate(double t, Interpolation interpolation, double* out) const;
  /// Frames at `count` times: out is count×K×2, row-major.
  void sample(const double* times, std::size_t count, Interpolation interpolation, double* out) const;

  /// Vertex paths in CSR form: offsets (K+1), points (P×2, row-major).
  /// Perimeter paths follow the part's perimeter, so P can grow quadratically with part size.
  void paths(std::vector<std::int64_t>& offsets, std::vector<double>& points) const;

 private:
  std::shared_ptr<const VertexTracks> tracks_;
  PolygonMorphInfo info_;
};

/// Builds the growth morph from source polygon A to target polygon B.
/// A, B: #A×2 and #B×2 vertex positions of simple polygons, either orientation.
/// Throws InputError for bad input (non-finite, < 3 distinct vertices, self-intersecting,
/// zero area, no overlap, A equal to B).
PolygonMorph morph_polygons(const std::vector<Vec2>& A, const std::vector<Vec2>& B,
                            const PolygonMorphOptions& options = {});

}  // namespace coremorph

#pragma once
// What the frames of a region growth are evaluated from (the design is in region_morph.hpp), and
// how they are built from the parts' fields.
#include <array>
#include <cstdint>
#include <vector>

#include "coremorph/region_morph.hpp"
#include "detail/region_mesh.hpp"
#include "detail/region_parts.hpp"
#include "detail/sublevel_area.hpp"

namespace coremorph {

// Output vertices: the mesh's own that some triangle uses (those only at the far end of their
// parts' fields are never a quad's fixed corner), then one per part triangle (its corner P2), then
// one per edge of a part (the point at the part's level on that edge). Edge points and corners
// come part by part, each with the levels of its ends in its own part's field (a vertex where two
// parts meet has a value in each).
class RegionTracks {
 public:
  struct EdgePoint {
    detail::Level la, lb;  // u(a) ≤ u(b) in the part's order
    Vec2 pa, pb;           // the ends a, b
  };
  struct Corner {  // P2 of a part triangle: on edge 01 (an edge point) up to u1, then on 12
    detail::Level l1, l2;
    Vec2 p1, p2;
    std::int32_t edge01;
  };
  using Clock = detail::PartClock<detail::SublevelArea>;

  std::vector<Vec2> fixed;            // every mesh vertex
  std::vector<std::int32_t> emitted;  // the mesh vertices output, in output order
  std::vector<double> emitted_xy;     // and their positions, V'×2
  std::vector<EdgePoint> edges;
  std::vector<Corner> corners;
  std::vector<std::int32_t> edge_start, corner_start;  // per part, and one past the last
  std::vector<Clock> clocks;
  std::vector<std::int32_t> triangles, part_of;
  std::vector<RegionPiece> pieces;

  std::size_t vertex_count() const { return emitted.size() + edges.size() + corners.size(); }
  /// Vertex positions at t: out is V×2.
  void evaluate(double t, double* out) const;
};

namespace detail {

/// One part's field: logit(u) at its vertices (local order), its seed (local index, or -1) and
/// how many saddles it has.
struct PartField {
  std::vector<double> u;
  int seed = -1;
  int saddles = 0;
  int joins = 0;  // topology changes where fronts reach free core contacts
};

/// What the frames take from one part, made from its field alone (so that parts are made in
/// parallel): its area table; its edge points and corners; and per part triangle its quad v0, P1,
/// P2, P3: the mesh vertex v0, its corner P2, and its edge points P1 (on 01) and P3 (on 02),
/// numbered in the part.
struct PartFrames {
  SublevelArea table;
  std::vector<RegionTracks::EdgePoint> edges;
  std::vector<RegionTracks::Corner> corners;
  struct Quad {
    std::int32_t v0, e01, e02;
    bool flipped;  // its corners sorted by the part's order are clockwise
  };
  std::vector<Quad> quads;
};

/// Part p's frames, from its field.
PartFrames part_frames(const RegionMesh& mesh, const RegionParts& parts, const PartField& field, std::size_t p);

/// The tracks of a growth from its parts' fields and frames (consumed), and the part counts of
/// its info (absorbed, grown and seeded parts, topology events).
RegionTracks build_tracks(const RegionMesh& mesh, const RegionParts& parts, const std::vector<PartField>& fields,
                          std::vector<PartFrames>&& frames, HarmonicTiming timing, RegionMorphInfo& info);

}  // namespace detail
}  // namespace coremorph

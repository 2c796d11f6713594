// Harmonic growth in 3D (the design is in detail/solid_growth.hpp).
#include "detail/solid_growth.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "detail/mesh_box.hpp"
#include "detail/parallel.hpp"
#include "detail/piece_tracks.hpp"
#include "detail/solid_field.hpp"
#include "detail/solid_parts.hpp"
#include "detail/solid_tracks.hpp"
#include "detail/stage_timer.hpp"
#include "detail/tet_faces.hpp"

namespace coremorph::detail {
namespace {

// The spacing of the parts' interior points by default, as a share of the pair's diagonal: the
// fronts inside are that smooth (where the surfaces are finer, their own size rules).
constexpr double kDefaultCells = 1.0 / 40;

// Knots of a part's volume table: enough for timing within a fraction of a percent.
constexpr std::size_t kVolumeKnots = 256;

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

std::vector<SolidClock> part_clocks(const SolidMesh& m, const SolidParts& parts, HarmonicTiming timing) {
  std::vector<SolidClock> clocks(m.part_tets.size());
  // Part by part on the pool's threads (each table's sweep shares them too): every clock is
  // made from its own part alone, so the result does not depend on the thread count.
  parallel_for(clocks.size(), 1, [&](std::size_t p) {
    clocks[p].absorbed = parts.parts[p].absorbed, clocks[p].timing = timing;
    if (timing == HarmonicTiming::Level) return;
    std::vector<std::array<double, 4>> corners;  // per tetrahedron: its corners' levels, sorted
    std::vector<double> volumes;
    for (int t : m.part_tets[p]) {
      std::array<double, 4> c{};
      for (int k = 0; k < 4; ++k) c[std::size_t(k)] = m.logit[std::size_t(m.tets[std::size_t(t)][std::size_t(k)])];
      std::sort(c.begin(), c.end());
      corners.push_back(c);
      volumes.push_back(tet_volume(m.points, m.tets[std::size_t(t)]));
    }
    clocks[p].volume = SublevelVolume(corners, volumes, kVolumeKnots);
    if (timing == HarmonicTiming::Speed) {
      // The front's travel is its level surface's move through the tetrahedra. Not the skin's:
      // a skin face's level line runs at 1/|∇u| within the face, which exceeds the surface's
      // move wherever a cap reaches the skin at a grazing angle (a shell filling under a skin
      // at nearly one distance), and counting it held the clock there while the frame hardly
      // moved.
      std::vector<std::array<int, 4>> tets;
      std::vector<double> speeds;
      std::vector<std::size_t> of;  // per moving tetrahedron: its index in the part
      for (std::size_t k = 0; k < m.part_tets[p].size(); ++k) {
        const auto& t = m.tets[std::size_t(m.part_tets[p][k])];
        const double g = norm(field_gradient(m, t));
        if (g > 0) tets.push_back(t), speeds.push_back(1 / g), of.push_back(k);
      }
      speeds = calmed_speeds(tets, speeds);
      std::vector<FrontTravel::Span> spans;
      for (std::size_t i = 0; i < tets.size(); ++i) spans.push_back({corners[of[i]][0], corners[of[i]][3], speeds[i]});
      clocks[p].travel = FrontTravel(spans);
    }
  });
  return clocks;
}

std::shared_ptr<PieceTracks> still(const TriangleMesh& mesh, double t0, double t1) {
  auto s = std::make_shared<PieceTracks>();
  s->pos = mesh.vertices;
  s->mode.assign(mesh.vertices.size(), PieceTracks::kFixed);
  s->parent.assign(mesh.vertices.size(), -1);
  s->grows.assign(mesh.vertices.size(), 0);
  s->t0 = t0, s->t1 = t1;
  s->finalize();
  return s;
}

}  // namespace

std::vector<MeshPiece> harmonic_growth(const CorefinedPair& cp, HarmonicTiming timing, double cell_size,
                                       MeshMorphInfo& info, const std::function<void(double)>& progress) {
  StageTimer timer;
  auto done = [&](double f) {
    if (progress) progress(f);
  };
  SolidParts parts = solid_parts(cp);
  timer.report("  parts %.3f s: %zu parts, %zu points\n", timer.lap(), parts.parts.size(), parts.points.size());
  done(0.3);
  const double spacing = cell_size > 0 ? cell_size : kDefaultCells * bounding_box({&cp.A, &cp.B}).diagonal();
  const SolidMesh mesh = mesh_parts(parts, spacing);
  timer.report("  skin distances, tetrahedra and fields %.3f s: %zu points, %zu tetrahedra\n", timer.lap(), mesh.points.size(),
               mesh.tets.size());
  done(0.7);
  info.tetrahedra = int(mesh.tets.size());
  info.absorbed_parts = info.grown_parts = info.seeded_parts = 0;
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    (parts.parts[p].absorbed ? info.absorbed_parts : info.grown_parts) += 1;
    info.seeded_parts += mesh.seeded[p];
  }
  info.contained = info.absorbed_parts == 0 || info.grown_parts == 0;
  info.fanned_parts = mesh.fanned;
  info.chain_vertices = int(std::count(cp.chain_a.begin(), cp.chain_a.end(), 1));

  GrowthSurface surface = growth_surface(mesh, parts, part_clocks(mesh, parts, timing));
  timer.report("  volume tables and growth surface %.3f s: %zu vertices, %zu faces\n", timer.lap(), surface.rest.size(),
               surface.faces.size());
  done(0.9);
  // The corefined faces' input faces, for materials and UVs.
  for (std::size_t f = 0; f < surface.source_face.size(); ++f) {
    int& s = surface.source_face[f];
    if (s >= 0) s = (surface.source_input[f] == 0 ? cp.origin_a : cp.origin_b)[std::size_t(s)];
  }
  std::vector<MeshPiece> pieces;
  pieces.emplace_back(cp.A.faces, 0.0, kEndSpan, still(cp.A, 0.0, kEndSpan), cp.origin_a);
  pieces.emplace_back(cp.B.faces, 1.0 - kEndSpan, 1.0, still(cp.B, 1.0 - kEndSpan, 1.0), cp.origin_b);
  pieces.emplace_back(std::move(surface.faces), kEndSpan, 1.0 - kEndSpan, std::move(surface.motion),
                      std::move(surface.source_face), std::move(surface.source_input), std::move(surface.rest));
  return pieces;
}

}  // namespace coremorph::detail

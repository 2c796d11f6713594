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

// The front speed on a skin face: 1 over the gradient of u within the face's plane.
double skin_speed(const SolidMesh& m, const Tri& f) {
  const Vec3 &a = m.points[std::size_t(f[0])], &b = m.points[std::size_t(f[1])], &c = m.points[std::size_t(f[2])];
  const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double u0 = from_logit(m.logit[std::size_t(f[0])]), d1 = from_logit(m.logit[std::size_t(f[1])]) - u0,
               d2 = from_logit(m.logit[std::size_t(f[2])]) - u0;
  const double g11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2], g12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2],
               g22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0)) return 0;
  // |∇_S u|² = dᵀ G⁻¹ d for the face's metric G and the rises d along its two edges.
  const double grad2 = (g22 * d1 * d1 - 2 * g12 * d1 * d2 + g11 * d2 * d2) / det;
  return grad2 > 0 ? 1 / std::sqrt(grad2) : 0;
}

std::vector<SolidClock> part_clocks(const SolidMesh& m, const SolidParts& parts, HarmonicTiming timing) {
  std::vector<SolidClock> clocks(m.part_tets.size());
  std::vector<std::vector<FrontTravel::Span>> spans(clocks.size());
  auto range = [&](auto corners) {
    double lo = INFINITY, hi = -INFINITY;
    for (int v : corners) lo = std::min(lo, m.logit[std::size_t(v)]), hi = std::max(hi, m.logit[std::size_t(v)]);
    return std::pair{lo, hi};
  };
  if (timing == HarmonicTiming::Speed) {
    std::vector<Tri> faces;
    std::vector<double> speeds;
    for (const auto& s : m.skin) {
      faces.push_back(outward_face(m.tets[std::size_t(s.tet)], s.corner));
      speeds.push_back(skin_speed(m, faces.back()));
    }
    speeds = calmed_speeds(faces, speeds);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const auto [lo, hi] = range(faces[i]);
      spans[std::size_t(m.part_of[std::size_t(m.skin[i].tet)])].push_back({lo, hi, speeds[i]});
    }
  }
  // Part by part on the pool's threads (each table's sweep shares them too): every clock is
  // made from its own part alone, so the result does not depend on the thread count.
  parallel_for(clocks.size(), 1, [&](std::size_t p) {
    clocks[p].absorbed = parts.parts[p].absorbed, clocks[p].timing = timing;
    if (timing != HarmonicTiming::Level) {
      std::vector<std::array<double, 4>> corners;
      std::vector<double> volumes;
      for (int t : m.part_tets[p]) {
        std::array<double, 4> c{};
        for (int k = 0; k < 4; ++k) c[std::size_t(k)] = m.logit[std::size_t(m.tets[std::size_t(t)][std::size_t(k)])];
        std::sort(c.begin(), c.end());
        corners.push_back(c);
        volumes.push_back(tet_volume(m.points, m.tets[std::size_t(t)]));
      }
      clocks[p].volume = SublevelVolume(corners, volumes, kVolumeKnots);
    }
    if (timing == HarmonicTiming::Speed) {
      std::vector<std::array<int, 4>> tets;
      std::vector<double> speeds;
      for (int t : m.part_tets[p]) {
        const double g = norm(field_gradient(m, m.tets[std::size_t(t)]));
        if (g > 0) tets.push_back(m.tets[std::size_t(t)]), speeds.push_back(1 / g);
      }
      speeds = calmed_speeds(tets, speeds);
      for (std::size_t i = 0; i < tets.size(); ++i) {
        const auto [lo, hi] = range(tets[i]);
        spans[p].push_back({lo, hi, speeds[i]});
      }
      clocks[p].travel = FrontTravel(spans[p]);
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

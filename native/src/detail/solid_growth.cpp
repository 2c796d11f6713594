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
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// |∇u| within triangle (a, b, c) of the linear u with rises d1, d2 along its edges e1, e2 from
// a: |d1·e2 − d2·e1| / |e1 × e2| (stable on needles, where the Gram determinant loses its
// digits); 0 for a flat triangle.
double face_gradient_norm(const Vec3& e1, const Vec3& e2, const Vec3& normal, double d1, double d2) {
  const double twice_area = norm(normal);
  const Vec3 r{d1 * e2[0] - d2 * e1[0], d1 * e2[1] - d2 * e1[1], d1 * e2[2] - d2 * e1[2]};
  return twice_area > 0 ? norm(r) / twice_area : 0.0;
}

// A part's skin faces where u rises inward from them, each with its level line's speed. A
// revealed skin point's nearest point on the frame before lies in the cap beneath it, which the
// tetrahedra time, only where u falls inward; where it does not (a front running along a thin
// part, whose two sides carry about one value), it lies back along the skin, and the frame
// moves as fast as the skin's line. Which way u falls is read from the corners' recovered
// gradients: the tetrahedron under a face may have all four corners on a curved skin. Unlike
// the tetrahedra's, their speeds are not held to their neighbours' median: held, the fronts
// they time jumped again (docs/growth3d.md, Timing).
void add_skin_fronts(const SolidMesh& m, const std::vector<int>& skin, const std::vector<Vec3>& gradient,
                     std::vector<FrontTravel::Span>& spans) {
  for (int s : skin) {
    const auto& f = m.skin[std::size_t(s)];
    const Tri tri = outward_face(m.tets[std::size_t(f.tet)], f.corner);
    const Vec3& a = m.points[std::size_t(tri[0])];
    const Vec3 e1 = minus(m.points[std::size_t(tri[1])], a), e2 = minus(m.points[std::size_t(tri[2])], a);
    const Vec3 outward{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double rise_inward = 0;
    for (int v : tri) rise_inward -= dot(gradient[std::size_t(v)], outward);
    if (!(rise_inward > 0)) continue;  // falls inward, or no gradient to tell (points of several parts)
    std::array<double, 3> l{}, u{};
    for (std::size_t k = 0; k < 3; ++k) l[k] = m.logit[std::size_t(tri[k])], u[k] = from_logit(l[k]);
    const double g = face_gradient_norm(e1, e2, outward, u[1] - u[0], u[2] - u[0]);
    const auto [lo, hi] = std::minmax({l[0], l[1], l[2]});
    if (g > 0 && hi > lo) spans.push_back({lo, hi, 1 / g});
  }
}

std::vector<SolidClock> part_clocks(const SolidMesh& m, const SolidParts& parts, HarmonicTiming timing,
                                    const std::vector<Vec3>& gradient) {
  std::vector<SolidClock> clocks(m.part_tets.size());
  std::vector<std::vector<int>> skin_of(clocks.size());  // per part: its skin faces
  for (std::size_t s = 0; s < m.skin.size(); ++s) skin_of[std::size_t(m.part_of[std::size_t(m.skin[s].tet)])].push_back(int(s));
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
      // The front's travel is its level surface's move through the tetrahedra, and along the
      // skin where no cap lies beneath it (add_skin_fronts). Not along all of the skin: a skin
      // face's level line runs at 1/|∇u| within the face, which exceeds the surface's move
      // wherever a cap reaches the skin at a grazing angle (a shell filling under a skin at
      // nearly one distance), and counting it held the clock there while the frame hardly moved.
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
      add_skin_fronts(m, skin_of[p], gradient, spans);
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

  // Even Area follows the linear field's exact volume table, which the cubic crossings would leave.
  std::vector<Vec3> gradient = timing == HarmonicTiming::Area ? std::vector<Vec3>{} : recovered_gradients(mesh);
  std::vector<SolidClock> clocks = part_clocks(mesh, parts, timing, gradient);
  GrowthSurface surface = growth_surface(mesh, parts, std::move(clocks), std::move(gradient));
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

// Composites of closed genus-0 meshes (whole heads) through the sphere domain (report app. D):
// every mesh is mapped conformally onto the sphere, the spheres are aligned by the landmarks,
// and the supermesh's vertices and texels find their points on each mesh there.
#include "detail/closed_composite.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "coremorph/errors.hpp"
#include "coremorph/sphere_domain.hpp"
#include "detail/face_inputs.hpp"
#include "detail/mesh_cgal.hpp"
#include "detail/parallel.hpp"
#include "detail/principal_axes.hpp"
#include "detail/scan_holes.hpp"
#include "detail/supermesh_remesh.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

Vec3 unit(Vec3 p) {
  const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  return {p[0] / n, p[1] / n, p[2] / n};
}

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

// One closed mesh on the sphere: its map, its landmarks there, and a locator on the mapped mesh.
struct OnSphere {
  SphereMap map;
  std::vector<MeshPoint> landmark_points;  // on the mesh
  std::vector<Vec3> landmarks;             // on the sphere
  std::unique_ptr<SurfaceLocator> locator;  // of the mapped mesh
};

OnSphere map_to_sphere(const FaceScan& f, const std::string& which) {
  OnSphere s;
  const TriangleMesh mesh{f.vertices, f.faces};
  s.map = sphere_map(mesh, which);
  double extent = 0;
  for (const Vec3& a : f.landmarks)
    for (const Vec3& b : f.landmarks) extent = std::max(extent, distance(a, b));
  const SurfaceLocator on_mesh(mesh);
  for (std::size_t k = 0; k < f.landmarks.size(); ++k) {
    const MeshPoint h = on_mesh.closest(f.landmarks[k]);
    if (const double d = distance(lift(h, f.vertices, f.faces), f.landmarks[k]); d > 0.05 * extent)
      throw InputError(which + ": landmark " + std::to_string(k) + " lies " + std::to_string(d) +
                       " from the surface (more than 5% of the landmarks' extent)");
    s.landmark_points.push_back(h);
    s.landmarks.push_back(unit(lift(h, s.map.points, f.faces)));
  }
  s.locator = std::make_unique<SurfaceLocator>(TriangleMesh{s.map.points, f.faces});
  return s;
}

constexpr std::array<double, 12> kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  // [I | 0]

Vec3 transformed(const std::array<double, 12>& m, const Vec3& p) {
  return {m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3], m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7],
          m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11]};
}

// The UV chart of each triangle: triangles joined across every edge whose two corners have
// the same UVs in both.
std::vector<int> uv_charts(const FaceScan& f) {
  struct Side { int a, b; std::size_t tri; int k; };
  std::vector<Side> sides;
  sides.reserve(3 * f.faces.size());
  for (std::size_t t = 0; t < f.faces.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = f.faces[t][k], b = f.faces[t][(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), t, k});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  UnionFind charts(f.faces.size());
  auto uv_of = [&](std::size_t t, int v) {
    for (int k = 0; k < 3; ++k)
      if (f.faces[t][k] == v) return f.corner_uvs[t][std::size_t(k)];
    return Vec2{};
  };
  for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
    const Side &x = sides[i], &y = sides[i + 1];
    if (x.a != y.a || x.b != y.b) continue;
    const Vec2 xa = uv_of(x.tri, x.a), xb = uv_of(x.tri, x.b), ya = uv_of(y.tri, y.a), yb = uv_of(y.tri, y.b);
    if (distance(xa, ya) < 1e-9 && distance(xb, yb) < 1e-9) charts.join(int(x.tri), int(y.tri));
  }
  std::vector<int> out(f.faces.size());
  for (std::size_t t = 0; t < f.faces.size(); ++t) out[t] = charts.find(int(t));
  return out;
}

}  // namespace

bool is_closed(const FaceScan& face) { return boundary_loops(face).empty(); }

namespace {

// Every face closed, with at least 3 landmarks to align its sphere by; the supermesh closed.
void check_closed_inputs(const std::vector<FaceScan>& faces, const FaceScan* supermesh) {
  for (std::size_t i = 0; i < faces.size(); ++i) {
    check_scan(faces[i], "face " + std::to_string(i));
    if (!is_closed(faces[i]))
      throw InputError("face " + std::to_string(i) + " is open while the reference is closed: give all faces open, or all closed");
    if (faces[i].landmarks.size() < 3) throw InputError("closed faces need at least 3 landmarks to align their spheres");
  }
  if (supermesh) {
    check_scan(*supermesh, "supermesh");
    if (!is_closed(*supermesh)) throw InputError("the supermesh is open while the faces are closed");
  }
}

// The meshes on their spheres: the faces', and the one whose layout the composite takes (the
// supermesh's, or the reference's), with each face's warp of that sphere onto its own.
struct Spheres {
  std::vector<OnSphere> faces;
  OnSphere supermesh;  // when it is its own
  std::vector<SphereWarp> warps;
  const OnSphere& layout(const FaceScan* s, int reference) const { return s ? supermesh : faces[std::size_t(reference)]; }
};

// Every supermesh vertex found on every face through the spheres (hits[i][v]), the faces in
// supermesh topology and aligned to the reference, and their weighted average.
std::vector<std::vector<MeshPoint>> remesh_through_spheres(const std::vector<FaceScan>& faces, const FaceScan& S,
                                                           const Spheres& spheres, const OnSphere& s_sphere,
                                                           const std::vector<double>& w, int reference, CompositeResult& out) {
  const std::size_t n = faces.size(), nv = S.vertices.size();
  const FaceScan& ref = faces[std::size_t(reference)];
  out.remeshed.assign(n, {});
  out.aligned_landmarks.assign(n, {});
  std::vector<std::vector<MeshPoint>> hits(n);
  parallel_for(n, 1, [&](std::size_t i) {
    const FaceScan& f = faces[i];
    const std::array<double, 12> sim = i == std::size_t(reference) ? kIdentity : similarity(f.landmarks, ref.landmarks);
    hits[i].resize(nv);
    out.remeshed[i].resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      hits[i][v] = spheres.faces[i].locator->closest(spheres.warps[i](s_sphere.map.points[v]));
      out.remeshed[i][v] = transformed(sim, lift(hits[i][v], f.vertices, f.faces));
    }
    for (const Vec3& p : f.landmarks) out.aligned_landmarks[i].push_back(transformed(sim, p));
  });
  out.vertices.assign(nv, Vec3{0, 0, 0});
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c) out.vertices[v][c] += w[i] * out.remeshed[i][v][c];
  for (const MeshPoint& h : s_sphere.landmark_points) out.landmarks.push_back(lift(h, out.vertices, S.faces));
  out.placed.assign(n, 1.0);
  out.in_holes.assign(n, 0.0);
  out.coverage.assign(nv, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    out.sphere_flipped.push_back(spheres.faces[i].map.flipped);
    out.sphere_distortion.push_back(spheres.faces[i].map.worst_area_distortion);
  }
  return hits;
}

// Face i's texture in the supermesh's UV layout: each texel's point on the face. Inside one of
// the face's UV charts the face's UVs at the supermesh's corners interpolate linearly; a
// supermesh triangle whose corners land in different charts (across a seam) finds each of its
// texels on the face's sphere.
Image face_texture(const FaceScan& f, std::size_t i, const std::vector<MeshPoint>& hits, const FaceScan& S,
                   const OnSphere& s_sphere, const OnSphere& sphere, const SphereWarp& warp, int W, int H, int C) {
  if (f.image.width <= 0 || f.image.height <= 0) throw InputError("face " + std::to_string(i) + " has no image");
  if (f.corner_uvs.size() != f.faces.size()) throw InputError("face " + std::to_string(i) + " has no UVs");
  const Image img = to_channels(f.image, C);
  const std::vector<int> chart = uv_charts(f);
  std::vector<Vec2> face_uv(S.vertices.size());  // the face's UV at each supermesh vertex
  for (std::size_t v = 0; v < face_uv.size(); ++v) face_uv[v] = corner_uv(hits[v], f.corner_uvs);
  Image tex{W, H, C, std::vector<std::uint8_t>(std::size_t(W) * H * C, 0)};
  auto put = [&](int x, int y, Vec2 uv) {
    const Vec2 px = uv_to_pixel(uv, img.width, img.height);
    for (int c = 0; c < C; ++c) tex.pixels[(std::size_t(y) * W + x) * C + c] = std::uint8_t(std::lround(bilinear(img, px, c)));
  };
  for (std::size_t t = 0; t < S.faces.size(); ++t) {
    const Tri& tri = S.faces[t];
    const Vec2 a = face_uv[std::size_t(tri[0])], b = face_uv[std::size_t(tri[1])], c = face_uv[std::size_t(tri[2])];
    const int c0 = chart[std::size_t(hits[std::size_t(tri[0])].tri)];
    const bool seam = chart[std::size_t(hits[std::size_t(tri[1])].tri)] != c0 || chart[std::size_t(hits[std::size_t(tri[2])].tri)] != c0;
    auto texel = [&](int x, int y, double l0, double l1, double l2) {
      if (!seam) return put(x, y, l0 * a + l1 * b + l2 * c);
      const Vec3 &p0 = s_sphere.map.points[std::size_t(tri[0])], &p1 = s_sphere.map.points[std::size_t(tri[1])],
                 &p2 = s_sphere.map.points[std::size_t(tri[2])];
      const Vec3 q = unit({l0 * p0[0] + l1 * p1[0] + l2 * p2[0], l0 * p0[1] + l1 * p1[1] + l2 * p2[1], l0 * p0[2] + l1 * p1[2] + l2 * p2[2]});
      put(x, y, corner_uv(sphere.locator->closest(warp(q)), f.corner_uvs));
    };
    // UVs past [0, 1] repeat, as renderers sample them (a head's seam triangles often do).
    const CornerUVs& suv = S.corner_uvs[t];
    const int u0 = int(std::floor(std::min({suv[0].x, suv[1].x, suv[2].x}))), u1 = int(std::floor(std::max({suv[0].x, suv[1].x, suv[2].x})));
    const int v0 = int(std::floor(std::min({suv[0].y, suv[1].y, suv[2].y}))), v1 = int(std::floor(std::max({suv[0].y, suv[1].y, suv[2].y})));
    for (int ou = std::max(u0, -2); ou <= std::min(u1, 2); ++ou)
      for (int ov = std::max(v0, -2); ov <= std::min(v1, 2); ++ov) {
        const Vec2 shift{double(ou), double(ov)};
        for_each_texel(CornerUVs{suv[0] - shift, suv[1] - shift, suv[2] - shift}, W, H, texel);
      }
  }
  return tex;
}

}  // namespace

CompositeResult composite_closed(const std::vector<FaceScan>& faces, const FaceScan* supermesh, const CompositeOptions& opt) {
  const std::vector<double> w = checked_inputs(faces, opt);
  const int n = int(faces.size());
  check_closed_inputs(faces, supermesh);
  auto report = [&](double f) { if (opt.progress) opt.progress(std::clamp(f, 0.0, 1.0)); };
  // Every mesh on its sphere, side by side (the supermesh last when it is its own).
  Spheres spheres;
  {
    std::vector<OnSphere> all(std::size_t(n) + (supermesh ? 1 : 0));
    parallel_for(all.size(), 1, [&](std::size_t i) {
      all[i] = i < std::size_t(n) ? map_to_sphere(faces[i], "face " + std::to_string(i)) : map_to_sphere(*supermesh, "supermesh");
    });
    if (supermesh) spheres.supermesh = std::move(all.back()), all.pop_back();
    spheres.faces = std::move(all);
  }
  report(0.3);
  const FaceScan& ref = faces[std::size_t(opt.reference)];
  const FaceScan& S = supermesh ? *supermesh : ref;
  const OnSphere& s_sphere = spheres.layout(supermesh, opt.reference);
  if (S.landmarks.size() != ref.landmarks.size()) throw InputError("the supermesh has a different number of landmarks");

  CompositeResult out;
  out.faces = S.faces;
  out.corner_uvs = S.corner_uvs;
  const std::array<double, 12> to_ref = supermesh ? similarity(S.landmarks, ref.landmarks) : kIdentity;
  for (const Vec3& p : S.vertices) out.supermesh_vertices.push_back(transformed(to_ref, p));
  for (int i = 0; i < n; ++i) {
    try {
      spheres.warps.emplace_back(s_sphere.landmarks, spheres.faces[std::size_t(i)].landmarks);
    } catch (const InputError& e) {
      throw InputError("face " + std::to_string(i) + ": " + e.what());
    }
  }
  const std::vector<std::vector<MeshPoint>> hits = remesh_through_spheres(faces, S, spheres, s_sphere, w, opt.reference, out);
  report(0.6);
  if (!opt.texture) return out;

  if (S.corner_uvs.size() != S.faces.size()) throw InputError((supermesh ? "the supermesh" : "the reference") + std::string(" has no UVs"));
  const int W = opt.texture_width > 0 ? opt.texture_width : ref.image.width;
  const int H = opt.texture_height > 0 ? opt.texture_height : ref.image.height;
  const int C = std::min(ref.image.channels, 3);
  if (W <= 0 || H <= 0 || C <= 0) throw InputError("face " + std::to_string(opt.reference) + " has no image");
  out.warped_textures.assign(std::size_t(n), Image{});
  parallel_for(std::size_t(n), 1, [&](std::size_t i) {
    out.warped_textures[i] = face_texture(faces[i], i, hits[i], S, s_sphere, spheres.faces[i], spheres.warps[i], W, H, C);
  });
  std::vector<float> acc(std::size_t(W) * H * C, 0.0f);
  for (int i = 0; i < n; ++i)
    for (std::size_t k = 0; k < acc.size(); ++k) acc[k] += float(w[std::size_t(i)]) * float(out.warped_textures[std::size_t(i)].pixels[k]);
  out.texture = Image{W, H, C, std::vector<std::uint8_t>(acc.size())};
  for (std::size_t k = 0; k < acc.size(); ++k) out.texture.pixels[k] = std::uint8_t(std::clamp(std::lrint(acc[k]), 0L, 255L));
  report(1.0);
  return out;
}

}  // namespace coremorph::detail

namespace coremorph {

SimilarRemesh remesh_similar(const TriangleMesh& A, const TriangleMesh& B, const std::vector<Vec3>& landmarks_a,
                             const std::vector<Vec3>& landmarks_b, const std::string& name_a, const std::string& name_b) {
  using namespace detail;
  if (landmarks_a.size() != landmarks_b.size())
    throw InputError("landmarks: " + std::to_string(landmarks_a.size()) + " on " + name_a + " but " +
                     std::to_string(landmarks_b.size()) + " on " + name_b);
  const bool by_landmarks = !landmarks_a.empty();
  if (by_landmarks && landmarks_a.size() < 3) throw InputError("at least 3 landmarks are needed to align the meshes");
  const FaceScan a{A.vertices, A.faces, {}, Image{}, landmarks_a}, b{B.vertices, B.faces, {}, Image{}, landmarks_b};
  check_scan(a, name_a);
  check_scan(b, name_b);
  std::vector<OnSphere> spheres(2);
  parallel_for(2, 1, [&](std::size_t i) { spheres[i] = map_to_sphere(i == 0 ? a : b, i == 0 ? name_a : name_b); });
  SimilarRemesh out;
  out.by_landmarks = by_landmarks;
  out.flipped = spheres[0].map.flipped + spheres[1].map.flipped;
  out.distortion = std::max(spheres[0].map.worst_area_distortion, spheres[1].map.worst_area_distortion);
  std::unique_ptr<SphereWarp> warp;
  if (by_landmarks) {
    warp = std::make_unique<SphereWarp>(spheres[0].landmarks, spheres[1].landmarks);
  } else {
    // A placed onto B by their principal axes, scaled by their spread; of the four proper sign
    // choices, the one whose vertices lie nearest B's surface.
    const PrincipalAxes pa = principal_axes(A.vertices), pb = principal_axes(B.vertices);
    // The axes' variances are scatter sums: per vertex, as the meshes' vertex counts differ.
    const double spread_a = pa.variances.sum() / double(A.vertices.size()), spread_b = pb.variances.sum() / double(B.vertices.size());
    const double scale = std::sqrt(spread_b / std::max(spread_a, 1e-300));
    const SurfaceLocator on_b(B);
    // Points of A spread over it (farthest-point sampling on its sphere) stand in for
    // landmarks: each pairs with its nearest point of B, and the warp takes them exactly.
    std::vector<std::size_t> samples{0};
    std::vector<double> gap(A.vertices.size(), 1e300);
    while (samples.size() < std::min<std::size_t>(24, A.vertices.size())) {
      const Vec3& last = spheres[0].map.points[samples.back()];
      std::size_t far = 0;
      for (std::size_t v = 0; v < A.vertices.size(); ++v) {
        gap[v] = std::min(gap[v], distance(spheres[0].map.points[v], last));
        if (gap[v] > gap[far]) far = v;
      }
      samples.push_back(far);
    }
    double best = 1e300;
    std::vector<Vec3> best_from, best_to;
    for (int signs = 0; signs < 4; ++signs) {
      Eigen::Vector3d flip(signs & 1 ? -1 : 1, signs & 2 ? -1 : 1, 1);
      Eigen::Matrix3d R = pb.axes * flip.asDiagonal() * pa.axes.transpose();
      if (R.determinant() < 0) {
        flip(2) = -1;
        R = pb.axes * flip.asDiagonal() * pa.axes.transpose();
      }
      double total = 0;
      std::vector<Vec3> from, to;
      for (std::size_t v : samples) {
        const Eigen::Vector3d p = pb.centroid + scale * R * (Eigen::Vector3d(A.vertices[v][0], A.vertices[v][1], A.vertices[v][2]) - pa.centroid);
        const MeshPoint h = on_b.closest({p.x(), p.y(), p.z()});
        const Vec3 q = lift(h, B.vertices, B.faces);
        total += std::hypot(q[0] - p.x(), q[1] - p.y(), q[2] - p.z());
        from.push_back(spheres[0].map.points[v]);
        to.push_back(unit(lift(h, spheres[1].map.points, B.faces)));
      }
      if (total < best) best = total, best_from = std::move(from), best_to = std::move(to);
    }
    warp = std::make_unique<SphereWarp>(best_from, best_to);
  }
  out.vertices.resize(A.vertices.size());
  parallel_for(A.vertices.size(), 1024, [&](std::size_t v) {
    out.vertices[v] = lift(spheres[1].locator->closest((*warp)(spheres[0].map.points[v])), B.vertices, B.faces);
  });
  return out;
}

}  // namespace coremorph

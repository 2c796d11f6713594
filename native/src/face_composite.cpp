// Face composites (report §7.2): align (Umeyama), project on the landmarks' plane, warp onto
// the reference segments (Beier–Neely forward map), remesh the supermesh onto every warped
// scan (grid point location, barycentric lift), average; textures by Beier–Neely reverse
// mapping and cv::remap, averaged in the supermesh's UV space.
#include "coremorph/face_composite.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "coremorph/errors.hpp"
#include "detail/closed_composite.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/face_inputs.hpp"
#include "detail/parallel.hpp"
#include "detail/principal_axes.hpp"
#include "detail/scan_holes.hpp"
#include "detail/stage_timer.hpp"
#include "detail/supermesh_remesh.hpp"
#include "detail/union_find.hpp"
#include "detail/vertex_neighbours.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

namespace coremorph {
using detail::check_layout;
using detail::check_scan;
using detail::corner_uv;
using detail::checked_inputs;
using detail::for_each_texel;
using detail::resized;
using detail::to_channels;
using detail::uv_to_pixel;

namespace {

using detail::Hit;
using detail::lift;
using detail::locate_all;
using Eigen::Vector3d;

Vector3d ev(const Vec3& p) { return {p[0], p[1], p[2]}; }
Vec3 av(const Vector3d& p) { return {p.x(), p.y(), p.z()}; }

struct Frame {  // the common image plane: origin, in-plane axes, normal toward the viewer
  Vector3d o, u, v, n;
  Vec2 to2d(const Vec3& p) const {
    Vector3d d = ev(p) - o;
    return {d.dot(u), d.dot(v)};
  }
  double depth(const Vec3& p) const { return (ev(p) - o).dot(n); }
};

Frame view_frame(const FaceScan& ref, const std::vector<std::pair<int, int>>& segments,
                 const std::optional<Vec3>& view) {
  Frame f;
  const detail::PrincipalAxes pca = detail::principal_axes(ref.landmarks);
  f.o = pca.centroid;
  // Toward the viewer: the side the surface faces (area-weighted mean face normal).
  Vector3d facing = Vector3d::Zero();
  for (const Tri& t : ref.faces)
    facing += (ev(ref.vertices[t[1]]) - ev(ref.vertices[t[0]])).cross(ev(ref.vertices[t[2]]) - ev(ref.vertices[t[0]]));
  if (view) {
    f.n = ev(*view).normalized();
  } else {
    if (pca.variances(1) <= 1e-9 * pca.variances(2))
      throw InputError("reference landmarks are collinear: give a view direction");
    f.n = pca.axes.col(0);
    if (f.n.dot(facing) < 0) f.n = -f.n;
  }
  const auto& s0 = segments.front();
  Vector3d along = ev(ref.landmarks[s0.second]) - ev(ref.landmarks[s0.first]);
  f.u = (along - along.dot(f.n) * f.n);
  if (f.u.norm() < 1e-12) f.u = pca.axes.col(2) - pca.axes.col(2).dot(f.n) * f.n;
  f.u.normalize();
  f.v = f.n.cross(f.u);
  return f;
}

struct Similarity {
  Eigen::Matrix3d sR = Eigen::Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
  Vec3 operator()(const Vec3& p) const { return av(sR * ev(p) + t); }
};

Similarity fit_similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t k = 0; k < from.size(); ++k) a.col(Eigen::Index(k)) = ev(from[k]), b.col(Eigen::Index(k)) = ev(to[k]);
  Eigen::Matrix4d m = Eigen::umeyama(a, b, true);
  Similarity s;
  s.sR = m.topLeftCorner<3, 3>();
  s.t = m.topRightCorner<3, 1>();
  return s;
}

// The closest point of triangle k of m to x (Ericson, Real-Time Collision Detection, 5.1.5).
Hit closest_on_triangle(const Vector3d& x, const FaceScan& m, std::size_t k, double& dist) {
  Vector3d a = ev(m.vertices[m.faces[k][0]]), b = ev(m.vertices[m.faces[k][1]]), c = ev(m.vertices[m.faces[k][2]]);
  Vector3d ab = b - a, ac = c - a, ap = x - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  std::array<double, 3> l;
  if (d1 <= 0 && d2 <= 0) l = {1, 0, 0};
  else {
    Vector3d bp = x - b;
    double d3 = ab.dot(bp), d4 = ac.dot(bp);
    Vector3d cp = x - c;
    double d5 = ab.dot(cp), d6 = ac.dot(cp);
    double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3) l = {0, 1, 0};
    else if (d6 >= 0 && d5 <= d6) l = {0, 0, 1};
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) { double t = d1 / (d1 - d3); l = {1 - t, t, 0}; }
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) { double t = d2 / (d2 - d6); l = {1 - t, 0, t}; }
    else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) { double t = (d4 - d3) / ((d4 - d3) + (d5 - d6)); l = {0, 1 - t, t}; }
    else { double den = 1 / (va + vb + vc); l = {1 - (vb + vc) * den, vb * den, vc * den}; }
  }
  Vector3d q = l[0] * a + l[1] * b + l[2] * c;
  dist = (q - x).norm();
  return {int(k), l};
}

// Closest points of the landmarks on the mesh: triangle and barycentric coordinates, and the
// distance. A scan of every triangle per landmark, but one whose bounding box lies farther
// than the best so far (first: the nearest vertex) is skipped without the exact test; the
// landmarks run side by side. (A tree would be built for a few dozen queries per mesh.)
std::vector<Hit> closest_on_mesh(const std::vector<Vec3>& points, const FaceScan& m, std::vector<double>& dists) {
  std::vector<Eigen::AlignedBox3d> boxes(m.faces.size());
  for (std::size_t k = 0; k < m.faces.size(); ++k)
    for (int c = 0; c < 3; ++c) boxes[k].extend(ev(m.vertices[m.faces[k][c]]));
  std::vector<Hit> hits(points.size());
  dists.assign(points.size(), 0.0);
  detail::parallel_for(points.size(), 1, [&](std::size_t i) {
    const Vector3d x = ev(points[i]);
    double bound = std::numeric_limits<double>::infinity();
    for (const Vec3& v : m.vertices) bound = std::min(bound, (ev(v) - x).squaredNorm());
    double dist = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < m.faces.size(); ++k) {
      if (boxes[k].squaredExteriorDistance(x) > bound) continue;
      double d = 0;
      const Hit h = closest_on_triangle(x, m, k, d);
      if (d < dist) dist = d, hits[i] = h, bound = std::min(bound, d * d);
    }
    dists[i] = dist;
  });
  return hits;
}




}  // namespace

std::array<double, 12> similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  if (from.size() != to.size())
    throw InputError("similarity needs as many points to map onto as to map (" + std::to_string(from.size()) + " vs " +
                     std::to_string(to.size()) + ")");
  if (from.size() < 3) throw InputError("similarity needs at least 3 points, got " + std::to_string(from.size()));
  for (const auto* pts : {&from, &to})
    for (const Vec3& p : *pts)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw InputError("similarity: a point is not finite");
  Similarity s = fit_similarity(from, to);
  std::array<double, 12> m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r * 4 + c] = s.sR(r, c);
    m[r * 4 + 3] = s.t(r);
  }
  return m;
}

namespace {
// Where each texel of the supermesh's texture samples the reference's (pixel coordinates; x <
// 0 off the reference): each supermesh vertex sits on the reference at a known triangle, so it
// has a reference UV, and every texel of a supermesh triangle mixes its corners' UVs. Built
// once per composite: every image in the reference's UV space is carried through it.
std::vector<std::array<float, 2>> supermesh_texel_sources(const FaceScan& ref, const FaceScan& S, const std::vector<Vec2>& super2d,
                                                         const std::vector<double>& super_depth, const Frame& frame, int W, int H) {
  std::vector<Vec2> ref2d;
  std::vector<double> ref_depth;
  for (const Vec3& p : ref.vertices) ref2d.push_back(frame.to2d(p)), ref_depth.push_back(frame.depth(p));
  std::vector<Hit> on_ref = locate_all(super2d, super_depth, ref2d, ref_depth, ref.faces);
  std::vector<Vec2> ref_uv(S.vertices.size(), Vec2{-1, -1});
  for (std::size_t v = 0; v < on_ref.size(); ++v)
    if (on_ref[v].tri >= 0) ref_uv[v] = corner_uv(on_ref[v], ref.corner_uvs);
  std::vector<std::array<float, 2>> src(std::size_t(W) * H, {-1.0f, -1.0f});
  for (std::size_t f = 0; f < S.faces.size(); ++f) {
    const Tri& t = S.faces[f];
    if (ref_uv[t[0]].x < 0 || ref_uv[t[1]].x < 0 || ref_uv[t[2]].x < 0) continue;  // off the reference
    for_each_texel(S.corner_uvs[f], W, H, [&](int x, int y, double l0, double l1, double l2) {
      Vec2 px = uv_to_pixel(l0 * ref_uv[t[0]] + l1 * ref_uv[t[1]] + l2 * ref_uv[t[2]], W, H);
      // Clamped here, so that a source is never negative and x < 0 keeps meaning "none".
      src[std::size_t(y) * W + x] = {float(std::clamp(px.x, 0.0, double(W - 1))), float(std::clamp(px.y, 0.0, double(H - 1)))};
    });
  }
  return src;
}

// An image sampled (bilinear) at each texel's source; texels without one are black.
Image carried(const Image& img, const std::vector<std::array<float, 2>>& src) {
  const int W = img.width, H = img.height, C = img.channels;
  Image out{W, H, C, std::vector<std::uint8_t>(std::size_t(W) * H * C, 0)};
  detail::parallel_for(std::size_t(H), 64, [&](std::size_t y) {
    for (int x = 0; x < W; ++x) {
      const auto [sx, sy] = src[y * W + x];
      if (sx < 0) continue;
      for (int c = 0; c < C; ++c) out.pixels[(y * W + x) * C + c] = std::uint8_t(std::lround(detail::bilinear(img, {sx, sy}, c)));
    }
  });
  return out;
}

}  // namespace

struct CompositeSpace::Impl {
  FaceScan ref;  // without its image: the space keeps only what every face is measured against
  bool has_supermesh = false;
  FaceScan S;    // the supermesh (the reference's layout when none is given)
  std::vector<std::pair<int, int>> segments;
  WarpParams warp;
  Frame frame;
  std::vector<Segment> ref_segs;
  std::vector<Vec3> super3d;
  std::vector<Vec2> super2d;
  std::vector<double> super_depth;
  std::vector<std::vector<int>> super_adj;
  int W = 0, H = 0, C = 0;
  std::vector<Segment> ref_px;  // the reference's landmarks in texture pixels
  std::vector<std::array<float, 2>> texel_sources;  // with a supermesh: see supermesh_texel_sources

  std::vector<Segment> segs_of(const std::vector<Vec3>& lm) const {
    std::vector<Segment> segs;
    for (auto [a, b] : segments) segs.push_back({frame.to2d(lm[a]), frame.to2d(lm[b])});
    return segs;
  }
  std::vector<Vec2> warped_2d(const std::vector<Vec3>& pts, const std::vector<Segment>& segs, bool identity) const {
    std::vector<Vec2> out2d;
    out2d.reserve(pts.size());
    for (const Vec3& p : pts) out2d.push_back(frame.to2d(p));
    return identity ? out2d : warp_points(out2d, segs, ref_segs, warp);
  }
  // Landmarks → UV → pixels of a width × height image.
  std::vector<Segment> pixel_segments(const FaceScan& f, int width, int height) const {
    std::vector<Vec2> px;
    double size = 0;
    for (const Vec3& a : f.landmarks)
      for (const Vec3& b : f.landmarks) size = std::max(size, (ev(a) - ev(b)).norm());
    std::vector<double> dists;
    const std::vector<Hit> hits = closest_on_mesh(f.landmarks, f, dists);
    for (std::size_t k = 0; k < f.landmarks.size(); ++k) {
      if (!(dists[k] <= 0.05 * size))
        throw InputError("landmark " + std::to_string(k) + " lies " + std::to_string(dists[k]) +
                         " from the surface (more than 5% of the landmarks' extent)");
      px.push_back(uv_to_pixel(corner_uv(hits[k], f.corner_uvs), width, height));
    }
    std::vector<Segment> segs;
    for (auto [a, b] : segments) segs.push_back({px[a], px[b]});
    return segs;
  }
};

CompositeSpace::CompositeSpace(const FaceScan& reference, const std::vector<std::pair<int, int>>& segments,
                               const FaceScan* supermesh, const CompositeOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  check_layout(segments, reference.landmarks.size(), opt);
  check_scan(reference, "face " + std::to_string(opt.reference));
  if (detail::is_closed(reference))
    throw InputError("face " + std::to_string(opt.reference) + " is closed: closed meshes average through the sphere domain, "
                     "which does not stream (call composite() without streaming)");
  if (supermesh) check_scan(*supermesh, "supermesh");
  m.ref = FaceScan{reference.vertices, reference.faces, reference.corner_uvs, Image{}, reference.landmarks};
  m.has_supermesh = supermesh != nullptr;
  if (supermesh) m.S = FaceScan{supermesh->vertices, supermesh->faces, supermesh->corner_uvs, Image{}, supermesh->landmarks};
  const FaceScan& S = supermesh ? m.S : m.ref;
  m.segments = segments;
  m.warp = opt.warp;
  // The supermesh aligned to the reference by its landmarks, projected and warped.
  Similarity s_super = supermesh ? fit_similarity(S.landmarks, m.ref.landmarks) : Similarity{};
  for (const Vec3& p : S.vertices) m.super3d.push_back(s_super(p));
  std::vector<Vec3> super_landmarks;
  for (const Vec3& p : S.landmarks) super_landmarks.push_back(s_super(p));
  m.frame = view_frame(m.ref, segments, opt.view_direction);
  m.ref_segs = m.segs_of(m.ref.landmarks);
  m.super2d = m.warped_2d(m.super3d, supermesh ? m.segs_of(super_landmarks) : m.ref_segs, supermesh == nullptr);
  m.super_adj = detail::vertex_neighbours(S.vertices.size(), S.faces);
  for (const Vec3& p : m.super3d) m.super_depth.push_back(m.frame.depth(p));
  if (opt.texture) {
    m.W = opt.texture_width > 0 ? opt.texture_width : reference.image.width;
    m.H = opt.texture_height > 0 ? opt.texture_height : reference.image.height;
    m.C = std::min(reference.image.channels, 3);
    if (m.W <= 0 || m.H <= 0 || m.C <= 0) throw InputError("face " + std::to_string(opt.reference) + " has no image");
    try {
      m.ref_px = m.pixel_segments(m.ref, m.W, m.H);
    } catch (const InputError& e) {
      throw InputError("face " + std::to_string(opt.reference) + ": " + e.what());
    }
    if (supermesh) m.texel_sources = supermesh_texel_sources(m.ref, m.S, m.super2d, m.super_depth, m.frame, m.W, m.H);
  }
}

CompositeSpace::~CompositeSpace() = default;
CompositeSpace::CompositeSpace(CompositeSpace&&) noexcept = default;

void CompositeSpace::check(const FaceScan& face) const {
  if (face.landmarks.size() != impl_->ref.landmarks.size())
    throw InputError("the scan has " + std::to_string(face.landmarks.size()) + " landmarks where the reference has " +
                     std::to_string(impl_->ref.landmarks.size()));
  check_scan(face, "the scan");
}

CompositeSpace::Remeshed CompositeSpace::remesh(const FaceScan& face, bool is_reference) const {
  const Impl& m = *impl_;
  Remeshed r;
  Similarity s = is_reference ? Similarity{} : fit_similarity(face.landmarks, m.ref.landmarks);
  std::vector<Vec3> aligned;
  aligned.reserve(face.vertices.size());
  for (const Vec3& p : face.vertices) aligned.push_back(s(p));
  for (const Vec3& p : face.landmarks) r.aligned_landmarks.push_back(s(p));
  std::vector<Vec2> scan2d = m.warped_2d(aligned, m.segs_of(r.aligned_landmarks), is_reference);
  std::vector<double> depth;
  depth.reserve(aligned.size());
  for (const Vec3& p : aligned) depth.push_back(m.frame.depth(p));
  std::vector<std::vector<Vec2>> holes;
  for (const detail::BoundaryLoop& loop : detail::hole_loops(face)) {
    holes.emplace_back();
    for (int v : loop.vertices) holes.back().push_back(scan2d[std::size_t(v)]);
  }
  r.vertices = detail::remesh(m.super2d, m.super_depth, m.super3d, m.super_adj, scan2d, depth, face, aligned, holes, r.placed,
                              r.in_holes, r.on_scan);
  return r;
}

Image CompositeSpace::warp_texture(const FaceScan& face, bool is_reference, std::vector<std::uint8_t>* coverage) const {
  const Impl& m = *impl_;
  if (m.W == 0) throw InputError("the composite was set up without textures");
  if (face.image.width <= 0 || face.image.height <= 0) throw InputError("it has no image");
  const std::vector<detail::BoundaryLoop> holes = coverage ? detail::hole_loops(face) : std::vector<detail::BoundaryLoop>{};
  if (coverage) coverage->clear();
  // Channels are converted only when they differ: a copy of a 2048² image costs page faults.
  const bool same = face.image.channels == m.C;
  const Image converted = same ? Image{} : to_channels(face.image, m.C);
  const Image& img = same ? face.image : converted;
  if (holes.empty())
    return is_reference ? resized(img, m.W, m.H)
                        : warp_image(img, m.pixel_segments(face, img.width, img.height), m.ref_px, m.W, m.H, m.warp);
  // The texels that show the face: all but its holes' UV polygons, widened by a texel (the
  // rim's texels mix in whatever the scanner left in the hole), warped by the same field.
  Image mask{img.width, img.height, 1, std::vector<std::uint8_t>(std::size_t(img.width) * img.height, 255)};
  cv::Mat mask_mat(img.height, img.width, CV_8UC1, mask.pixels.data());
  std::vector<std::vector<cv::Point>> polys;
  const int shift = 4;  // sub-texel vertices: 1/16 texel
  for (const detail::BoundaryLoop& loop : holes) {
    if (loop.uvs.size() < 3) continue;
    polys.emplace_back();
    for (Vec2 uv : loop.uvs) {
      Vec2 px = uv_to_pixel(uv, img.width, img.height);
      polys.back().emplace_back(int(std::lround(std::clamp(px.x, -1e6, 1e6) * (1 << shift))),
                                int(std::lround(std::clamp(px.y, -1e6, 1e6) * (1 << shift))));
    }
  }
  cv::fillPoly(mask_mat, polys, cv::Scalar(0), cv::LINE_8, shift);
  cv::polylines(mask_mat, polys, true, cv::Scalar(0), 3, cv::LINE_8, shift);
  std::vector<Image> warped = is_reference
                                  ? std::vector<Image>{resized(img, m.W, m.H), resized(mask, m.W, m.H)}
                                  : warp_images({&img, &mask}, m.pixel_segments(face, img.width, img.height), m.ref_px, m.W,
                                                m.H, m.warp);
  *coverage = std::move(warped[1].pixels);
  return std::move(warped[0]);
}

std::vector<Vec3> CompositeSpace::landmarks_on(const std::vector<Vec3>& vertices) const {
  const Impl& m = *impl_;
  const FaceScan& S = m.has_supermesh ? m.S : m.ref;
  if (vertices.size() != S.vertices.size()) throw InputError("landmarks_on needs one position per supermesh vertex");
  std::vector<Vec2> lm2d;
  std::vector<double> lm_depth;
  for (const Vec3& p : m.ref.landmarks) lm2d.push_back(m.frame.to2d(p)), lm_depth.push_back(m.frame.depth(p));
  std::vector<Hit> hits = locate_all(lm2d, lm_depth, m.super2d, m.super_depth, S.faces);
  // Landmarks on the face's border (the jaw line) can miss the layout by a hair: they take
  // its nearest point, within 2 % of the landmarks' extent; beyond that no input covers them.
  double extent = 0;
  for (const Vec2& a : lm2d)
    for (const Vec2& b : lm2d) extent = std::max(extent, std::hypot(a.x - b.x, a.y - b.y));
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < lm2d.size(); ++k) {
    double dist = 0;
    if (hits[k].tri < 0) {
      hits[k] = detail::nearest_triangle(lm2d[k], m.super2d, S.faces, dist);
      if (dist > 0.02 * extent) hits[k].tri = -1;
    }
    out.push_back(hits[k].tri >= 0 ? lift(hits[k], vertices, S.faces) : Vec3{NAN, NAN, NAN});
  }
  return out;
}

Image CompositeSpace::average_texture(const std::vector<float>& sum, const std::vector<float>& texel_weight, double weight) const {
  const Impl& m = *impl_;
  const std::size_t np = std::size_t(m.W) * m.H;
  if (m.W == 0) throw InputError("the composite was set up without textures");
  if (sum.size() != np * std::size_t(m.C) || (!texel_weight.empty() && texel_weight.size() != np))
    throw InputError("a texture sum must be " + std::to_string(m.H) + " × " + std::to_string(m.W) + " × " + std::to_string(m.C) +
                     ", and its weights " + std::to_string(m.H) + " × " + std::to_string(m.W));
  if (!(weight > 0)) throw InputError("a texture sum needs a positive weight");
  const int C = m.C;
  Image avg{m.W, m.H, C, std::vector<std::uint8_t>(np * C)};
  cv::Mat uncovered = cv::Mat::zeros(m.H, m.W, CV_8UC1);
  int missing = 0;
  for (std::size_t p = 0; p < np; ++p) {
    double scale = 1.0 / weight;
    if (!texel_weight.empty()) {
      if (texel_weight[p] > 1e-4 * weight) scale = 1.0 / texel_weight[p];
      else uncovered.data[p] = 255, ++missing;
    }
    for (int c = 0; c < C; ++c)  // to nearest even, as cv::saturate_cast did
      avg.pixels[p * C + c] = std::uint8_t(std::clamp(std::lrint(scale * sum[p * C + c]), 0L, 255L));
  }
  // Texels that every face has a hole at get the colour around them.
  if (missing && (C == 1 || C == 3)) {
    cv::Mat a(m.H, m.W, CV_8UC(C), avg.pixels.data());
    cv::inpaint(a.clone(), uncovered, a, 3.0, cv::INPAINT_TELEA);
  }
  return avg;
}

Image CompositeSpace::to_composite_uv(Image image) const {
  const Impl& m = *impl_;
  if (m.W == 0) throw InputError("the composite was set up without textures");
  if (image.width != m.W || image.height != m.H || image.channels != m.C)
    throw InputError("an image for the composite's UV space must be " + std::to_string(m.W) + " × " + std::to_string(m.H) + " × " +
                     std::to_string(m.C) + ", as warp_texture makes them");
  return m.has_supermesh ? carried(image, m.texel_sources) : std::move(image);
}

const std::vector<Vec3>& CompositeSpace::supermesh_vertices() const { return impl_->super3d; }
const std::vector<Tri>& CompositeSpace::faces() const { return impl_->has_supermesh ? impl_->S.faces : impl_->ref.faces; }
const std::vector<CornerUVs>& CompositeSpace::corner_uvs() const {
  return impl_->has_supermesh ? impl_->S.corner_uvs : impl_->ref.corner_uvs;
}
int CompositeSpace::texture_width() const { return impl_->W; }
int CompositeSpace::texture_height() const { return impl_->H; }
int CompositeSpace::texture_channels() const { return impl_->C; }

CompositeResult composite(const std::vector<FaceScan>& faces, const std::vector<std::pair<int, int>>& segments,
                          const FaceScan* supermesh, const CompositeOptions& opt) {
  detail::StageTimer total;  // COREMORPH_TIMING: the stages, for benchmarks
  const std::vector<double> w = checked_inputs(faces, opt);
  const int n = int(faces.size());
  check_layout(segments, faces[opt.reference].landmarks.size(), opt);
  if (detail::is_closed(faces[opt.reference])) return detail::composite_closed(faces, supermesh, opt);
  for (int i = 0; i < n; ++i) check_scan(faces[i], "face " + std::to_string(i));
  auto report = [&](double f) { if (opt.progress) opt.progress(std::clamp(f, 0.0, 1.0)); };
  detail::StageTimer timer;
  // 1–3. The reference's frame: the supermesh aligned, projected on its image plane, warped.
  const CompositeSpace space(faces[opt.reference], segments, supermesh, opt);
  timer.report("composite: align, project, warp the supermesh %.3f s\n", timer.lap());
  report(0.1);

  // 4–5. Remesh every scan onto the supermesh, and average.
  CompositeResult out;
  out.remeshed.resize(n);
  out.aligned_landmarks.resize(n);
  out.placed.resize(n);
  out.in_holes.resize(n);
  std::vector<std::vector<char>> on_scan(n);
  // Faces side by side; the lowest face that fails is reported, by number.
  detail::parallel_for(std::size_t(n), 1, [&](std::size_t face) {
    const int i = int(face);
    try {
      CompositeSpace::Remeshed r = space.remesh(faces[i], i == opt.reference);
      out.remeshed[i] = std::move(r.vertices);
      out.aligned_landmarks[i] = std::move(r.aligned_landmarks);
      out.placed[i] = r.placed;
      out.in_holes[i] = r.in_holes;
      on_scan[i] = std::move(r.on_scan);
    } catch (const InputError& e) {
      throw InputError("face " + std::to_string(i) + ": " + e.what());
    }
  });
  out.vertices.assign(space.supermesh_vertices().size(), Vec3{0, 0, 0});
  out.coverage.assign(out.vertices.size(), 0.0);
  for (int i = 0; i < n; ++i)
    for (std::size_t v = 0; v < out.vertices.size(); ++v) {
      for (int c = 0; c < 3; ++c) out.vertices[v][c] += w[i] * out.remeshed[i][v][c];
      if (on_scan[i][v]) out.coverage[v] += w[i];
    }
  out.faces = space.faces();
  out.corner_uvs = space.corner_uvs();
  out.supermesh_vertices = space.supermesh_vertices();
  out.landmarks = space.landmarks_on(out.vertices);
  timer.report("composite: remesh and average %.3f s\n", timer.lap());
  report(0.5);
  if (!opt.texture) return out;

  // 6–7. Textures: warp every image onto the reference's pixel segments; average, each face
  // weighted by how much it covers each texel (a hole in one scan takes the others' colour);
  // carry the average and each warped image into the supermesh's UV space when it is not the
  // reference.
  const int W = space.texture_width(), H = space.texture_height(), C = space.texture_channels();
  // Σ w_i · c_i · image_i in float, row by row in parallel (OpenCV's convertTo and += on
  // whole frames spent more on memory than on arithmetic); Σ w_i · c_i once a face has holes.
  const std::size_t row_len = std::size_t(W) * C;
  std::vector<float> acc(row_len * H, 0.0f), texel_weight;
  double weight_so_far = 0;
  std::vector<Image> holed(n);  // warped faces with holes, kept until the average fills them
  std::vector<std::vector<std::uint8_t>> coverages(n);
  out.warped_textures.resize(n);
  for (int i = 0; i < n; ++i) {
    Image warped;
    std::vector<std::uint8_t> cov;
    try {
      warped = space.warp_texture(faces[i], i == opt.reference, &cov);
    } catch (const InputError& e) {
      throw InputError("face " + std::to_string(i) + ": " + e.what());
    }
    if (!cov.empty() && texel_weight.empty()) texel_weight.assign(std::size_t(W) * H, float(weight_so_far));
    const float wi = float(w[i]);
    detail::parallel_for(std::size_t(H), 64, [&](std::size_t y) {
      const std::uint8_t* px = warped.pixels.data() + y * row_len;
      float* a = acc.data() + y * row_len;
      for (std::size_t k = 0; k < row_len; ++k) a[k] += wi * float(px[k]);
      if (texel_weight.empty()) return;
      float* tw = texel_weight.data() + y * W;
      for (int x = 0; x < W; ++x) tw[x] += wi;
      if (cov.empty()) return;
      // What the face does not cover comes off again: holes are a small share of the texels.
      const std::uint8_t* cv = cov.data() + y * W;
      for (int x = 0; x < W; ++x)
        if (cv[x] != 255) {
          const float gone = wi * float(255 - cv[x]) / 255.0f;
          for (int k = 0; k < C; ++k) a[std::size_t(x) * C + k] -= gone * float(px[std::size_t(x) * C + k]);
          tw[x] -= gone;
        }
    });
    weight_so_far += w[i];
    if (cov.empty()) {
      out.warped_textures[i] = space.to_composite_uv(std::move(warped));
    } else {
      holed[i] = std::move(warped);
      coverages[i] = std::move(cov);
    }
    report(0.5 + 0.45 * (i + 1) / n);
  }
  Image avg = space.average_texture(acc, texel_weight, weight_so_far);
  // A face's own warped texture shows the composite's colour in its holes.
  for (int i = 0; i < n; ++i) {
    if (coverages[i].empty()) continue;
    Image& img = holed[i];
    const std::uint8_t* cov = coverages[i].data();
    detail::parallel_for(std::size_t(H), 64, [&](std::size_t y) {
      for (std::size_t p = y * W; p < (y + 1) * W; ++p) {
        const int c8 = cov[p];
        if (c8 == 255) continue;
        for (int c = 0; c < C; ++c)
          img.pixels[p * C + c] = std::uint8_t((c8 * img.pixels[p * C + c] + (255 - c8) * avg.pixels[p * C + c] + 127) / 255);
      }
    });
    out.warped_textures[i] = space.to_composite_uv(std::move(img));
  }
  out.texture = space.to_composite_uv(std::move(avg));
  timer.report("composite: textures %.3f s; in all %.3f s\n", timer.lap(), total.lap());
  report(1.0);
  return out;
}

std::vector<float> vertex_field_in_uv(const std::vector<Tri>& faces, const std::vector<CornerUVs>& corner_uvs,
                                      const std::vector<double>& values, std::size_t channels, int width, int height) {
  if (channels < 1) throw InputError("a UV field needs at least one value per vertex");
  if (values.size() % channels) throw InputError("UV field values must be one row of " + std::to_string(channels) + " per vertex");
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw InputError("a UV field's size must be within [1, 8192], got " + std::to_string(width) + " × " + std::to_string(height));
  if (corner_uvs.size() != faces.size())
    throw InputError(std::to_string(corner_uvs.size()) + " UV triples for " + std::to_string(faces.size()) + " triangles");
  const std::size_t nv = values.size() / channels;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (faces[f][k] < 0 || std::size_t(faces[f][k]) >= nv)
        throw InputError("triangle " + std::to_string(f) + " refers to vertex " + std::to_string(faces[f][k]) + " of " + std::to_string(nv));
      if (!std::isfinite(corner_uvs[f][k].x) || !std::isfinite(corner_uvs[f][k].y))
        throw InputError("triangle " + std::to_string(f) + " has a UV coordinate that is not finite");
    }
  }
  std::vector<float> out(std::size_t(width) * height * channels, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Tri& t = faces[f];
    for_each_texel(corner_uvs[f], width, height, [&](int x, int y, double l0, double l1, double l2) {
      float* o = &out[(std::size_t(y) * width + x) * channels];
      for (std::size_t c = 0; c < channels; ++c)
        o[c] = float(l0 * values[t[0] * channels + c] + l1 * values[t[1] * channels + c] + l2 * values[t[2] * channels + c]);
    });
  }
  return out;
}

}  // namespace coremorph

// The fixed frame of a composite (CompositeSpace): the reference and the supermesh on the
// common image plane, each face remeshed onto the supermesh through it, its texture warped
// into the reference's UV space, and the sums finished into an average.
#include "coremorph/face_composite.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "coremorph/errors.hpp"
#include "detail/closed_composite.hpp"
#include "detail/face_alignment.hpp"
#include "detail/face_inputs.hpp"
#include "detail/parallel.hpp"
#include "detail/scan_holes.hpp"
#include "detail/supermesh_remesh.hpp"
#include "detail/vertex_neighbours.hpp"

namespace coremorph {
namespace {

using detail::Frame;
using detail::Hit;
using detail::Similarity;
using detail::check_layout;
using detail::check_scan;
using detail::closest_on_mesh;
using detail::corner_uv;
using detail::ev;
using detail::fit_similarity;
using detail::for_each_texel;
using detail::lift;
using detail::locate_all;
using detail::resized;
using detail::to_channels;
using detail::uv_to_pixel;
using detail::view_frame;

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

}  // namespace coremorph

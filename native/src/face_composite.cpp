// Face composites (report §7.2): align (Umeyama), project on the landmarks' plane, warp onto
// the reference segments (Beier–Neely forward map), remesh the supermesh onto every warped
// scan (grid point location, barycentric lift), average; textures by Beier–Neely reverse
// mapping and cv::remap, averaged in the supermesh's UV space. The steps for one face at a time
// are CompositeSpace's (composite_space.cpp); composite() runs them over all faces.
#include "coremorph/face_composite.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <string>

#include "coremorph/errors.hpp"
#include "detail/closed_composite.hpp"
#include "detail/face_alignment.hpp"
#include "detail/face_inputs.hpp"
#include "detail/parallel.hpp"
#include "detail/stage_timer.hpp"

namespace coremorph {
using detail::check_layout;
using detail::check_scan;
using detail::checked_inputs;
using detail::for_each_texel;

std::array<double, 12> similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  if (from.size() != to.size())
    throw InputError("similarity needs as many points to map onto as to map (" + std::to_string(from.size()) + " vs " +
                     std::to_string(to.size()) + ")");
  if (from.size() < 3) throw InputError("similarity needs at least 3 points, got " + std::to_string(from.size()));
  for (const auto* pts : {&from, &to})
    for (const Vec3& p : *pts)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw InputError("similarity: a point is not finite");
  const detail::Similarity s = detail::fit_similarity(from, to);
  std::array<double, 12> m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r * 4 + c] = s.sR(r, c);
    m[r * 4 + 3] = s.t(r);
  }
  return m;
}

namespace {

// 4–5. Every scan remeshed onto the supermesh, faces side by side (the lowest face that fails
// is reported, by number), and their weighted average with the weight found at each vertex.
void remesh_and_average(const CompositeSpace& space, const std::vector<FaceScan>& faces, const std::vector<double>& w,
                        int reference, CompositeResult& out) {
  const int n = int(faces.size());
  out.remeshed.resize(n);
  out.aligned_landmarks.resize(n);
  out.placed.resize(n);
  out.in_holes.resize(n);
  std::vector<std::vector<char>> on_scan(n);
  detail::parallel_for(std::size_t(n), 1, [&](std::size_t face) {
    const int i = int(face);
    try {
      CompositeSpace::Remeshed r = space.remesh(faces[i], i == reference);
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
}

// Σ w_i · c_i · image_i in float, row by row in parallel (OpenCV's convertTo and += on whole
// frames spent more on memory than on arithmetic); Σ w_i · c_i once a face has holes.
struct TextureSums {
  TextureSums(int width, int height, int channels)
      : W(width), H(height), C(channels), row_len(std::size_t(W) * C), acc(row_len * H, 0.0f) {}
  // One warped face with its weight, and its coverage (empty: it covers every texel).
  void add(const Image& warped, const std::vector<std::uint8_t>& cov, double weight) {
    if (!cov.empty() && texel_weight.empty()) texel_weight.assign(std::size_t(W) * H, float(weight_so_far));
    const float wi = float(weight);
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
    weight_so_far += weight;
  }
  const int W, H, C;
  const std::size_t row_len;
  std::vector<float> acc, texel_weight;
  double weight_so_far = 0;
};

// A face's own warped texture shows the composite's colour in its holes.
void show_average_in_holes(Image& img, const std::vector<std::uint8_t>& coverage, const Image& avg) {
  const int W = img.width, H = img.height, C = img.channels;
  const std::uint8_t* cov = coverage.data();
  detail::parallel_for(std::size_t(H), 64, [&](std::size_t y) {
    for (std::size_t p = y * W; p < (y + 1) * W; ++p) {
      const int c8 = cov[p];
      if (c8 == 255) continue;
      for (int c = 0; c < C; ++c)
        img.pixels[p * C + c] = std::uint8_t((c8 * img.pixels[p * C + c] + (255 - c8) * avg.pixels[p * C + c] + 127) / 255);
    }
  });
}

// 6–7. Textures: warp every image onto the reference's pixel segments; average, each face
// weighted by how much it covers each texel (a hole in one scan takes the others' colour);
// carry the average and each warped image into the supermesh's UV space when it is not the
// reference.
void composite_textures(const CompositeSpace& space, const std::vector<FaceScan>& faces, const std::vector<double>& w,
                        int reference, CompositeResult& out, const std::function<void(double)>& report) {
  const int n = int(faces.size());
  TextureSums sums(space.texture_width(), space.texture_height(), space.texture_channels());
  std::vector<Image> holed(n);  // warped faces with holes, kept until the average fills them
  std::vector<std::vector<std::uint8_t>> coverages(n);
  out.warped_textures.resize(n);
  for (int i = 0; i < n; ++i) {
    Image warped;
    std::vector<std::uint8_t> cov;
    try {
      warped = space.warp_texture(faces[i], i == reference, &cov);
    } catch (const InputError& e) {
      throw InputError("face " + std::to_string(i) + ": " + e.what());
    }
    sums.add(warped, cov, w[i]);
    if (cov.empty()) {
      out.warped_textures[i] = space.to_composite_uv(std::move(warped));
    } else {
      holed[i] = std::move(warped);
      coverages[i] = std::move(cov);
    }
    report(0.5 + 0.45 * (i + 1) / n);
  }
  Image avg = space.average_texture(sums.acc, sums.texel_weight, sums.weight_so_far);
  for (int i = 0; i < n; ++i) {
    if (coverages[i].empty()) continue;
    show_average_in_holes(holed[i], coverages[i], avg);
    out.warped_textures[i] = space.to_composite_uv(std::move(holed[i]));
  }
  out.texture = space.to_composite_uv(std::move(avg));
}

}  // namespace

CompositeResult composite(const std::vector<FaceScan>& faces, const std::vector<std::pair<int, int>>& segments,
                          const FaceScan* supermesh, const CompositeOptions& opt) {
  detail::StageTimer total;  // COREMORPH_TIMING: the stages, for benchmarks
  const std::vector<double> w = checked_inputs(faces, opt);
  const int n = int(faces.size());
  check_layout(segments, faces[opt.reference].landmarks.size(), opt);
  if (detail::is_closed(faces[opt.reference])) return detail::composite_closed(faces, supermesh, opt);
  for (int i = 0; i < n; ++i) check_scan(faces[i], "face " + std::to_string(i));
  const std::function<void(double)> report = [&](double f) { if (opt.progress) opt.progress(std::clamp(f, 0.0, 1.0)); };
  detail::StageTimer timer;
  // 1–3. The reference's frame: the supermesh aligned, projected on its image plane, warped.
  const CompositeSpace space(faces[opt.reference], segments, supermesh, opt);
  timer.report("composite: align, project, warp the supermesh %.3f s\n", timer.lap());
  report(0.1);
  CompositeResult out;
  remesh_and_average(space, faces, w, opt.reference, out);
  timer.report("composite: remesh and average %.3f s\n", timer.lap());
  report(0.5);
  if (!opt.texture) return out;
  composite_textures(space, faces, w, opt.reference, out, report);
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

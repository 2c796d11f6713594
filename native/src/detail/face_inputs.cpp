#include "detail/face_inputs.hpp"

#include <opencv2/imgproc.hpp>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"

namespace coremorph::detail {

// Finite coordinates in range, valid indices, one UV triple per face (fuzzing found NaN
// landmarks reaching an int conversion in the triangle grid).
void check_scan(const FaceScan& f, const std::string& which) {
  auto finite = [](const Vec3& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::abs(p[0]) <= kMaxCoordinate &&
           std::abs(p[1]) <= kMaxCoordinate && std::abs(p[2]) <= kMaxCoordinate;
  };
  for (std::size_t k = 0; k < f.landmarks.size(); ++k)
    if (!finite(f.landmarks[k])) throw InputError(which + ": landmark " + std::to_string(k) + " is not a finite point");
  for (std::size_t k = 0; k < f.vertices.size(); ++k)
    if (!finite(f.vertices[k])) throw InputError(which + ": vertex " + std::to_string(k) + " is not a finite point");
  const int nv = int(f.vertices.size());
  for (std::size_t k = 0; k < f.faces.size(); ++k)
    for (int v : f.faces[k])
      if (v < 0 || v >= nv) throw InputError(which + ": triangle " + std::to_string(k) + " refers to a missing vertex");
  if (!f.corner_uvs.empty() && f.corner_uvs.size() != f.faces.size())
    throw InputError(which + ": " + std::to_string(f.corner_uvs.size()) + " UV triples for " + std::to_string(f.faces.size()) + " triangles");
  for (const CornerUVs& uv : f.corner_uvs)
    for (Vec2 t : uv)
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) throw InputError(which + ": a UV coordinate is not finite");
}

// The inputs' counts, before any work: faces, reference, weights (returned normalised to sum
// 1) and landmarks.
std::vector<double> checked_inputs(const std::vector<FaceScan>& faces, const CompositeOptions& opt) {
  const int n = int(faces.size());
  if (n < 2) throw InputError("a composite needs at least 2 faces, got " + std::to_string(n));
  if (opt.reference < 0 || opt.reference >= n)
    throw InputError("reference must be a face index in [0, " + std::to_string(n - 1) + "]");
  std::vector<double> w = opt.weights.empty() ? std::vector<double>(n, 1.0) : opt.weights;
  if (int(w.size()) != n) throw InputError("weights: one per face is needed");
  double wsum = 0;
  for (double x : w) {
    if (!std::isfinite(x) || x < 0) throw InputError("weights must be finite and non-negative");
    wsum += x;
  }
  if (wsum <= 0) throw InputError("weights must not all be zero");
  for (double& x : w) x /= wsum;
  const std::size_t L = faces[opt.reference].landmarks.size();
  for (int i = 0; i < n; ++i)
    if (faces[i].landmarks.size() != L) throw InputError("face " + std::to_string(i) + " has a different number of landmarks");
  return w;
}

// The template's segments and the texture size.
void check_layout(const std::vector<std::pair<int, int>>& segments, std::size_t landmarks, const CompositeOptions& opt) {
  if (segments.empty()) throw InputError("the template has no feature segments");
  for (int size : {opt.texture_width, opt.texture_height})
    if (size != 0 && (size < 16 || size > 8192)) throw InputError("texture size must be 0 (the reference's) or in [16, 8192]");
  for (auto [a, b] : segments)
    if (a < 0 || b < 0 || std::size_t(a) >= landmarks || std::size_t(b) >= landmarks)
      throw InputError("feature segment (" + std::to_string(a) + ", " + std::to_string(b) + ") refers to a missing landmark (there are " +
                       std::to_string(landmarks) + ")");
}

// The reference image at the texture size (its landmarks scale with it, so no warp is needed).
Image resized(const Image& img, int width, int height) {
  if (img.width == width && img.height == height) return img;
  cv::Mat in(img.height, img.width, CV_8UC(img.channels), const_cast<std::uint8_t*>(img.pixels.data())), out;
  cv::resize(in, out, cv::Size(width, height), 0, 0, width < img.width ? cv::INTER_AREA : cv::INTER_LINEAR);
  Image result{width, height, img.channels, {}};
  result.pixels.assign(out.data, out.data + std::size_t(width) * height * img.channels);
  return result;
}

Image to_channels(const Image& in, int channels) {
  if (in.channels == channels) return in;
  Image out{in.width, in.height, channels, std::vector<std::uint8_t>(std::size_t(in.width) * in.height * channels)};
  for (std::size_t p = 0; p < std::size_t(in.width) * in.height; ++p)
    for (int c = 0; c < channels; ++c)
      out.pixels[p * channels + c] = c < in.channels ? in.pixels[p * in.channels + c]
                                                     : (c == 3 ? 255 : in.pixels[p * in.channels + std::min(c, in.channels - 1)]);
  return out;
}

}  // namespace coremorph::detail

#pragma once
// Face composites (report ch. 7, Fig. 7.2): align, project, warp, remesh, average mesh and
// texture. Landmarks arrive in template order; names and files are the Python layer's job.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "coremorph/image_warp.hpp"
#include "coremorph/types.hpp"

namespace coremorph {

using CornerUVs = std::array<Vec2, 3>;

/// One textured face. vertices: #V×3; faces: #F×3; corner_uvs: #F (uv per face corner, v up);
/// landmarks: #L×3 in template order.
struct FaceScan {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
  std::vector<CornerUVs> corner_uvs;
  Image image;
  std::vector<Vec3> landmarks;
};

struct CompositeOptions {
  int reference = 0;                 ///< the face whose layout, image size and frame are kept
  std::vector<double> weights;       ///< empty: equal weights; else one per face, sum > 0
  WarpParams warp;
  std::optional<Vec3> view_direction;  ///< toward the viewer; default from the landmarks
  bool texture = true;
  int texture_width = 0, texture_height = 0;  ///< the composite texture's size; 0: the reference image's
  std::function<void(double)> progress;
};

struct CompositeResult {
  std::vector<Vec3> vertices;                 ///< the average mesh (supermesh topology)
  std::vector<Vec3> supermesh_vertices;       ///< the supermesh itself, aligned to the reference
  std::vector<Tri> faces;
  std::vector<CornerUVs> corner_uvs;
  Image texture;                              ///< in the supermesh's UV space
  std::vector<std::vector<Vec3>> remeshed;    ///< n × #V: every input in supermesh topology
  std::vector<std::vector<Vec3>> aligned_landmarks;  ///< n × #L, in the reference's frame
  std::vector<Vec3> landmarks;                ///< the composite's landmarks
  std::vector<double> placed;                 ///< per input: share of vertices found on it
  std::vector<double> in_holes;               ///< per input: share of vertices in its holes, filled
  std::vector<double> coverage;               ///< per vertex: the weight of the inputs found there
                                              ///< (0: no input covers it; its position is filled)
  std::vector<int> sphere_flipped;            ///< closed inputs: triangles each one's sphere map flips
  std::vector<double> sphere_distortion;      ///< closed inputs: each map's worst |ln area ratio|
  std::vector<Image> warped_textures;  ///< per input, warped, in the composite's UV space
};

/// The weighted average of n ≥ 2 faces in one topology, with its texture. Open faces (scans)
/// are projected onto the reference's image plane and warped there; closed faces of genus 0
/// (whole heads) go through the sphere domain instead (sphere_domain.hpp), when the
/// reference is closed.
/// faces: n scans with the same #L landmarks; segments: the template's feature segments as
/// pairs of landmark indices (≥ 1); supermesh: the topology of the result (its landmarks in the
/// same template), or the reference face when null.
/// Throws InputError for fewer than 2 faces, a reference or segment index out of range, weights
/// that are not one finite non-negative number per face with a positive sum, non-finite
/// points, triangles that refer to missing vertices, UVs not one triple per triangle,
/// collinear reference landmarks without a view direction, a landmark that lies off its
/// scan, or a texture size outside [16, 8192]. Calls options.progress from the calling thread's work (it may throw to stop).
CompositeResult composite(const std::vector<FaceScan>& faces, const std::vector<std::pair<int, int>>& segments,
                          const FaceScan* supermesh, const CompositeOptions& options);

/// The fixed frame of a composite: the reference face, the supermesh, the common image plane
/// and the texture layout, built once. Faces then go through it one at a time (const and
/// thread-safe), so that a composite can stream faces or spread them over machines: remesh
/// and warp each, sum with weights, and finish the sums here.
/// Uses options.warp, view_direction, texture and the texture size; the rest is the caller's.
class CompositeSpace {
 public:
  struct Remeshed {
    std::vector<Vec3> vertices;           ///< the face in supermesh topology
    std::vector<Vec3> aligned_landmarks;  ///< in the reference's frame
    double placed = 0;                    ///< share of supermesh vertices found on the face
    double in_holes = 0;                  ///< share of supermesh vertices in the face's holes
    std::vector<char> on_scan;            ///< per supermesh vertex: found on the face (not filled)
  };

  /// Throws InputError as composite() does for the reference, the supermesh and the segments.
  CompositeSpace(const FaceScan& reference, const std::vector<std::pair<int, int>>& segments, const FaceScan* supermesh,
                 const CompositeOptions& options);
  ~CompositeSpace();
  CompositeSpace(CompositeSpace&&) noexcept;

  /// Checks one face against the reference (counts, finiteness, indices, holes): InputError.
  void check(const FaceScan& face) const;
  /// One face in supermesh topology; is_reference: the reference itself (no alignment, no warp).
  Remeshed remesh(const FaceScan& face, bool is_reference) const;
  /// One face's image warped into the reference's UV space, texture_width × texture_height ×
  /// texture_channels. With `coverage`, a face with holes also gives how much each texel
  /// shows the face (0 … 255, 0 in its holes), warped alike; it is left empty for a face
  /// without holes (it covers every texel). Throws InputError for a landmark off its surface.
  Image warp_texture(const FaceScan& face, bool is_reference, std::vector<std::uint8_t>* coverage = nullptr) const;
  /// The composite's landmarks on an average mesh (NaN where no input covers them).
  std::vector<Vec3> landmarks_on(const std::vector<Vec3>& vertices) const;
  /// The weighted average of warped textures from their sums in the reference's UV space:
  /// sum is Σ wᵢ·cᵢ·imageᵢ (H × W × C), texel_weight Σ wᵢ·cᵢ (H × W; empty when no face has
  /// holes, and then every texel's weight is `weight`). Texels that no face covers take the
  /// colour around them (OpenCV's Telea inpainting). Throws InputError for wrong sizes.
  Image average_texture(const std::vector<float>& sum, const std::vector<float>& texel_weight, double weight) const;
  /// An image in the reference's UV space (a warped texture, or their average) carried into
  /// the composite's, the supermesh's; unchanged when the supermesh is the reference.
  /// Throws InputError unless it has the texture's size and channels.
  Image to_composite_uv(Image image) const;

  const std::vector<Vec3>& supermesh_vertices() const;  ///< aligned to the reference
  const std::vector<Tri>& faces() const;
  const std::vector<CornerUVs>& corner_uvs() const;
  int texture_width() const;
  int texture_height() const;
  int texture_channels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Similarity transform (Umeyama) taking `from` onto `to`: x ↦ s·R·x + t, returned as a 3×4
/// row-major matrix [sR | t]. from, to: #P×3 corresponding points, #P ≥ 3, not collinear.
/// Throws InputError for unequal counts, fewer than 3 points or non-finite points.
std::array<double, 12> similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

/// Per-vertex values carried into a texture through the triangles' corner UVs: values is
/// #V × channels, row-major; the result is height × width × channels, top row first (v = 1),
/// as the composite texture. A texel whose centre lies in a triangle gets the barycentric mix
/// of its corners' values; texels outside every triangle are NaN. Throws InputError for a
/// size outside [1, 8192], indices out of range, non-finite UVs or UVs not one triple per
/// triangle.
std::vector<float> vertex_field_in_uv(const std::vector<Tri>& faces, const std::vector<CornerUVs>& corner_uvs,
                                      const std::vector<double>& values, std::size_t channels, int width, int height);

}  // namespace coremorph

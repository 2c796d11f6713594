#pragma once
// How a composite puts faces side by side: the similarity that takes one face's landmarks onto
// another's (Umeyama), the common image plane every face is projected on, and the landmarks'
// closest points on a scan.
#include <Eigen/Dense>

#include <optional>
#include <utility>
#include <vector>

#include "coremorph/face_composite.hpp"
#include "detail/supermesh_remesh.hpp"

namespace coremorph::detail {

inline Eigen::Vector3d ev(const Vec3& p) { return {p[0], p[1], p[2]}; }
inline Vec3 av(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

struct Frame {  // the common image plane: origin, in-plane axes, normal toward the viewer
  Eigen::Vector3d o, u, v, n;
  Vec2 to2d(const Vec3& p) const {
    Eigen::Vector3d d = ev(p) - o;
    return {d.dot(u), d.dot(v)};
  }
  double depth(const Vec3& p) const { return (ev(p) - o).dot(n); }
};

/// The reference's image plane: centred on its landmarks, facing the viewer (`view`, or the
/// side its surface faces), its u axis along the first segment. Throws InputError for
/// collinear landmarks without a view direction.
Frame view_frame(const FaceScan& ref, const std::vector<std::pair<int, int>>& segments,
                 const std::optional<Vec3>& view);

struct Similarity {
  Eigen::Matrix3d sR = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Vec3 operator()(const Vec3& p) const { return av(sR * ev(p) + t); }
};

/// The similarity taking `from` onto `to` (as many points, at least 3).
Similarity fit_similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

/// Closest points of the landmarks on the mesh: triangle and barycentric coordinates, and in
/// `dists` the distances. A scan of every triangle per landmark, but one whose bounding box
/// lies farther than the best so far (first: the nearest vertex) is skipped without the exact
/// test; the landmarks run side by side. (A tree would be built for a few dozen queries per mesh.)
std::vector<Hit> closest_on_mesh(const std::vector<Vec3>& points, const FaceScan& m, std::vector<double>& dists);

}  // namespace coremorph::detail

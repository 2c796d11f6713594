#pragma once
// Principal axes of a point set (PCA of the scatter matrix), for fitting planes and frames.
#include <Eigen/Dense>

#include <algorithm>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

struct PrincipalAxes {
  Eigen::Vector3d centroid;
  Eigen::Matrix3d axes;       ///< unit columns, by ascending spread: col(0) is a plane's normal
  Eigen::Vector3d variances;  ///< the scatter along each column, ascending
};

/// The centroid and principal axes of `points` (the centroid of none is the origin).
inline PrincipalAxes principal_axes(const std::vector<Vec3>& points) {
  PrincipalAxes out;
  out.centroid.setZero();
  for (const Vec3& p : points) out.centroid += Eigen::Vector3d(p[0], p[1], p[2]);
  out.centroid /= double(std::max<std::size_t>(points.size(), 1));
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - out.centroid;
    scatter += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  out.axes = es.eigenvectors(), out.variances = es.eigenvalues();
  return out;
}

}  // namespace coremorph::detail

#include "engine/geometry/homography.h"

#include <cmath>

#include <Eigen/Dense>

namespace viewseq {

Eigen::Matrix3d PlaneInducedHomography(const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                       const Rigid3d& cam2_from_cam1,
                                       const Eigen::Vector3d& plane_normal_in_cam1,
                                       double plane_distance) {
  const Eigen::Matrix3d R = cam2_from_cam1.RotationMatrix();
  const Eigen::Vector3d& t = cam2_from_cam1.translation;
  return K2 * (R + t * plane_normal_in_cam1.transpose() / plane_distance) * K1.inverse();
}

Eigen::Matrix3d RotationHomography(const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                   const Eigen::Matrix3d& cam2_rotation_from_cam1) {
  return K2 * cam2_rotation_from_cam1 * K1.inverse();
}

std::optional<Eigen::Vector2d> ApplyHomography(const Eigen::Matrix3d& H,
                                               const Eigen::Vector2d& pixel,
                                               bool require_positive_w) {
  const Eigen::Vector3d mapped = H * pixel.homogeneous();
  if (std::abs(mapped.z()) < 1e-12) return std::nullopt;
  if (require_positive_w && mapped.z() <= 0) return std::nullopt;
  return mapped.hnormalized();
}

Eigen::Matrix3d NormalizeHomography(const Eigen::Matrix3d& H) {
  if (std::abs(H(2, 2)) > 1e-12 * H.norm()) return H / H(2, 2);
  return H / H.norm();
}

}  // namespace viewseq

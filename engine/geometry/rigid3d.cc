#include "engine/geometry/rigid3d.h"

#include <cmath>

namespace viewseq {

Eigen::Matrix<double, 3, 4> Rigid3d::Matrix3x4() const {
  Eigen::Matrix<double, 3, 4> m;
  m.leftCols<3>() = RotationMatrix();
  m.col(3) = translation;
  return m;
}

Rigid3d Rigid3d::Inverse() const {
  const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
  return Rigid3d(inverse_rotation, -(inverse_rotation * translation));
}

Rigid3d Rigid3d::operator*(const Rigid3d& b_from_a) const {
  return Rigid3d(rotation * b_from_a.rotation, rotation * b_from_a.translation + translation);
}

bool Rigid3d::IsFinite() const { return rotation.coeffs().allFinite() && translation.allFinite(); }

Rigid3d Sim3d::TransformPose(const Rigid3d& world_a_from_cam) const {
  return Rigid3d(rotation * world_a_from_cam.rotation, (*this) * world_a_from_cam.translation);
}

Rigid3d WorldFromCamFromHeading(const Eigen::Vector3d& position_in_world, double heading_rad,
                                double pitch_rad) {
  const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const Eigen::Vector3d forward(ch * cp, sh * cp, sp);
  const Eigen::Vector3d right(sh, -ch, 0.0);
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d world_from_cam_rotation;
  world_from_cam_rotation.col(0) = right;
  world_from_cam_rotation.col(1) = down;
  world_from_cam_rotation.col(2) = forward;
  return Rigid3d(world_from_cam_rotation, position_in_world);
}

double HeadingOfCamera(const Rigid3d& world_from_cam) {
  const Eigen::Vector3d forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  return std::atan2(forward.y(), forward.x());
}

double RotationAngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

double WrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

}  // namespace viewseq

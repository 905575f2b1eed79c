#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace viewseq {

// The unit quaternion of `q`'s direction, also when its coefficients are so large (1e200)
// or small that the plain norm overflows or underflows: scaled by the largest coefficient
// first. A zero or non-finite quaternion gives a non-finite result (callers check IsFinite).
inline Eigen::Quaterniond NormalizedRotation(const Eigen::Quaterniond& q) {
  const double scale = q.coeffs().cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) {
    return Eigen::Quaterniond(Eigen::Vector4d::Constant(std::nan("")));
  }
  const Eigen::Vector4d unit = (q.coeffs() / scale).normalized();
  return Eigen::Quaterniond(unit);
}

// A rigid transform `b_from_a`: maps a point in frame a to frame b as R * p + t. Name
// variables by the frames they connect (`world_from_cam`, `cam_from_world`).
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : rotation(NormalizedRotation(r)), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix<double, 3, 4> Matrix3x4() const;
  Rigid3d Inverse() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation * point + translation;
  }
  // (c_from_b * b_from_a) = c_from_a.
  Rigid3d operator*(const Rigid3d& b_from_a) const;
  bool IsFinite() const;
};

// A similarity `b_from_a`: p_b = scale * R * p_a + t.
struct Sim3d {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return scale * (rotation * point) + translation;
  }
  // Applies the similarity to a camera pose: the result is world_b_from_cam.
  Rigid3d TransformPose(const Rigid3d& world_a_from_cam) const;
};

// Camera frames follow OpenCV: x right, y down, z forward. The world (map) frame has z up
// and the ground at z = 0; `heading_rad` is the angle of the viewing direction in the
// ground plane, counter-clockwise from +x. Pitch is positive looking up.
Rigid3d WorldFromCamFromHeading(const Eigen::Vector3d& position_in_world, double heading_rad,
                                double pitch_rad = 0.0);

// The heading (as above) of a camera's forward axis projected on the ground plane.
double HeadingOfCamera(const Rigid3d& world_from_cam);

// Angle in radians of the rotation between two orientations.
double RotationAngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// The cross-product matrix of `v`: Skew(v) * w == v.cross(w).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

constexpr double kPi = 3.14159265358979323846;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace viewseq

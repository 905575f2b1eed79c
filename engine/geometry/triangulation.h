#pragma once

#include <optional>

#include <Eigen/Core>

namespace viewseq {

// One observation ray in a common (world) frame: the camera centre and the unit bearing.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // need not be normalised
};

struct TriangulationOptions {
  // Rays with a parallax angle below this are refused as (nearly) parallel.
  double min_parallax_deg = 0.1;
  // Whether the point must lie in front of both rays (positive depth along each direction).
  bool require_positive_depth = true;
  void Check() const;
};

struct TriangulatedPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double parallax_deg = 0;  // angle between the two rays at the point
  double depth1 = 0;        // distance along ray 1 (signed)
  double depth2 = 0;        // distance along ray 2 (signed)
};

// The angle in degrees between the two ray directions (0 for parallel rays).
double RayAngleDeg(const Eigen::Vector3d& direction1, const Eigen::Vector3d& direction2);

// The parallax angle in degrees under which `point` is seen from the two centres.
double ParallaxAngleDeg(const Eigen::Vector3d& point, const Eigen::Vector3d& center1,
                        const Eigen::Vector3d& center2);

// Midpoint method: the point halfway between the closest points of the two rays. Returns
// nullopt when the rays are parallel (angle below min_parallax_deg) or, if required, the
// point is behind either origin.
std::optional<TriangulatedPoint> TriangulateMidpoint(const Ray& ray1, const Ray& ray2,
                                                     const TriangulationOptions& options = {});

// Linear (DLT) method on bearing vectors: the point X minimising |[d_i]x (X - o_i)|^2 over
// both rays, solved by SVD of the 6x4 homogeneous system. Same refusals as the midpoint.
std::optional<TriangulatedPoint> TriangulateLinear(const Ray& ray1, const Ray& ray2,
                                                   const TriangulationOptions& options = {});

// Angle in degrees between `direction` and the ray from `origin` to `point` (the reprojection
// error expressed as an angle, usable for any camera model).
double AngularErrorDeg(const Ray& ray, const Eigen::Vector3d& point);

}  // namespace viewseq

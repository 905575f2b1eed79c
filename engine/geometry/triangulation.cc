#include "engine/geometry/triangulation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "engine/core/options.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

// Shared checks and depths once a candidate point is known.
std::optional<TriangulatedPoint> Finish(const Ray& ray1, const Ray& ray2,
                                        const Eigen::Vector3d& point,
                                        const TriangulationOptions& options) {
  if (!point.allFinite()) return std::nullopt;
  TriangulatedPoint result;
  result.point = point;
  result.depth1 = (point - ray1.origin).dot(ray1.direction.normalized());
  result.depth2 = (point - ray2.origin).dot(ray2.direction.normalized());
  if (options.require_positive_depth && (result.depth1 <= 0 || result.depth2 <= 0)) {
    return std::nullopt;
  }
  result.parallax_deg = ParallaxAngleDeg(point, ray1.origin, ray2.origin);
  return result;
}

}  // namespace

void TriangulationOptions::Check() const {
  CheckFinite(min_parallax_deg, "min_parallax_deg");
  CheckOption(min_parallax_deg >= 0 && min_parallax_deg < 90, "min_parallax_deg",
              "must be in [0, 90) degrees");
}

double RayAngleDeg(const Eigen::Vector3d& direction1, const Eigen::Vector3d& direction2) {
  // atan2 of |a x b| and a.b is accurate for small and large angles alike.
  return RadToDeg(std::atan2(direction1.cross(direction2).norm(), direction1.dot(direction2)));
}

double ParallaxAngleDeg(const Eigen::Vector3d& point, const Eigen::Vector3d& center1,
                        const Eigen::Vector3d& center2) {
  return RayAngleDeg(point - center1, point - center2);
}

std::optional<TriangulatedPoint> TriangulateMidpoint(const Ray& ray1, const Ray& ray2,
                                                     const TriangulationOptions& options) {
  const Eigen::Vector3d d1 = ray1.direction.normalized();
  const Eigen::Vector3d d2 = ray2.direction.normalized();
  if (RayAngleDeg(d1, d2) < std::max(options.min_parallax_deg, 1e-9)) return std::nullopt;
  // Closest points o1 + s d1 and o2 + u d2: solve the 2x2 normal equations.
  const Eigen::Vector3d w = ray1.origin - ray2.origin;
  const double b = d1.dot(d2);
  const double d = d1.dot(w), e = d2.dot(w);
  const double denominator = 1.0 - b * b;
  if (denominator < 1e-15) return std::nullopt;
  const double s = (b * e - d) / denominator;
  const double u = (e - b * d) / denominator;
  const Eigen::Vector3d point = 0.5 * ((ray1.origin + s * d1) + (ray2.origin + u * d2));
  return Finish(ray1, ray2, point, options);
}

std::optional<TriangulatedPoint> TriangulateLinear(const Ray& ray1, const Ray& ray2,
                                                   const TriangulationOptions& options) {
  const Eigen::Vector3d d1 = ray1.direction.normalized();
  const Eigen::Vector3d d2 = ray2.direction.normalized();
  if (RayAngleDeg(d1, d2) < std::max(options.min_parallax_deg, 1e-9)) return std::nullopt;
  // [d]x (X - o) = 0 for each ray: rows [ [d]x | -[d]x o ] of a homogeneous system A [X; 1].
  // Centring on the origins' mean keeps the system well conditioned far from the world origin.
  const Eigen::Vector3d centre = 0.5 * (ray1.origin + ray2.origin);
  Eigen::Matrix<double, 6, 4> A;
  const Eigen::Matrix3d S1 = Skew(d1), S2 = Skew(d2);
  A.block<3, 3>(0, 0) = S1;
  A.block<3, 1>(0, 3) = -S1 * (ray1.origin - centre);
  A.block<3, 3>(3, 0) = S2;
  A.block<3, 1>(3, 3) = -S2 * (ray2.origin - centre);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 4>> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12 * X.head<3>().norm()) return std::nullopt;
  return Finish(ray1, ray2, X.head<3>() / X(3) + centre, options);
}

double AngularErrorDeg(const Ray& ray, const Eigen::Vector3d& point) {
  return RayAngleDeg(ray.direction, point - ray.origin);
}

}  // namespace viewseq

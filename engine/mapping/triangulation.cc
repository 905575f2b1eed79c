#include "engine/mapping/triangulation.h"

#include <cmath>

#include <Eigen/SVD>

namespace viewseq {

std::optional<Eigen::Vector3d> TriangulateMultipleRays(const std::vector<Eigen::Vector3d>& centers,
                                                       const std::vector<Eigen::Vector3d>& rays) {
  if (centers.size() != rays.size() || centers.size() < 2) return std::nullopt;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const Eigen::Vector3d d = rays[i].normalized();
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += p;
    rhs += p * centers[i];
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (s(0) <= 0 || s(2) / s(0) < 1e-8) return std::nullopt;
  const Eigen::Vector3d point = svd.solve(rhs);
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if ((point - centers[i]).dot(rays[i]) <= 0) return std::nullopt;
  }
  if (!point.allFinite()) return std::nullopt;
  return point;
}

}  // namespace viewseq

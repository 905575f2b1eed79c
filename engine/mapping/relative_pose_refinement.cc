#include "engine/mapping/relative_pose_refinement.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace viewseq {
namespace {

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Sampson error of b2' E b1 = 0 for unit bearings: the residual over the norm of its gradient
// with respect to both bearings, restricted to their tangent planes. An angle in radians, to
// first order the angular distance of the bearings from a consistent pair.
double SampsonAngle(const Eigen::Matrix3d& essential, const Eigen::Vector3d& b1,
                    const Eigen::Vector3d& b2) {
  const Eigen::Vector3d e1 = essential.transpose() * b2;
  const Eigen::Vector3d e2 = essential * b1;
  const Eigen::Vector3d g1 = e1 - b1 * b1.dot(e1);
  const Eigen::Vector3d g2 = e2 - b2 * b2.dot(e2);
  const double norm = std::sqrt(g1.squaredNorm() + g2.squaredNorm());
  return norm > 0 ? b2.dot(e2) / norm : 0.0;
}

double CauchyCost(const Eigen::VectorXd& residuals, double scale) {
  double cost = 0;
  for (Eigen::Index k = 0; k < residuals.size(); ++k) {
    cost += std::log1p((residuals[k] / scale) * (residuals[k] / scale));
  }
  return cost;
}

}  // namespace

Eigen::VectorXd SampsonResiduals(const std::vector<Eigen::Vector3d>& bearings1,
                                 const std::vector<Eigen::Vector3d>& bearings2,
                                 const std::vector<int>& indices, const Eigen::Matrix3d& r,
                                 const Eigen::Vector3d& t) {
  const Eigen::Matrix3d essential = Skew(t) * r;
  Eigen::VectorXd residuals(static_cast<Eigen::Index>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k) {
    residuals[static_cast<Eigen::Index>(k)] =
        SampsonAngle(essential, bearings1[indices[k]], bearings2[indices[k]]);
  }
  return residuals;
}

Rigid3d RefineRelativePoseSampson(const std::vector<Eigen::Vector3d>& bearings1,
                                  const std::vector<Eigen::Vector3d>& bearings2,
                                  const std::vector<int>& indices, double scale_rad, int iterations,
                                  const Rigid3d& cam2_from_cam1) {
  Eigen::Matrix3d r = cam2_from_cam1.RotationMatrix();
  Eigen::Vector3d t = cam2_from_cam1.translation.normalized();
  if (indices.size() < 5 || !t.allFinite()) return Rigid3d(r, t);
  // Levenberg-Marquardt on iteratively re-weighted least squares: rotation updated on the left
  // by a rotation vector, the unit translation moved in its tangent plane (5 parameters).
  double lambda = 1e-3;
  Eigen::VectorXd residuals = SampsonResiduals(bearings1, bearings2, indices, r, t);
  double cost = CauchyCost(residuals, scale_rad);
  const double h = 1e-7;  // forward-difference step (radians)
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const Eigen::Vector3d u = t.unitOrthogonal();
    const Eigen::Vector3d v = t.cross(u).normalized();
    Eigen::MatrixXd jacobian(residuals.size(), 5);
    for (int p = 0; p < 5; ++p) {
      Eigen::Matrix3d rp = r;
      Eigen::Vector3d tp = t;
      if (p < 3) {
        rp = RotationFromVector(h * Eigen::Vector3d::Unit(p)) * r;
      } else {
        tp = (t + h * (p == 3 ? u : v)).normalized();
      }
      jacobian.col(p) = (SampsonResiduals(bearings1, bearings2, indices, rp, tp) - residuals) / h;
    }
    Eigen::VectorXd weights(residuals.size());
    for (Eigen::Index k = 0; k < residuals.size(); ++k) {
      const double s = residuals[k] / scale_rad;
      weights[k] = 1.0 / (1.0 + s * s);
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * weights.asDiagonal() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * weights.cwiseProduct(residuals);
    bool accepted = false;
    bool converged = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      if (!step.allFinite()) break;
      const Eigen::Matrix3d r_new = RotationFromVector(step.head<3>()) * r;
      const Eigen::Vector3d t_new = (t + step[3] * u + step[4] * v).normalized();
      const Eigen::VectorXd residuals_new =
          SampsonResiduals(bearings1, bearings2, indices, r_new, t_new);
      const double cost_new = CauchyCost(residuals_new, scale_rad);
      if (cost_new < cost) {
        converged = cost - cost_new <= 1e-10 * cost;
        r = r_new;
        t = t_new;
        residuals = residuals_new;
        cost = cost_new;
        lambda = std::max(1e-9, lambda / 10);
        accepted = true;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted || converged) break;
  }
  return Rigid3d(r, t);
}

}  // namespace viewseq

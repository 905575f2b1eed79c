#include "engine/mapping/pair_front_end.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <opencv2/features2d.hpp>

#include "engine/core/options.h"
#include "engine/core/statistics.h"
#include "engine/geometry/rigid3d.h"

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

// Residuals of cam2_from_cam1 = (r, t), t a unit vector: E = [t]x R.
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

double CauchyCost(const Eigen::VectorXd& residuals, double scale) {
  double cost = 0;
  for (Eigen::Index k = 0; k < residuals.size(); ++k) {
    cost += std::log1p((residuals[k] / scale) * (residuals[k] / scale));
  }
  return cost;
}

}  // namespace

void PairFrontEndOptions::Check() const {
  CheckOption(ratio_test > 0 && ratio_test < 1, "ratio_test", "must be in (0, 1)");
  CheckOption(ransac_threshold_px > 0, "ransac_threshold_px", "must be positive");
  CheckOption(ransac_iterations >= 1, "ransac_iterations", "must be at least 1");
  CheckOption(min_inliers >= 8, "min_inliers", "must be at least 8");
  CheckOption(refine_scale_px > 0, "refine_scale_px", "must be positive");
  CheckOption(refine_iterations >= 0, "refine_iterations", "must not be negative");
}

double DegreesPerPixel(const Camera& camera) {
  return camera.model() == CameraModel::kEquirectangular ? 360.0 / camera.width()
                                                         : RadToDeg(std::atan(1.0 / camera.fx()));
}

ImageFeatures DetectSiftFeatures(const cv::Mat& gray, const Camera& camera, int max_features) {
  ImageFeatures features;
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(max_features);
  sift->detectAndCompute(gray, cv::noArray(), features.keypoints, features.descriptors);
  features.bearings.reserve(features.keypoints.size());
  for (const cv::KeyPoint& k : features.keypoints) {
    features.bearings.push_back(camera.Unproject(Eigen::Vector2d(k.pt.x, k.pt.y)).normalized());
  }
  return features;
}

std::vector<FeatureMatch> MatchFeatures(const ImageFeatures& a, const ImageFeatures& b,
                                        double ratio_test, bool mutual) {
  std::vector<FeatureMatch> matches;
  if (a.descriptors.rows < 2 || b.descriptors.rows < 2) return matches;
  // Exact search: FLANN's randomised trees draw from std::rand, so their matches (and every
  // figure downstream) depended on what else the process had drawn before.
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> a_to_b;
  matcher.knnMatch(a.descriptors, b.descriptors, a_to_b, 2);
  std::vector<int> nearest_in_a;
  if (mutual) {
    std::vector<std::vector<cv::DMatch>> b_to_a;
    matcher.knnMatch(b.descriptors, a.descriptors, b_to_a, 1);
    nearest_in_a.assign(static_cast<std::size_t>(b.descriptors.rows), -1);
    for (const auto& m : b_to_a) {
      if (!m.empty()) nearest_in_a[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
    }
  }
  for (const auto& m : a_to_b) {
    if (m.size() < 2 || m[0].distance > ratio_test * m[1].distance) continue;
    if (mutual && nearest_in_a[static_cast<std::size_t>(m[0].trainIdx)] != m[0].queryIdx) continue;
    matches.push_back({m[0].queryIdx, m[0].trainIdx});
  }
  return matches;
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

std::optional<RelativePoseResult> EstimatePairPose(const ImageFeatures& a, const ImageFeatures& b,
                                                   const std::vector<FeatureMatch>& matches,
                                                   const Camera& camera,
                                                   const PairFrontEndOptions& options) {
  options.Check();
  std::vector<Eigen::Vector3d> bearings1, bearings2;
  bearings1.reserve(matches.size());
  bearings2.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    bearings1.push_back(a.bearings[static_cast<std::size_t>(m.index_a)]);
    bearings2.push_back(b.bearings[static_cast<std::size_t>(m.index_b)]);
  }
  const double deg_per_px = DegreesPerPixel(camera);
  RelativePoseOptions rp;
  rp.solver = RelativePoseSolver::kFivePoint;
  rp.ransac_threshold_deg = options.ransac_threshold_px * deg_per_px;
  rp.max_iterations = options.ransac_iterations;
  rp.min_inliers = options.min_inliers;
  rp.refine = false;  // the Sampson refinement below replaces OpenGV's
  rp.seed = options.seed;
  std::optional<RelativePoseResult> result = EstimateRelativePose(bearings1, bearings2, rp);
  if (!result || options.refine_iterations == 0) return result;
  const Rigid3d refined = RefineRelativePoseSampson(
      bearings1, bearings2, result->inliers, DegToRad(options.refine_scale_px * deg_per_px),
      options.refine_iterations, result->cam2_from_cam1);
  if (!refined.IsFinite()) return result;
  result->cam2_from_cam1 = refined;
  const Eigen::Matrix3d r = refined.RotationMatrix();
  const Eigen::VectorXd residuals =
      SampsonResiduals(bearings1, bearings2, result->inliers, r, refined.translation);
  std::vector<double> errors_deg, parallax_deg;
  for (Eigen::Index k = 0; k < residuals.size(); ++k) {
    errors_deg.push_back(RadToDeg(std::abs(residuals[k])));
    const int i = result->inliers[static_cast<std::size_t>(k)];
    parallax_deg.push_back(BearingAngleDeg(r * bearings1[i], bearings2[i]));
  }
  result->median_error_deg = Median(errors_deg);
  result->median_parallax_deg = Median(parallax_deg);
  return result;
}

}  // namespace viewseq

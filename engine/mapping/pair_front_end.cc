#include "engine/mapping/pair_front_end.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>

#include "engine/core/options.h"
#include "engine/core/statistics.h"
#include "engine/geometry/rigid3d.h"
#include "engine/mapping/relative_pose_refinement.h"

namespace viewseq {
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

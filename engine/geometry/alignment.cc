#include "engine/geometry/alignment.h"

#include <cmath>

#include <Eigen/Dense>

#include "engine/core/error.h"

namespace viewseq {

Sim3d UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                       const std::vector<Eigen::Vector3d>& target, bool estimate_scale) {
  if (source.size() != target.size()) {
    throw InputError("alignment: " + std::to_string(source.size()) + " source points but " +
                     std::to_string(target.size()) + " target points");
  }
  const std::size_t n = source.size();
  if (n < 2) throw ComputationError("alignment needs at least 2 point pairs");
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero(), mean_target = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source /= static_cast<double>(n);
  mean_target /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double source_variance = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s = source[i] - mean_source;
    covariance += (target[i] - mean_target) * s.transpose();
    source_variance += s.squaredNorm();
  }
  covariance /= static_cast<double>(n);
  source_variance /= static_cast<double>(n);
  if (source_variance < 1e-24) throw ComputationError("alignment: all source points coincide");

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Umeyama's correction S makes R a proper rotation when the best orthogonal map reflects.
  Eigen::Vector3d signs = Eigen::Vector3d::Ones();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) signs(2) = -1;
  const Eigen::Matrix3d R = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  double scale = 1.0;
  if (estimate_scale) scale = svd.singularValues().dot(signs) / source_variance;
  Sim3d result;
  result.scale = scale;
  result.rotation = Eigen::Quaterniond(R).normalized();
  result.translation = mean_target - scale * (R * mean_source);
  return result;
}

double AlignmentRmse(const std::vector<Eigen::Vector3d>& source,
                     const std::vector<Eigen::Vector3d>& target, const Sim3d& target_from_source) {
  if (source.size() != target.size()) {
    throw InputError("alignment: point lists of different lengths");
  }
  if (source.empty()) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    sum += (target[i] - target_from_source * source[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(source.size()));
}

TrajectoryAlignment AlignTrajectories(const std::vector<Rigid3d>& estimate,
                                      const std::vector<Rigid3d>& truth, AlignmentKind kind) {
  if (estimate.size() != truth.size()) {
    throw InputError("trajectory alignment: " + std::to_string(estimate.size()) +
                     " estimated poses but " + std::to_string(truth.size()) + " true poses");
  }
  std::vector<Eigen::Vector3d> source, target;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    source.push_back(estimate[i].translation);
    target.push_back(truth[i].translation);
  }
  TrajectoryAlignment result;
  if (kind != AlignmentKind::kNone) {
    result.truth_from_estimate = UmeyamaAlignment(source, target, kind == AlignmentKind::kSim3);
  }
  for (const Rigid3d& pose : estimate) {
    result.aligned_estimate.push_back(result.truth_from_estimate.TransformPose(pose));
  }
  result.ate_rmse_m = AlignmentRmse(source, target, result.truth_from_estimate);
  return result;
}

RelativePoseError ComputeRelativePoseError(const std::vector<Rigid3d>& estimate,
                                           const std::vector<Rigid3d>& truth,
                                           double segment_length_m) {
  if (estimate.size() != truth.size()) {
    throw InputError("relative pose error: trajectories of different lengths");
  }
  if (!(segment_length_m > 0) || !std::isfinite(segment_length_m)) {
    throw InputError("relative pose error: segment length must be a positive number");
  }
  // Travelled distance along the truth.
  std::vector<double> distance(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    distance[i] = distance[i - 1] + (truth[i].translation - truth[i - 1].translation).norm();
  }
  RelativePoseError result;
  double translation_ratio_sum = 0, rotation_rate_sum = 0, translation_squared_sum = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i);
    while (j < truth.size() && distance[j] - distance[i] < segment_length_m) ++j;
    if (j >= truth.size()) break;
    const double length = distance[j] - distance[i];
    const Rigid3d true_motion = truth[i].Inverse() * truth[j];
    const Rigid3d estimated_motion = estimate[i].Inverse() * estimate[j];
    const Rigid3d error = true_motion.Inverse() * estimated_motion;
    const double translation_error = error.translation.norm();
    const double rotation_error_deg =
        RadToDeg(error.rotation.angularDistance(Eigen::Quaterniond::Identity()));
    translation_ratio_sum += translation_error / length;
    rotation_rate_sum += rotation_error_deg / length;
    translation_squared_sum += translation_error * translation_error;
    ++result.segments;
  }
  if (result.segments > 0) {
    const double count = result.segments;
    result.translation_percent = 100.0 * translation_ratio_sum / count;
    result.rotation_deg_per_m = rotation_rate_sum / count;
    result.translation_rmse_m = std::sqrt(translation_squared_sum / count);
  }
  return result;
}

}  // namespace viewseq

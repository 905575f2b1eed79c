#include "engine/mapping/relative_pose.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <Eigen/SVD>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/relative_pose/CentralRelativePoseSacProblem.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/statistics.h"
#include "engine/mapping/relative_pose_refinement.h"

namespace viewseq {
namespace {

using Problem = opengv::sac_problems::relative_pose::CentralRelativePoseSacProblem;

constexpr int kRefineIterations = 30;

// OpenGV seeds its sampler from the clock or from one fixed constant; runs must be
// reproducible for a given seed, so the sampler is reseeded here.
class SeededProblem : public Problem {
 public:
  SeededProblem(opengv::relative_pose::CentralRelativeAdapter& adapter, Problem::Algorithm solver,
                std::uint64_t seed)
      : Problem(adapter, solver, false) {
    rng_alg_.seed(static_cast<unsigned>(seed ^ (seed >> 32)));
    rng_gen_ = std::make_shared<std::function<int()>>(std::bind(*rng_dist_, rng_alg_));
  }
};

}  // namespace

void RelativePoseOptions::Check() const {
  CheckOption(ransac_threshold_deg > 0 && ransac_threshold_deg < 10, "ransac_threshold_deg",
              "must be in (0, 10)");
  CheckOption(max_iterations >= 1, "max_iterations", "must be at least 1");
  CheckOption(probability > 0 && probability < 1, "probability", "must be in (0, 1)");
  CheckOption(min_inliers >= 8, "min_inliers", "must be at least 8");
}

double BearingAngleDeg(const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const double n = b.norm() * p.norm();
  if (n <= 0) return 180.0;
  return RadToDeg(std::atan2(b.cross(p).norm(), b.dot(p)));
}

std::optional<RelativePoseResult> EstimateRelativePose(
    const std::vector<Eigen::Vector3d>& bearings1, const std::vector<Eigen::Vector3d>& bearings2,
    const RelativePoseOptions& options) {
  options.Check();
  if (bearings1.size() != bearings2.size()) {
    throw InputError("relative pose: " + std::to_string(bearings1.size()) + " and " +
                     std::to_string(bearings2.size()) + " bearings do not correspond");
  }
  if (static_cast<int>(bearings1.size()) < options.min_inliers) return std::nullopt;

  std::vector<Eigen::Vector3d> unit1 = bearings1, unit2 = bearings2;
  for (auto& b : unit1) b.normalize();
  for (auto& b : unit2) b.normalize();
  opengv::bearingVectors_t b1(unit1.begin(), unit1.end());
  opengv::bearingVectors_t b2(unit2.begin(), unit2.end());
  opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);

  opengv::sac::Ransac<Problem> ransac;
  const Problem::Algorithm solver =
      options.solver == RelativePoseSolver::kFivePoint ? Problem::STEWENIUS : Problem::EIGHTPT;
  auto problem = std::make_shared<SeededProblem>(adapter, solver, options.seed);
  ransac.sac_model_ = problem;
  const double threshold = 1.0 - std::cos(DegToRad(options.ransac_threshold_deg));
  ransac.threshold_ = threshold;
  ransac.max_iterations_ = options.max_iterations;
  ransac.probability_ = options.probability;
  if (!ransac.computeModel()) return std::nullopt;
  if (static_cast<int>(ransac.inliers_.size()) < options.min_inliers) return std::nullopt;

  // OpenGV's model is cam1_from_cam2: rotation from frame 2 to frame 1, translation the
  // position of camera 2 in camera 1.
  opengv::transformation_t model = ransac.model_coefficients_;
  std::vector<int> inliers = ransac.inliers_;
  if (options.refine) {
    opengv::transformation_t refined;
    if (options.refine_through_triangulation) {
      adapter.sett12(model.col(3));
      adapter.setR12(model.block<3, 3>(0, 0));
      refined = opengv::relative_pose::optimize_nonlinear(adapter, inliers);
    } else {
      // The Sampson refinement with a Cauchy loss at the inlier threshold: the inliers are
      // already within it, so it is nearly least squares on the epipolar angles.
      const Rigid3d start = Rigid3d(model.block<3, 3>(0, 0), model.col(3)).Inverse();
      const Rigid3d cam1_from_cam2 =
          RefineRelativePoseSampson(unit1, unit2, inliers, DegToRad(options.ransac_threshold_deg),
                                    kRefineIterations, start)
              .Inverse();
      refined.block<3, 3>(0, 0) = cam1_from_cam2.RotationMatrix();
      refined.col(3) = cam1_from_cam2.translation;
    }
    if (refined.allFinite() && refined.col(3).norm() > 1e-12) {
      std::vector<int> refined_inliers;
      problem->selectWithinDistance(refined, threshold, refined_inliers);
      if (refined_inliers.size() >= inliers.size() * 95 / 100) {
        model = refined;
        inliers = std::move(refined_inliers);
      }
    }
  }
  if (!model.allFinite() || model.col(3).norm() < 1e-12) return std::nullopt;
  if (static_cast<int>(inliers.size()) < options.min_inliers) return std::nullopt;

  const Eigen::Matrix3d r12 = model.block<3, 3>(0, 0);
  const Eigen::Vector3d t12 = model.col(3).normalized();
  RelativePoseResult result;
  result.cam2_from_cam1 = Rigid3d(r12, t12).Inverse();
  result.inliers = inliers;
  std::vector<double> distances;
  problem->getSelectedDistancesToModel(model, inliers, distances);
  for (double& d : distances) d = RadToDeg(std::acos(std::clamp(1.0 - d, -1.0, 1.0)));
  result.median_error_deg = Median(distances);
  const Eigen::Matrix3d r21 = r12.transpose();
  std::vector<double> parallax;
  parallax.reserve(inliers.size());
  for (int i : inliers) parallax.push_back(BearingAngleDeg(r21 * b1[i], b2[i]));
  result.median_parallax_deg = Median(parallax);
  return result;
}

std::optional<Rigid3d> EstimateTranslationGivenRotation(
    const std::vector<Eigen::Vector3d>& bearings1, const std::vector<Eigen::Vector3d>& bearings2,
    const Eigen::Matrix3d& cam2_from_cam1_rotation, const std::vector<int>& indices) {
  if (bearings1.size() != bearings2.size()) {
    throw InputError("relative translation: bearing lists differ in size");
  }
  std::vector<int> used = indices;
  if (used.empty()) {
    used.resize(bearings1.size());
    for (std::size_t i = 0; i < used.size(); ++i) used[i] = static_cast<int>(i);
  }
  if (used.size() < 2) return std::nullopt;
  // p2 = R p1 + t; the epipolar constraint b2 . (t x R b1) = 0 is t . (R b1 x b2) = 0.
  Eigen::MatrixXd a(static_cast<long>(used.size()), 3);
  std::vector<double> row_norms;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const Eigen::Vector3d rb1 = cam2_from_cam1_rotation * bearings1[used[k]].normalized();
    const Eigen::Vector3d row = rb1.cross(bearings2[used[k]].normalized());
    a.row(static_cast<long>(k)) = row.transpose();
    row_norms.push_back(row.norm());
  }
  // With no parallax every row vanishes and any direction fits.
  if (Median(row_norms) < std::sin(DegToRad(0.02))) return std::nullopt;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (s(1) <= 0 || s(2) / s(1) > 0.5) return std::nullopt;
  Eigen::Vector3d t = svd.matrixV().col(2).normalized();
  int positive = 0;
  int negative = 0;
  for (int i : used) {
    // Depths along both rays: lambda1 R b1 + t = lambda2 b2.
    const Eigen::Vector3d rb1 = cam2_from_cam1_rotation * bearings1[i].normalized();
    Eigen::Matrix<double, 3, 2> m;
    m.col(0) = rb1;
    m.col(1) = -bearings2[i].normalized();
    const Eigen::Vector2d depths = m.colPivHouseholderQr().solve(-t);
    if (depths(0) > 0 && depths(1) > 0) ++positive;
    if (depths(0) < 0 && depths(1) < 0) ++negative;
  }
  if (negative > positive) t = -t;
  if (!t.allFinite()) return std::nullopt;
  return Rigid3d(cam2_from_cam1_rotation, t);
}

}  // namespace viewseq

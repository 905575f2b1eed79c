#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// The minimal solver inside RANSAC. The eight-point algorithm is degenerate when most points lie
// on one plane (a facade); the five-point algorithm (Stewenius) is not.
enum class RelativePoseSolver { kEightPoint, kFivePoint };

// Options of the two-view relative pose from bearing vectors: a minimal solver inside RANSAC
// (OpenGV's central relative pose problem), then nonlinear refinement on the inliers.
struct RelativePoseOptions {
  RelativePoseSolver solver = RelativePoseSolver::kEightPoint;  // what the visual odometry uses
  // Inlier threshold: angle in degrees between an observed bearing and the bearing of the
  // re-triangulated point (0.1 deg is about 0.3 px on a 1024-wide equirectangular image).
  double ransac_threshold_deg = 0.15;
  int max_iterations = 500;  // RANSAC iterations at most
  double probability = 0.999;
  int min_inliers = 30;  // fewer inliers: no pose (the caller falls back)
  bool refine = true;    // Levenberg-Marquardt on the inliers after RANSAC
  // How the refinement measures a correspondence: false, the Sampson angle of the epipolar
  // constraint (RefineRelativePoseSampson); true, OpenGV's reprojection of a point triangulated
  // anew at every evaluation with numeric derivatives (slower; the same trajectories within
  // noise, docs/modules/mapping.md).
  bool refine_through_triangulation = false;
  std::uint64_t seed = 12345;  // RANSAC is deterministic for a given seed

  void Check() const;
};

// A relative pose between two views. `cam2_from_cam1` maps points of camera 1's frame to
// camera 2's; its translation has unit length (the scale is unobservable).
struct RelativePoseResult {
  Rigid3d cam2_from_cam1;
  std::vector<int> inliers;        // indices into the input correspondences
  double median_error_deg = 0;     // median angular residual of the inliers
  double median_parallax_deg = 0;  // median angle between matched bearings after derotation
};

// Estimates the relative pose from matched unit bearing vectors (bearings1[i] <-> bearings2[i],
// each in its camera's frame). Returns nullopt when there are fewer than `min_inliers`
// consistent correspondences. Throws OptionsError on bad options, InputError when the two
// lists differ in size.
std::optional<RelativePoseResult> EstimateRelativePose(
    const std::vector<Eigen::Vector3d>& bearings1, const std::vector<Eigen::Vector3d>& bearings2,
    const RelativePoseOptions& options);

// The unit translation of camera 2 in camera 1 consistent with a known rotation
// (`cam2_from_cam1_rotation`), from the epipolar constraint on the given correspondences
// (all when `indices` is empty). The sign is chosen so that most points lie in front of both
// cameras. Returns cam2_from_cam1 with a unit translation, or nullopt with fewer than 2
// correspondences or a degenerate system (no parallax).
std::optional<Rigid3d> EstimateTranslationGivenRotation(
    const std::vector<Eigen::Vector3d>& bearings1, const std::vector<Eigen::Vector3d>& bearings2,
    const Eigen::Matrix3d& cam2_from_cam1_rotation, const std::vector<int>& indices = {});

// Angle in degrees between bearing `b` and the direction of point `p` (both in one frame).
double BearingAngleDeg(const Eigen::Vector3d& b, const Eigen::Vector3d& p);

}  // namespace viewseq

#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// Least-squares similarity (Umeyama 1991) `target_from_source` minimising
// sum |target_i - (s R source_i + t)|^2. With `estimate_scale` false, s = 1 (SE3). Needs at
// least 3 non-collinear point pairs (2 distinct points suffice when the configuration is
// degenerate only in a way that does not matter; the result is then one of the minimisers).
// Throws InputError when the sizes differ, ComputationError with fewer than 2 points or when
// all source points coincide.
Sim3d UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                       const std::vector<Eigen::Vector3d>& target, bool estimate_scale);

// Root mean square of |target_i - transform * source_i|.
double AlignmentRmse(const std::vector<Eigen::Vector3d>& source,
                     const std::vector<Eigen::Vector3d>& target, const Sim3d& target_from_source);

enum class AlignmentKind { kNone, kSE3, kSim3 };

// Trajectories given as matched pose lists (same length, pose i of one corresponds to pose i
// of the other): `estimate` is world_est_from_cam, `truth` is world_true_from_cam.
struct TrajectoryAlignment {
  Sim3d truth_from_estimate;              // applied to the estimate's positions
  std::vector<Rigid3d> aligned_estimate;  // the estimate in the ground-truth world
  double ate_rmse_m = 0;                  // absolute trajectory error after alignment
};

// Aligns the estimate's camera positions to the truth's (Umeyama) and computes the ATE RMSE.
// kNone only measures. Throws InputError when the lengths differ, ComputationError when the
// trajectories are too short.
TrajectoryAlignment AlignTrajectories(const std::vector<Rigid3d>& estimate,
                                      const std::vector<Rigid3d>& truth, AlignmentKind kind);

// Relative pose error over segments of a given travelled distance (KITTI-style drift): for
// each start pose i, the first j whose travelled distance along the truth from i reaches
// `segment_length_m`; the error of the relative motion E = (T_i^-1 T_j)^-1 (E_i^-1 E_j).
struct RelativePoseError {
  int segments = 0;                // number of (i, j) pairs used
  double translation_percent = 0;  // mean |t(E)| / segment length * 100
  double rotation_deg_per_m = 0;   // mean angle(E) / segment length
  double translation_rmse_m = 0;   // RMS of |t(E)|
};

// Needs matched poses as in AlignTrajectories (the estimate should be metric: scale it
// first, e.g. with the Sim3 from AlignTrajectories). `segments` is 0 when the truth is
// shorter than `segment_length_m`. Throws InputError when the lengths differ or the segment
// length is not positive.
RelativePoseError ComputeRelativePoseError(const std::vector<Rigid3d>& estimate,
                                           const std::vector<Rigid3d>& truth,
                                           double segment_length_m);

}  // namespace viewseq

#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// Minimises the Sampson error of the epipolar constraint (on the sphere: the residual divided by
// its gradient in the tangent planes of both bearings, an angle) over the correspondences
// `indices`, with a Cauchy loss of scale `scale_rad`, starting from `cam2_from_cam1` (unit
// translation). Used after RANSAC by the visual odometry (EstimateRelativePose) and the posed
// images' pair front end (EstimatePairPose). Returns the refined pose with a unit translation, or
// the start when no step lowers the cost.
Rigid3d RefineRelativePoseSampson(const std::vector<Eigen::Vector3d>& bearings1,
                                  const std::vector<Eigen::Vector3d>& bearings2,
                                  const std::vector<int>& indices, double scale_rad, int iterations,
                                  const Rigid3d& cam2_from_cam1);

// The Sampson angles (radians, signed) of the correspondences `indices` under cam2_from_cam1
// = (r, t), t a unit vector: the essential matrix [t]x r.
Eigen::VectorXd SampsonResiduals(const std::vector<Eigen::Vector3d>& bearings1,
                                 const std::vector<Eigen::Vector3d>& bearings2,
                                 const std::vector<int>& indices, const Eigen::Matrix3d& r,
                                 const Eigen::Vector3d& t);

}  // namespace viewseq

#pragma once

#include <optional>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// Homographies between two pinhole images (pixels, homogeneous: x2 ~ H x1).
//
// Frames: camera 1 and camera 2 are pinhole cameras with intrinsics K1 and K2 (camera frame x
// right, y down, z forward). `cam2_from_cam1` = (R, t) maps a point in camera 1 coordinates
// to camera 2 coordinates: X2 = R X1 + t. The plane is given in camera 1 coordinates as the
// points X1 with n^T X1 = d, where n is a unit normal and d > 0 the distance of the plane
// from camera 1's centre (the normal pointing away from camera 1, i.e. n^T X1 = d > 0 for
// points in front).
//
// For X1 on the plane, n^T X1 / d = 1, so X2 = R X1 + t (n^T X1) / d = (R + t n^T / d) X1.
// Note the sign: with this convention (plane n^T X = d, d > 0, and X2 = R X1 + t),
// H = K2 (R + t n^T / d) K1^-1. Texts that write the plane as n^T X + d = 0 get the same
// matrix as K2 (R - t n^T / d) K1^-1. PlaneInducedHomography follows the convention stated
// here and is tested by transferring points that lie on the plane.
Eigen::Matrix3d PlaneInducedHomography(const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                       const Rigid3d& cam2_from_cam1,
                                       const Eigen::Vector3d& plane_normal_in_cam1,
                                       double plane_distance);

// The homography of a pure rotation (or of a plane at infinity): H = K2 R K1^-1 with R the
// rotation of cam2_from_cam1. Exact for any scene when the cameras share a centre.
Eigen::Matrix3d RotationHomography(const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                   const Eigen::Matrix3d& cam2_rotation_from_cam1);

// Applies H to a pixel; nullopt when the point maps to infinity (|w| < 1e-12) or behind
// (w <= 0 when `require_positive_w`; for plane-induced homographies w > 0 means in front of
// camera 2 when the point is in front of camera 1).
std::optional<Eigen::Vector2d> ApplyHomography(const Eigen::Matrix3d& H,
                                               const Eigen::Vector2d& pixel,
                                               bool require_positive_w = false);

// H scaled so that H(2,2) = 1 (or the Frobenius norm is 1 when H(2,2) is near zero), for
// comparing homographies.
Eigen::Matrix3d NormalizeHomography(const Eigen::Matrix3d& H);

}  // namespace viewseq

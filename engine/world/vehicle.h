#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"

namespace viewseq {

// How the vehicle follows a route polyline.
struct DriveOptions {
  double spacing_m = 0.3;        // distance driven between frames
  double camera_height_m = 1.2;  // camera centre above the ground
  // Corners of the polyline are rounded by circular arcs of this radius (shortened where the
  // segments are too short), so that the heading turns smoothly. 0 = sharp corners, where the
  // heading changes in one step.
  double turn_radius_m = 2.0;
  double speed_mps = 1.0;  // for timestamps

  void Check() const;
};

// The true state of the vehicle at one frame.
struct VehiclePose {
  double timestamp = 0;
  double distance_m = 0;  // driven since the start
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading_rad = 0;  // counter-clockwise from +x
  Rigid3d world_from_cam;  // camera at camera_height_m looking along the heading
};

// Samples the route every spacing_m from its start to its end (the last sample is at most
// one spacing short of the end). Throws InputError when the route has fewer than two distinct
// points, OptionsError for bad options.
std::vector<VehiclePose> DriveRoute(const std::vector<Eigen::Vector2d>& route,
                                    const DriveOptions& options);

// Wheel odometry noise. Per step of true length ds and true heading change dyaw:
//   measured ds   = ds * (1 + distance_scale_error) + N(0, distance_sigma_per_sqrt_m^2 * ds)
//   measured dyaw = dyaw + yaw_bias_rad_per_m * ds + N(0, yaw_sigma_rad_per_sqrt_m^2 * ds)
// and the measured increments are integrated from the start pose.
struct OdometryNoise {
  double distance_scale_error = 0.01;        // wheel radius error: +1 % distance
  double distance_sigma_per_sqrt_m = 0.005;  // random distance error, m per sqrt(m)
  double yaw_sigma_rad_per_sqrt_m = 0.002;   // random yaw error, rad per sqrt(m)
  double yaw_bias_rad_per_m = 0.0005;        // systematic yaw drift, rad per m
  std::uint64_t seed = 1;
  // true: the odometry starts at the true start pose (x, y, yaw in the world frame), so a map
  // built with it lies in the world frame up to drift. false: it starts at (0, 0, 0).
  bool start_at_true_pose = true;

  void Check() const;
};

// Simulated wheel odometry for a sequence of true poses (one sample per pose, same
// timestamps). Deterministic for the seed.
std::vector<OdometrySample> SimulateOdometry(const std::vector<VehiclePose>& truth,
                                             const OdometryNoise& noise);

}  // namespace viewseq

#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// One pose of a trajectory: the camera (or body) frame in the world at a time.
struct StampedPose {
  double timestamp = 0;
  Rigid3d world_from_cam;
};
using Trajectory = std::vector<StampedPose>;

// TUM RGB-D format: one pose per line, `timestamp tx ty tz qx qy qz qw`, separated by spaces
// (or tabs); lines starting with '#' and blank lines are ignored. The pose is world_from_cam
// (t is the camera centre in the world). Quaternions are normalised on reading.
//
// Throws InputError naming file, line and field (`timestamp`, `tx`, ..., `qw`) when a line
// has the wrong number of values, a value is not a finite number, or the quaternion has zero
// norm; timestamps must not decrease. `file_name` is used in messages.
Trajectory ParseTumTrajectory(const std::string& text, const std::string& file_name);
// Throws IoError when the file cannot be read, InputError as above.
Trajectory ReadTumTrajectory(const std::filesystem::path& path);

// Full precision text (timestamps with 6 decimals, poses with 9 significant digits or more).
std::string FormatTumTrajectory(const Trajectory& trajectory);
// Atomic write; throws IoError.
void WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// Sum of distances between consecutive camera positions, metres.
double TrajectoryLength(const Trajectory& trajectory);

}  // namespace viewseq

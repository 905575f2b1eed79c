#include "engine/io/dataset.h"

#include <cmath>

#include "engine/core/error.h"

namespace viewseq {

bool Dataset::HasGroundTruth() const {
  if (frames.empty()) return false;
  for (const DatasetFrame& frame : frames) {
    if (!frame.world_from_cam_truth) return false;
  }
  return true;
}

bool Dataset::HasOdometry() const {
  if (frames.empty()) return false;
  for (const DatasetFrame& frame : frames) {
    if (!frame.odometry) return false;
  }
  return true;
}

const Camera& Dataset::CameraOf(int frame_index) const {
  if (per_frame_cameras.empty()) return camera;
  if (frame_index < 0 || frame_index >= static_cast<int>(per_frame_cameras.size())) {
    throw InputError(root.string(), 0, "frame",
                     "frame " + std::to_string(frame_index) + " is outside the " +
                         std::to_string(per_frame_cameras.size()) + " frames");
  }
  return per_frame_cameras[static_cast<std::size_t>(frame_index)];
}

double Dataset::TrajectoryLength() const {
  double length = 0;
  if (HasGroundTruth()) {
    for (std::size_t i = 1; i < frames.size(); ++i) {
      length += (frames[i].world_from_cam_truth->translation -
                 frames[i - 1].world_from_cam_truth->translation)
                    .norm();
    }
    return length;
  }
  if (HasOdometry()) {
    for (std::size_t i = 1; i < frames.size(); ++i) {
      length += std::hypot(frames[i].odometry->x - frames[i - 1].odometry->x,
                           frames[i].odometry->y - frames[i - 1].odometry->y);
    }
  }
  return length;
}

}  // namespace viewseq

#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

// One wheel-odometry reading: planar pose of the vehicle in the odometry frame.
struct OdometrySample {
  double timestamp = 0;
  double x = 0, y = 0;  // metres
  double yaw = 0;       // radians, counter-clockwise from +x
};

// One image of a dataset and what is known about it. Paths are absolute.
struct DatasetFrame {
  int index = 0;
  double timestamp = 0;
  std::filesystem::path image_path;
  std::optional<Rigid3d> world_from_cam_truth;      // groundtruth.tum or Strecha camera
  std::optional<OdometrySample> odometry;           // odometry.csv row of the same index
  std::optional<std::filesystem::path> label_path;  // labels/NNNNNN.png (synthetic)
  std::optional<std::filesystem::path> depth_path;  // depth/NNNNNN.exr|tiff (synthetic)
};

// A dataset folder (docs/formats.md) or a Strecha scene opened as posed images. Every frame
// shares one camera unless `per_frame_cameras` is filled (Strecha scenes: one K per image).
struct Dataset {
  std::filesystem::path root;
  std::string name;
  Camera camera;
  std::vector<Camera> per_frame_cameras;
  std::vector<DatasetFrame> frames;
  std::string units = "m";
  bool synthetic = false;
  std::string world;      // synthetic only: world name or scene file it was rendered from
  std::string condition;  // synthetic only: condition preset

  bool HasGroundTruth() const;
  bool HasOdometry() const;
  const Camera& CameraOf(int frame_index) const;
  // Length in metres of the ground-truth trajectory (or of the odometry path without it).
  double TrajectoryLength() const;
};

}  // namespace viewseq

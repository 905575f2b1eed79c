#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "engine/world/vehicle.h"

namespace viewseq {

struct SimulationOptions {
  Camera camera = Camera::Equirectangular(1024, 512);  // the omnidirectional camera
  DriveOptions drive;                                  // spacing, camera height, turns
  OdometryNoise odometry;
  RenderOptions render;
  int max_frames = 0;  // 0 = the whole route
  bool write_labels = true;
  bool write_depth = true;
  std::uint64_t seed = 1;             // seeds sensor noise (per frame) and odometry noise
  std::string world_name = "campus";  // recorded in dataset.json
  std::string dataset_name = "campus-acquisition";

  void Check() const;
};

struct SimulationResult {
  int frame_count = 0;
  double length_m = 0;  // true distance driven
  std::vector<VehiclePose> truth;
  std::vector<OdometrySample> odometry;
};

// Drives `route` in `scene`, rendering one frame per pose, and writes a dataset folder
// (docs/formats.md): dataset.json, images/, labels/, depth/, groundtruth.tum, odometry.csv.
// The folder is staged and moved into place at the end, so a failed or cancelled run leaves
// `out_dir` as it was. Throws OptionsError, InputError (bad route), IoError, CancelledError.
SimulationResult SimulateAcquisition(const Scene& scene, const std::vector<Eigen::Vector2d>& route,
                                     const Condition& condition, const SimulationOptions& options,
                                     const std::filesystem::path& out_dir,
                                     const Progress& progress = {});

}  // namespace viewseq

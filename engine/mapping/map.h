#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

// A keyframe of the map: an acquisition image with its estimated pose.
struct Keyframe {
  int id = 0;  // index of the dataset frame it came from
  double timestamp = 0;
  Rigid3d world_from_cam;            // estimated (visual odometry or given poses)
  std::filesystem::path image_path;  // absolute path of the colour image
  Camera camera;
};

// A sparse map point. Only the position is used by view generation (as in the paper); the
// colour and observation count are for display.
struct MapPoint {
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  std::uint8_t r = 200, g = 200, b = 200;
  int observations = 0;
};

// The result of mapping: keyframes and points in one world frame, plus where it came from.
// Saved as a map/ folder: points.ply, trajectory.tum, map.json (docs/formats.md).
struct Map {
  std::string id;  // stable id (hash of provenance), written to packages
  std::vector<Keyframe> keyframes;
  std::vector<MapPoint> points;
  double bucket_size_m = 2.0;  // suggested bucket edge for the synthesis index
  nlohmann::json provenance;   // dataset, options, method, report figures
  // Folder image paths are written relative to (absolute when outside it or empty).
  std::filesystem::path dataset_root;
  nlohmann::json report;  // the MappingReport as JSON (map/report.json)
};

}  // namespace viewseq

#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// Two-ray triangulation is engine/geometry/triangulation.h; this adds the many-view case the
// posed-image maps need.

// The point nearest (least squares) to all rays; `rays[i]` starts at `centers[i]`. Returns
// nullopt with fewer than two rays, a degenerate system or a point behind any camera.
std::optional<Eigen::Vector3d> TriangulateMultipleRays(const std::vector<Eigen::Vector3d>& centers,
                                                       const std::vector<Eigen::Vector3d>& rays);

// One observation of a feature track: the frame (index into the poses) and the unit bearing
// in that frame's camera.
struct TrackObservation {
  int frame = 0;
  Eigen::Vector3d bearing;
};

// When a track of the visual odometry becomes a map point (MappingOptions has the defaults).
struct TrackTriangulationOptions {
  int min_track_length = 5;  // observations in consecutive frames
  bool refine_with_all_observations = true;
  double min_parallax_deg = 2.0;      // between the first and the last ray
  double max_reprojection_deg = 0.3;  // angular residual in every frame of the track
  double max_point_distance_m = 80;   // from the nearer of the first and last camera
};

// The paper's point of a track: triangulated from its first and last observation (midpoint
// of the two rays), refined on every ray of the track when asked (least squares), kept when
// the track is long enough, the parallax large enough, the point near enough and within the
// angular limit in every observation. `world_from_cam` and `world_from_cam_rotation` (its
// rotation matrices) cover every frame the track saw. Returns nullopt for a rejected track.
std::optional<Eigen::Vector3d> TriangulateTrack(
    const std::vector<TrackObservation>& observations, const std::vector<Rigid3d>& world_from_cam,
    const std::vector<Eigen::Matrix3d>& world_from_cam_rotation,
    const TrackTriangulationOptions& options);

}  // namespace viewseq

#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace viewseq {

// Where the rotation of a frame's pose came from, and why.
enum class PoseSource {
  kFirst,             // the first frame: placed at the odometry pose (or the origin)
  kVisual,            // eight-point + RANSAC + refinement, scaled by odometry
  kOdometry,          // odometry rotation and translation (visual estimate refused)
  kOdometryRotation,  // odometry rotation, visual translation direction
  kGiven,             // posed images: the dataset's ground-truth camera
};
const char* PoseSourceName(PoseSource source);

// What happened at one frame of visual odometry.
struct FramePoseRecord {
  int frame_index = 0;
  int tracked = 0;  // features continued from the previous frame
  int inliers = 0;  // RANSAC inliers of the relative pose (0 when not estimated)
  PoseSource source = PoseSource::kVisual;
  std::string reason;  // why the source was chosen when not visual ("" otherwise)
  double visual_vs_odometry_rotation_deg = 0;  // disagreement that was tested
  double step_m = 0;                           // translation length applied
};

// Figures of one trajectory against ground truth (after SE3 alignment of the whole run).
struct TrajectoryFigures {
  double ate_rmse_m = 0;
  double ate_percent_of_length = 0;        // 100 * ATE RMSE / ground-truth path length
  double rotation_drift_deg_per_100m = 0;  // rotation error at the end over path length
  double rotation_rmse_deg = 0;            // RMSE of orientation errors relative to the first frame
  double path_length_m = 0;
  int poses = 0;
};

// The report of a mapping run, written as map/report.json (docs/formats.md). Figures that
// need ground truth are present only where the dataset has it.
struct MappingReport {
  std::string method;        // "visual_odometry" or "posed"
  std::string dataset;       // dataset root
  bool metric_scale = true;  // false for a plain video without odometry and user scale
  std::string scale_source;  // "odometry", "unit" (1 per frame pair), "user", "given"
  int frames = 0;
  int keyframes = 0;
  int points = 0;
  int sky_coloured_points_dropped = 0;  // MappingOptions::sky_coloured_min_rise_m
  int frames_visual = 0;                // frames whose rotation is visual
  int frames_odometry = 0;              // frames that fell back to odometry (either kind)
  double tracking_seconds = 0;          // wall time of tracking + relative pose (one thread)
  double tracking_fps = 0;              // frames / tracking_seconds
  double total_seconds = 0;
  std::vector<FramePoseRecord> frame_records;
  std::vector<std::string> warnings;

  std::optional<TrajectoryFigures> visual;    // estimated trajectory vs ground truth
  std::optional<TrajectoryFigures> odometry;  // odometry alone vs ground truth
  // Map points against the renderer's depth (synthetic datasets).
  std::optional<double> point_error_median_percent;  // of the point's distance
  std::optional<double> point_error_median_m;
  int points_evaluated = 0;
  // Visual odometry with flow points (FlowPointReport::ToJson); null without. `points` counts
  // them, the point error above does not (it is that of the tracked points).
  nlohmann::json flow_points;
  // Posed maps: reprojection error of the points in the images that observe them.
  std::optional<double> reprojection_median_px;
  // Neighbouring-pair relative pose against ground truth (Strecha scenes, pinhole runs).
  std::optional<double> pair_rotation_error_median_deg;
  std::optional<double> pair_translation_direction_error_median_deg;
  int pairs_evaluated = 0;

  nlohmann::json ToJson() const;
};

}  // namespace viewseq

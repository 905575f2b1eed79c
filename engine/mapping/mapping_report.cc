#include "engine/mapping/mapping_report.h"

namespace viewseq {
namespace {

nlohmann::json TrajectoryJson(const TrajectoryFigures& f) {
  return {{"ate_rmse_m", f.ate_rmse_m},
          {"ate_percent_of_length", f.ate_percent_of_length},
          {"rotation_drift_deg_per_100m", f.rotation_drift_deg_per_100m},
          {"rotation_rmse_deg", f.rotation_rmse_deg},
          {"path_length_m", f.path_length_m},
          {"poses", f.poses}};
}

}  // namespace

const char* PoseSourceName(PoseSource source) {
  switch (source) {
    case PoseSource::kFirst:
      return "first";
    case PoseSource::kVisual:
      return "visual";
    case PoseSource::kOdometry:
      return "odometry";
    case PoseSource::kOdometryRotation:
      return "odometry_rotation";
    case PoseSource::kGiven:
      return "given";
  }
  return "visual";
}

nlohmann::json MappingReport::ToJson() const {
  nlohmann::json j;
  j["method"] = method;
  j["dataset"] = dataset;
  j["metric_scale"] = metric_scale;
  j["scale_source"] = scale_source;
  j["frames"] = frames;
  j["keyframes"] = keyframes;
  j["points"] = points;
  j["sky_coloured_points_dropped"] = sky_coloured_points_dropped;
  if (!flow_points.is_null()) j["flow_points"] = flow_points;
  j["frames_visual"] = frames_visual;
  j["frames_odometry"] = frames_odometry;
  j["tracking_seconds"] = tracking_seconds;
  j["tracking_fps"] = tracking_fps;
  j["total_seconds"] = total_seconds;
  j["warnings"] = warnings;
  nlohmann::json figures = nlohmann::json::object();
  if (visual) figures["visual_odometry"] = TrajectoryJson(*visual);
  if (odometry) figures["odometry_only"] = TrajectoryJson(*odometry);
  if (point_error_median_percent) {
    figures["point_error_median_percent"] = *point_error_median_percent;
    figures["point_error_median_m"] = point_error_median_m.value_or(0);
    figures["points_evaluated"] = points_evaluated;
  }
  if (reprojection_median_px) figures["reprojection_median_px"] = *reprojection_median_px;
  if (pair_rotation_error_median_deg) {
    figures["pair_rotation_error_median_deg"] = *pair_rotation_error_median_deg;
    figures["pair_translation_direction_error_median_deg"] =
        pair_translation_direction_error_median_deg.value_or(0);
    figures["pairs_evaluated"] = pairs_evaluated;
  }
  j["figures"] = figures;
  nlohmann::json records = nlohmann::json::array();
  for (const FramePoseRecord& r : frame_records) {
    nlohmann::json jr = {{"frame", r.frame_index},
                         {"tracked", r.tracked},
                         {"inliers", r.inliers},
                         {"source", PoseSourceName(r.source)},
                         {"rotation_disagreement_deg", r.visual_vs_odometry_rotation_deg},
                         {"step_m", r.step_m}};
    if (!r.reason.empty()) jr["reason"] = r.reason;
    records.push_back(jr);
  }
  j["frame_records"] = records;
  return j;
}

}  // namespace viewseq

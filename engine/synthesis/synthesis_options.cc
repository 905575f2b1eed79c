#include "engine/synthesis/synthesis_options.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/core/options.h"

namespace viewseq {

void SynthesisOptions::Check() const {
  CheckOption(camera.model() == CameraModel::kPinhole, "camera", "must be a pinhole camera");
  CheckOption(!camera.HasDistortion(), "camera", "must have no distortion");
  CheckOption(camera.width() > 0 && camera.height() > 0, "camera", "must have a size");
  CheckOption(std::int64_t{camera.width()} * camera.height() <= kMaxImagePixels, "camera",
              "must have at most 33554432 pixels (8192x4096)");
  CheckOption(window_px >= 1 && window_px <= 4096, "window_px", "must be in [1, 4096]");
  CheckFinite(near_m, "near_m");
  CheckFinite(far_m, "far_m");
  CheckOption(near_m > 0, "near_m", "must be positive");
  CheckOption(far_m > near_m, "far_m", "must be greater than near_m");
  CheckOption(min_points_per_window >= 1, "min_points_per_window", "must be at least 1");
  CheckFinite(sky_max_angle_deg, "sky_max_angle_deg");
  CheckOption(sky_max_angle_deg >= 0 && sky_max_angle_deg <= 180, "sky_max_angle_deg",
              "must be in [0, 180]");
  CheckFinite(bucket_size_m, "bucket_size_m");
  CheckOption(bucket_size_m >= 0, "bucket_size_m", "must not be negative (0 = the map's)");
  CheckOption(mapping_grid_px >= 1 && mapping_grid_px <= 64, "mapping_grid_px",
              "must be in [1, 64]");
  CheckOption(unfilled_gray >= 0 && unfilled_gray <= 255, "unfilled_gray", "must be in [0, 255]");
  CheckOption(std::isnan(ground_height_m) || std::isfinite(ground_height_m), "ground_height_m",
              "must be finite (or NaN: from the map)");
  CheckOption(sky_visibility_candidates >= 0, "sky_visibility_candidates",
              "must not be negative (0 = off)");
  CheckOption(ground_max_source_distance_m > 0, "ground_max_source_distance_m", "must be positive");
  CheckFinite(front_surface_gap, "front_surface_gap");
  CheckOption(front_surface_gap > 1, "front_surface_gap", "must be greater than 1");
  CheckOption(plane_fit_min_points == 0 || plane_fit_min_points >= 3, "plane_fit_min_points",
              "must be 0 (off) or at least 3");
  CheckOption(neighbour_depth_min >= 0 && neighbour_depth_min <= 8, "neighbour_depth_min",
              "must be in [0, 8] (0 = off)");
  CheckOption(neighbour_bracket_reach >= 0 && neighbour_bracket_reach <= 64,
              "neighbour_bracket_reach", "must be in [0, 64] (0 = off)");
  CheckOption(line_of_sight_candidates >= 0, "line_of_sight_candidates",
              "must not be negative (0 = off)");
  CheckOption(line_of_sight_nearest >= 0, "line_of_sight_nearest",
              "must not be negative (0 = off)");
  CheckOption(sky_visibility_margin_px >= 0 && sky_visibility_margin_px <= 1024,
              "sky_visibility_margin_px", "must be in [0, 1024]");
  CheckFinite(angle_source_reach, "angle_source_reach");
  CheckOption(angle_source_reach == 0 || angle_source_reach >= 1, "angle_source_reach",
              "must be 0 (off) or at least 1");
  CheckFinite(sky_lift_max_deg, "sky_lift_max_deg");
  CheckOption(sky_lift_max_deg >= 0 && sky_lift_max_deg <= 80, "sky_lift_max_deg",
              "must be in [0, 80] (0 = off)");
  CheckOption(second_source_candidates >= 0, "second_source_candidates",
              "must not be negative (0 = off)");
  CheckOption(line_of_sight_fraction > 0 && line_of_sight_fraction < 1, "line_of_sight_fraction",
              "must be in (0, 1)");
}

const char* SynthesisMethodName(SynthesisMethod method) {
  return method == SynthesisMethod::kPaper ? "paper" : "ours";
}

SynthesisMethod SynthesisMethodFromName(const std::string& name) {
  if (name == "paper") return SynthesisMethod::kPaper;
  if (name == "ours") return SynthesisMethod::kOurs;
  throw InputError("unknown synthesis method '" + name + "' (paper or ours)");
}

void ApplySynthesisMethod(SynthesisMethod method, SynthesisOptions* options) {
  const SynthesisOptions ours;
  SynthesisOptions& o = *options;
  if (method == SynthesisMethod::kOurs) {
    o.source_choice = ours.source_choice;
    o.window_depth = ours.window_depth;
    o.line_of_sight_candidates = ours.line_of_sight_candidates;
    o.line_of_sight_fewest = ours.line_of_sight_fewest;
    o.line_of_sight_nearest = ours.line_of_sight_nearest;
    o.line_of_sight_view_points = ours.line_of_sight_view_points;
    o.occluded_ground_nearby = ours.occluded_ground_nearby;
    o.ground_source_nearest = ours.ground_source_nearest;
    o.angle_source_reach = ours.angle_source_reach;
    o.sky_from_nearest_panorama = ours.sky_from_nearest_panorama;
    o.sky_visibility_candidates = ours.sky_visibility_candidates;
    o.sky_fewest_points = ours.sky_fewest_points;
    o.sky_visibility_margin_px = ours.sky_visibility_margin_px;
    o.sky_visibility_column = ours.sky_visibility_column;
    o.sky_lift_max_deg = ours.sky_lift_max_deg;
    o.sky_above_surface = ours.sky_above_surface;
    o.sweep_empty_windows = ours.sweep_empty_windows;
    o.sweep_baseline_m = ours.sweep_baseline_m;
    o.plane_fit_min_points = ours.plane_fit_min_points;
    o.neighbour_depth_min = ours.neighbour_depth_min;
    o.neighbour_bracket_reach = ours.neighbour_bracket_reach;
    o.ground_fallback = ours.ground_fallback;
    o.ground_max_source_distance_m = ours.ground_max_source_distance_m;
    o.ground_under_planes = ours.ground_under_planes;
    o.second_source_candidates = ours.second_source_candidates;
    return;
  }
  o.source_choice = SourceChoice::kNearest;
  o.window_depth = WindowDepth::kMean;
  o.line_of_sight_candidates = 0;
  o.line_of_sight_fewest = false;
  o.line_of_sight_nearest = 0;
  o.occluded_ground_nearby = false;
  o.ground_source_nearest = false;  // the nearest rule makes it moot
  o.angle_source_reach = 0;
  o.sky_from_nearest_panorama = false;
  o.sky_visibility_candidates = 0;
  o.sky_fewest_points = false;
  o.sky_visibility_margin_px = 0;
  o.sky_visibility_column = false;
  o.sky_lift_max_deg = 0;
  o.sky_above_surface = false;
  o.sweep_empty_windows = false;
  o.plane_fit_min_points = 0;
  o.neighbour_depth_min = 0;
  o.neighbour_bracket_reach = 0;
  o.ground_fallback = false;
  o.ground_under_planes = false;
  o.second_source_candidates = 0;
}

void ScalingOptions::Check() const {
  CheckOption(camera.model() == CameraModel::kPinhole && !camera.HasDistortion(), "camera",
              "must be a pinhole camera without distortion");
  CheckOption(std::int64_t{camera.width()} * camera.height() <= kMaxImagePixels, "camera",
              "must have at most 33554432 pixels (8192x4096)");
  CheckFinite(nominal_depth_m, "nominal_depth_m");
  CheckOption(nominal_depth_m > 0, "nominal_depth_m", "must be positive");
  CheckFinite(max_scale, "max_scale");
  CheckOption(max_scale >= 1, "max_scale", "must be at least 1");
}

SourceChoice SourceChoiceFromName(const std::string& name) {
  if (name == "nearest") return SourceChoice::kNearest;
  if (name == "angle") return SourceChoice::kAngle;
  throw InputError("unknown source choice '" + name + "' (nearest or angle)");
}

nlohmann::json SynthesisOptionsToJson(const SynthesisOptions& o) {
  return {{"window_px", o.window_px},
          {"window_depth", o.window_depth == WindowDepth::kMean ? "mean" : "front_surface"},
          {"source_choice", o.source_choice == SourceChoice::kNearest ? "nearest" : "angle"},
          {"line_of_sight_candidates", o.line_of_sight_candidates},
          {"line_of_sight_fewest", o.line_of_sight_fewest},
          {"line_of_sight_nearest", o.line_of_sight_nearest},
          {"line_of_sight_view_points", o.line_of_sight_view_points},
          {"occluded_ground_nearby", o.occluded_ground_nearby},
          {"ground_source_nearest", o.ground_source_nearest},
          {"angle_source_reach", o.angle_source_reach},
          {"sky_from_nearest_panorama", o.sky_from_nearest_panorama},
          {"sky_visibility_candidates", o.sky_visibility_candidates},
          {"sky_fewest_points", o.sky_fewest_points},
          {"sky_visibility_margin_px", o.sky_visibility_margin_px},
          {"sky_visibility_column", o.sky_visibility_column},
          {"sky_lift_max_deg", o.sky_lift_max_deg},
          {"sky_above_surface", o.sky_above_surface},
          {"sweep_empty_windows", o.sweep_empty_windows},
          {"sweep_baseline_m", o.sweep_baseline_m},
          {"plane_fit_min_points", o.plane_fit_min_points},
          {"neighbour_depth_min", o.neighbour_depth_min},
          {"neighbour_bracket_reach", o.neighbour_bracket_reach},
          {"ground_fallback", o.ground_fallback},
          {"ground_max_source_distance_m", o.ground_max_source_distance_m},
          {"ground_under_planes", o.ground_under_planes},
          {"second_source_candidates", o.second_source_candidates}};
}

}  // namespace viewseq

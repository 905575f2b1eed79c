#pragma once

#include <limits>

#include "engine/geometry/camera.h"

namespace viewseq {

// Which keyframe a window with a plane patch is mapped from, among those that see it.
enum class SourceChoice {
  kNearest,  // the keyframe nearest to the patch (the paper)
  kAngle,    // the keyframe whose ray to the patch is closest in direction to the new view's
};

// Options of the window-wise homography synthesis (the paper's Sec. IV-B).
struct SynthesisOptions {
  // The new view: a pinhole camera without distortion (default 640x480, 70 degrees
  // horizontal field of view).
  Camera camera = Camera::PinholeFromHfov(640, 480, 70.0);
  // Window edge in pixels; windows tile the image from the top-left corner (the last row and
  // column may be narrower).
  int window_px = 32;
  // Depth range along the new view's optical axis of the points that count for a window.
  double near_m = 0.5;
  double far_m = 200.0;
  // A window needs at least this many points for a plane; fewer is treated as empty (sky).
  int min_points_per_window = 1;
  // Maximum angle between the new view's viewing direction and that of the keyframe used for
  // windows without points (the paper's 5 degrees).
  double sky_max_angle_deg = 5.0;
  // Bucket edge of the point index in metres; 0 takes the map's `bucket_size_m`.
  double bucket_size_m = 0.0;
  // Step in pixels of the exact source-coordinate grid inside a window for keyframes whose
  // sampling is not a plain homography (equirectangular or distorted); source coordinates
  // between grid nodes are interpolated bilinearly. 1 computes every pixel exactly.
  int mapping_grid_px = 8;
  // Colour of unfilled pixels (BGR).
  int unfilled_gray = 0;
  SourceChoice source_choice = SourceChoice::kAngle;
  // Windows without points above the horizon (world z up) are copied, rotation only, from
  // the equirectangular keyframe nearest to the viewpoint (a panorama sees every direction)
  // instead of the nearest keyframe whose own axis is within sky_max_angle_deg.
  bool sky_from_nearest_panorama = true;
  // With sky_from_nearest_panorama: the panorama must also see that direction free of map
  // points. Among the sky_visibility_candidates panoramas nearest to the viewpoint, the
  // nearest one whose pyramid through the window's corner directions (from its own centre,
  // near_m to far_m) holds no map point is used; if none does, the nearest. A window without
  // points tells that the map sees nothing in that direction from the new viewpoint; a
  // panorama that sees points there shows an object (a wall, a crown beside the road) the new
  // view does not have. 0 turns the check off.
  int sky_visibility_candidates = 0;
  // Windows without points whose four corner rays all meet the ground plane within far_m are
  // mapped through that plane (the nearest keyframe that sees the patch) instead of by the
  // rotation-only rule, which would paste the ground seen from a distant keyframe. The plane
  // is z = ground_height_m in the map; NaN takes it from the map: the median keyframe height
  // minus the camera height recorded by visual odometry (map provenance), and no ground
  // plane for maps without one (posed images).
  bool ground_fallback = false;
  double ground_height_m = std::numeric_limits<double>::quiet_NaN();
  // The ground patch is used only when a keyframe within this distance of it sees it whole:
  // farther keyframes see it at a grazing angle, often behind hedges and kerbs.
  double ground_max_source_distance_m = 10.0;

  // Throws OptionsError naming the field.
  void Check() const;
};

// Options of the scaling baseline.
struct ScalingOptions {
  Camera camera = Camera::PinholeFromHfov(640, 480, 70.0);
  // Nominal scene depth in metres: moving forward by d along the view direction scales the
  // source view about its centre by nominal_depth_m / (nominal_depth_m - d).
  double nominal_depth_m = 20.0;
  // The scale factor is clamped to [1 / max_scale, max_scale].
  double max_scale = 4.0;
  // Window grid of the records (and of label agreement), and the exact-mapping grid step as
  // in SynthesisOptions.
  int window_px = 32;
  int mapping_grid_px = 8;

  void Check() const;
};

}  // namespace viewseq

#pragma once

#include <functional>

#include "engine/core/progress.h"
#include "engine/io/dataset.h"
#include "engine/mapping/feature_tracker.h"
#include "engine/mapping/flow_points.h"
#include "engine/mapping/map.h"
#include "engine/mapping/mapping_report.h"
#include "engine/mapping/relative_pose.h"

namespace viewseq {

// Options of map building from an image sequence (the paper's Sec. III).
struct MappingOptions {
  TrackerOptions tracker;
  RelativePoseOptions relative_pose;
  // Thresholds in pixels, converted to angles through the camera's resolution (they override
  // relative_pose.ransac_threshold_deg and max_reprojection_deg when positive).
  double ransac_threshold_px = 0.5;
  double max_reprojection_px = 1.5;
  // A frame pair whose median parallax (after removing the rotation) is below this many
  // pixels has no usable baseline: pure rotation, translation not observable. Without
  // odometry it is tested before the relative pose on the median flow of all tracked
  // features after the best rotation between the frames: below it, the camera stands or only
  // rotates, its position is kept and only the rotation is estimated (one warning per
  // stretch of such frames).
  double min_motion_parallax_px = 0.3;
  // Each frame's pose is estimated against a reference frame up to this many frames back
  // (a longer baseline separates rotation from translation better, and errors chain fewer
  // times); 1 = frame to frame.
  int pose_reference_frames = 4;
  // Visual rotation is refused, and odometry used for rotation too, when it differs from the
  // odometry's rotation (yaw change) by more than this.
  double max_rotation_disagreement_deg = 2.0;
  // Steps shorter than this (odometry distance) count as standing still: the frame is
  // skipped for pose estimation (warning) and the vehicle pose is kept.
  double min_step_m = 0.02;
  // Without odometry: translation length per frame pair (0 = unit length, up to scale).
  double user_scale_m = 0;
  // Without odometry: the scale from the user's measurement that the camera centres of
  // dataset frames `frame_a` and `frame_b` are `metres` apart (`--scale-from "A B M"`); the
  // trajectory and points are scaled about the first camera after tracking. Unused when
  // frame_a < 0.
  struct ScaleFrom {
    int frame_a = -1, frame_b = -1;
    double metres = 0;
  } scale_from;
  // Camera centre height above the ground (odometry is planar; the map's z is up).
  double camera_height_m = 1.2;
  // With (planar) wheel odometry the vehicle drives on the ground: every pose is kept at
  // camera_height_m without roll or pitch, its heading and the horizontal direction of its
  // step from vision, the step length from odometry. Without it, the small pitch bias of
  // monocular forward motion lets the map climb (full campus route: camera 2.7 m above its
  // true height and 1.5 degrees of pitch after 150 m). Ignored without odometry.
  bool planar_motion = true;
  // Triangulation: features tracked over at least this many consecutive frames, from the
  // first and last frame of the track. 3 gives about twice the points of 5 at a slightly
  // larger point error (docs/modules/mapping.md); the generated views localise better with
  // them (docs/modules/study.md).
  int min_track_length = 3;
  // Refine each two-view point on all rays of its track (least squares).
  bool refine_points_with_all_observations = true;
  double min_parallax_deg = 2.0;      // at the point, between the two rays
  double max_reprojection_deg = 0.3;  // angular residual in every frame of the track
  double max_point_distance_m = 80;   // from the nearer of the two cameras
  // Tracked points whose colour is a blue sky's (blue at least 30 above red and 10 above
  // green, at the track's first pixel) and that lie more than this far above the camera that
  // first saw them are dropped (0: kept). On the campus they are tracks on cloud edges and on
  // crown silhouettes against the sky, triangulated 5-15 m above the square where nothing
  // stands (docs/modules/mapping.md, "Sky-coloured points"); a blue object above the camera
  // is dropped with them, and grey or white skies are not recognised.
  double sky_coloured_min_rise_m = 1.8;
  double bucket_size_m = 2.0;  // written to the map for the synthesis index
  // Densify the map at the end with points from dense optical flow between keyframe pairs
  // (flow_points.h): the tracked points alone leave most windows of views away from the
  // acquisition road empty (docs/modules/study.md). The report's point error is that of the
  // tracked points; the flow points are reported apart.
  bool flow_points = true;
  FlowPointOptions flow;
  // Every n-th frame becomes a keyframe of the map (all frames are tracked).
  int keyframe_every = 1;
  // Use frames [first_frame, first_frame + max_frames) (0 = all).
  int first_frame = 0;
  int max_frames = 0;

  void Check() const;
};

// A live view of map building: `on_partial_map` is called on the mapping thread every
// `every_frames` frames with the map so far (the keyframes tracked so far and the points of
// the tracks that have ended). The final map is the function's result, not a call.
struct MappingObserver {
  std::function<void(const Map& partial)> on_partial_map;
  int every_frames = 25;
};

// Builds a map from a sequence: Harris/LK tracking, bearing-vector eight-point RANSAC per
// frame pair, scale from odometry (or unit/user scale without it), odometry fallback for
// rotation, triangulation of long tracks. Keyframes carry the estimated poses. Fills `report`
// (when given) including the figures against ground truth where the dataset has it.
// Throws InputError for unreadable images or odometry that does not match the frames,
// OptionsError on bad options, ComputationError when fewer than 2 frames can be used,
// CancelledError when cancelled.
Map BuildMapFromSequence(const Dataset& dataset, const MappingOptions& options,
                         const Progress& progress, MappingReport* report,
                         const MappingObserver& observer = {});

}  // namespace viewseq

// Densifying a map: points triangulated from dense optical flow between keyframe pairs at the
// map's own poses (the "points added by matching along keyframes").
#pragma once

#include <nlohmann/json.hpp>

#include "engine/core/progress.h"
#include "engine/mapping/map.h"

namespace viewseq {

// Options of AddFlowPoints. Pairs: every `pair_every`-th keyframe with the first later one at
// least `baseline_m` away (pairs of more than 3 x baseline_m are skipped), and with
// `long_baseline_m` likewise. In the first image of a pair a grid of pixels `grid_step_deg` apart
// (rows within `max_latitude_deg` of the horizon for panoramas) is followed by dense optical
// flow (OpenCV's DIS) into the second and back; a pixel whose round trip misses by more than
// `max_round_trip_px` is dropped. The two rays at the keyframes' poses are then triangulated
// (midpoint) and kept when they meet at `min_parallax_deg` or more, each ray within
// `max_ray_error_px` (in the image's angular resolution) of the point, and the point lies within
// `max_distance_m` of the first keyframe.
struct FlowPointOptions {
  int pair_every = 4;
  double baseline_m = 1.0;
  // A second pair from each start keyframe, with the first later one at least this far (0:
  // none): the parallax limit keeps a 1 m pair's points within about 19 m, so the far side
  // of an open square needs a longer one.
  double long_baseline_m = 0.0;
  double grid_step_deg = 5.625;  // 8 pixels of a 512-pixel-wide panorama, 16 of a 1024 one
  double max_round_trip_px = 1.0;
  double min_parallax_deg = 3.0;
  double max_ray_error_px = 1.0;
  double max_distance_m = 60.0;
  double max_latitude_deg = 45.0;

  // Throws OptionsError naming the field.
  void Check() const;
  nlohmann::json ToJson() const;
};

// What AddFlowPoints did.
struct FlowPointReport {
  int pairs = 0;
  int candidates = 0;  // grid pixels tried
  // Candidates dropped by the round trip, by too little parallax (or rays that do not meet in
  // front), by distance, and by the ray error.
  int round_trip_failed = 0, parallax_failed = 0, distance_failed = 0, ray_error_failed = 0;
  int points_added = 0;
  double seconds = 0;
  nlohmann::json ToJson() const;
};

// Appends the flow points of `map`'s keyframes (images read from their image_path) to
// map->points, in keyframe-pair order (deterministic for any thread count). Throws IoError
// naming an image that cannot be read, CancelledError when cancelled.
FlowPointReport AddFlowPoints(const FlowPointOptions& options, Map* map, const Progress& progress);

}  // namespace viewseq

#pragma once

#include "engine/core/progress.h"
#include "engine/io/dataset.h"
#include "engine/mapping/flow_points.h"
#include "engine/mapping/map.h"
#include "engine/mapping/mapping_report.h"
#include "engine/mapping/pair_front_end.h"

namespace viewseq {

// Options of map building from images with known poses (a Strecha scene).
struct PosedMapOptions {
  int max_features = 4000;           // SIFT features per image
  double ratio_test = 0.8;           // Lowe's ratio test on the two nearest neighbours
  int pair_window = 3;               // match each image with the next `pair_window` images
  double max_epipolar_px = 2.0;      // matches farther from the known epipolar line: dropped
  double max_reprojection_px = 2.0;  // points with a larger error in any observing image
  double min_parallax_deg = 2.0;
  int min_observations = 2;  // images that must see a point
  double bucket_size_m = 0.5;
  // The relative pose of neighbouring images from the images alone, reported against the
  // given poses (it does not change the map).
  PairFrontEndOptions front_end;
  // Then flow points (engine/mapping/flow_points.h) between each image and the next one at
  // least flow_baseline_of_spacing times the median distance between neighbouring images
  // away; `flow.baseline_m` is set from that. `viewseq map --posed --no-flow-points` turns
  // them off.
  bool flow_points = true;
  FlowPointOptions flow = [] {
    FlowPointOptions f;
    f.pair_every = 1;
    f.grid_step_deg = 0.25;
    return f;
  }();
  double flow_baseline_of_spacing = 0.5;

  void Check() const;
};

// The flow points of `options` added to a posed map (BuildPosedMap calls it when
// options.flow_points): returns what AddFlowPoints did, or an empty report for fewer than two
// keyframes at distinct positions.
FlowPointReport AddPosedMapFlowPoints(const PosedMapOptions& options, Map* map,
                                      const Progress& progress);

// Builds a map from posed images: SIFT matching between image pairs, epipolar filtering with
// the known poses, tracks merged across pairs, multi-view triangulation, reprojection filter.
// Keyframes take the dataset's poses. Fills `report` with the median reprojection error and
// the relative-pose errors of the pair front end (engine/mapping/pair_front_end.h) on
// neighbouring images against the given poses.
// Throws InputError when frames lack poses or images are unreadable, CancelledError when
// cancelled.
Map BuildPosedMap(const Dataset& dataset, const PosedMapOptions& options, const Progress& progress,
                  MappingReport* report);

}  // namespace viewseq

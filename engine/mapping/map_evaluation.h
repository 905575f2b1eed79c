#pragma once

#include <vector>

#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"
#include "engine/mapping/map.h"
#include "engine/mapping/mapping_report.h"

namespace viewseq {

// Compares an estimated trajectory with ground truth (same length, same order): SE3 (or
// Sim3 when `with_scale`) alignment by Umeyama on the positions, then ATE RMSE, rotation
// RMSE and end-of-run rotation drift per 100 m. Throws InputError on sizes below 3 or that
// differ.
TrajectoryFigures EvaluateTrajectory(const std::vector<Rigid3d>& estimated_world_from_cam,
                                     const std::vector<Rigid3d>& truth_world_from_cam,
                                     bool with_scale = false);

// Median error of map points against the rendered depth of the dataset's frames: each point
// is compared, in the keyframe nearest to it that sees it, with the true surface along the
// same ray (the point is first carried into the ground-truth frame by the alignment of the
// estimated trajectory). Fills point_error_* and points_evaluated of `report`. Points whose
// ray hits sky are counted as errors of 100 %.
void EvaluateMapPointsAgainstDepth(const Map& map, const Dataset& dataset, MappingReport* report);

}  // namespace viewseq

#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/synthesis/bucket_index.h"
#include "engine/synthesis/synthesis_options.h"

namespace viewseq::synthesis_detail {

// The ground plane n . X = d in a view's camera frame (n pointing away from the camera).
struct GroundInView {
  bool known = false;  // the map has a ground plane and the camera is above it
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0;
};

// What the map points say about each window of a view (row-major over the window grid):
// the first step of ViewSynthesizer::Generate.
struct WindowPlanes {
  std::vector<int> counts;  // map points projecting into the window
  // Depth of the window's fronto-parallel plane (the front surface or the mean of its points);
  // NaN below min_points_per_window.
  std::vector<double> plane_depth;
  // Depth an empty window takes from its neighbours (neighbour_depth_min,
  // neighbour_bracket_reach); NaN where none.
  std::vector<double> neighbour_depth;
  // A plane n . X = d fitted to the front points (plane_fit_min_points); distance NaN where
  // none.
  std::vector<Eigen::Vector3d> fitted_normal;
  std::vector<double> fitted_distance;
  // The front points lie on the ground plane (ground_under_planes): mapped through it.
  std::vector<char> front_on_ground;
  int points_in_view = 0;
};

// The windows' planes of the view of `camera` at the inverse of `cam_from_world`, from the
// points of `index` inside `frustum` (Frustum::ForView), by the options' depth rule, plane
// fits and neighbour rules. `ground` is used for front_on_ground when `planes_on_ground`.
WindowPlanes FindWindowPlanes(const BucketIndex& index, const SynthesisOptions& options,
                              const Frustum& frustum, const Rigid3d& cam_from_world,
                              const Camera& camera, const std::vector<cv::Rect>& rects,
                              const GroundInView& ground, bool planes_on_ground);

// A plane n . X = d (camera frame, n away from the camera) through `points` when they
// support one: at least `min_points`, spread over more than a line, residuals within 5 % of
// their depth, and not seen at a grazing angle along `ray`.
bool FitPlane(std::span<const Eigen::Vector3f> points, int min_points, const Eigen::Vector3d& ray,
              Eigen::Vector3d* normal, double* distance);

}  // namespace viewseq::synthesis_detail

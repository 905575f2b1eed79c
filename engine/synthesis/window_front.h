#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/synthesis/bucket_index.h"

namespace viewseq::synthesis_detail {

// The front-surface rule of ViewSynthesizer (WindowDepth::kFrontSurface) per window of a
// view, found from the index without sorting the windows' points.
struct FrontSurfaceSettings {
  double gap = 1.25;   // SynthesisOptions::front_surface_gap (> 1)
  int min_points = 1;  // SynthesisOptions::min_points_per_window
  // With check_ground: whether the front points lie on the ground plane n . X = d (camera
  // frame), as ViewSynthesizer decides it (3 of 4 within max(0.25 m, 3 % of their depth)).
  bool check_ground = false;
  Eigen::Vector3d ground_normal = Eigen::Vector3d::UnitZ();
  double ground_distance = 0;
  // Also keep every window's front group points (for the plane fit of plane_fit_min_points).
  bool keep_front_points = false;
};

struct WindowFronts {
  std::vector<int> counts;          // points per window (row-major over the window grid)
  std::vector<double> plane_depth;  // median depth of the front group; NaN below min_points
  std::vector<char> on_ground;      // front group on the ground (check_ground only)
  int points_in_view = 0;
  // keep_front_points: the front group's points (camera frame, float) of window w are
  // front_points[front_begin[w], front_begin[w + 1]), in no particular order; none for a window
  // below min_points.
  std::vector<Eigen::Vector3f> front_points;
  std::vector<int> front_begin;
};

// For the points inside `frustum` (Frustum::ForView of `camera` at the inverse of
// `cam_from_world`), binned into windows of `window_px` as ViewSynthesizer bins them (the
// camera-frame point as float, the window from its double projection): per window the point
// count and, when it is at least min_points, the depth of the front surface: the point depths
// (floats) sorted, split into groups where one exceeds the previous by more than `gap`, the
// first group holding at least a quarter of them (else all of them), and the median
// depths[begin + (end - begin) / 2] of the group. Exactly what sorting every window's depths
// gives (FrontSurfacesBySorting), but linear: the depths are counted into bins of a few
// mantissa bits (no group boundary can fall inside one), the boundaries come from the bins'
// minima and maxima, and the median from selecting within one bin.
void FrontSurfaces(const BucketIndex& index, const Frustum& frustum, const Rigid3d& cam_from_world,
                   const Camera& camera, int window_px, const FrontSurfaceSettings& settings,
                   WindowFronts* fronts);

// The reference: every point of index.Query(frustum) projected, each window's depths sorted.
void FrontSurfacesBySorting(const BucketIndex& index, const Frustum& frustum,
                            const Rigid3d& cam_from_world, const Camera& camera, int window_px,
                            const FrontSurfaceSettings& settings, WindowFronts* fronts);

// The front group [begin, end) of sorted depths (ViewSynthesizer's rule).
std::pair<std::size_t, std::size_t> FrontGroupOfSorted(const std::vector<float>& depths,
                                                       double gap);

}  // namespace viewseq::synthesis_detail

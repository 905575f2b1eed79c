#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "engine/core/progress.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {

// Options of the coverage prediction: how well a view can be generated at a place, from the
// map alone (no ground truth, no images).
struct ViewCoverageOptions {
  // Horizontal viewing directions tried per place, evenly spaced from heading 0 (east). With
  // the synthesizer's 70-degree camera, 6 cover the full circle.
  int headings = 6;
  // A window's plane patch counts fully when some keyframe sees it from a direction within
  // good_angle_deg of the new view's ray, and not at all from max_angle_deg on (linear in
  // between). The study's bands: the product stays near the actual views up to 3 m from the
  // acquisition road (rays to facades 15-25 m away within about 10 degrees) and loses half its
  // rate by 20-30 m (40-60 degrees).
  double good_angle_deg = 10.0;
  double max_angle_deg = 60.0;
  // The same for the ratio of the source's distance to the patch over the new view's: a
  // source farther away than the viewpoint is magnified (blurred), and whatever stands
  // between it and the patch is pasted. 1 up to good_distance_ratio, 0 from
  // max_distance_ratio on. From 30 m across the square, facades 10 m behind the viewpoint are
  // 40 m from the road (ratio 4).
  double good_distance_ratio = 1.25;
  double max_distance_ratio = 4.0;
  // A candidate keyframe is a source only when the prism of this half width around the
  // segment from the viewpoint to it (0.5 m from either end) holds fewer than
  // line_of_sight_block_points map points: from inside or behind a building the walls the
  // acquisition saw stand between (and from the square, the tree rows beside the road).
  // 0 points turns the check off.
  double line_of_sight_half_width_m = 0.5;
  int line_of_sight_block_points = 3;
  // The plane of a window is put at this quantile of its point depths (the synthesizer's
  // front surface takes the nearest group holding a quarter of the points).
  double depth_quantile = 0.25;
  // Source candidates: keyframe centres thinned to at least this spacing, then the
  // source_candidates nearest to the place.
  double keyframe_spacing_m = 1.0;
  int source_candidates = 48;
  // Viewpoint height (world z); NaN: the median keyframe height (the acquisition camera's).
  double height_m = std::numeric_limits<double>::quiet_NaN();

  // Throws OptionsError naming the field.
  void Check() const;
};

// The prediction at one place, averaged over the headings.
struct ViewCoverageSample {
  // The mean over windows of the window score (0 for a window without map points; for a
  // window with points the best, over the candidate keyframes in line of sight of the place
  // and in front of the window's plane, of the angle score (the angle between the new view's
  // ray to the window's patch and the keyframe's ray to it) times the distance-ratio score).
  // In [0, 1].
  double score = 0;
  double point_share = 0;  // share of windows with map points (min_points_per_window)
  // The best source's angle (degrees) and distance ratio, averaged over windows with points
  // that have a source (0 when none has).
  double source_angle_deg = 0;
  double source_distance_ratio = 0;
  int sources_in_sight = 0;  // candidate keyframes in line of sight of the place
};

// Predicts how well the window-wise synthesis works at places on the ground. Uses the
// synthesizer's own bucket index, camera, window size and depth range: the windows and points
// are the ones Generate would see. Immutable after construction; At is safe from many threads.
class ViewCoveragePredictor {
 public:
  // Keeps a reference to `synthesizer`, which must outlive the predictor. Throws
  // OptionsError for bad options.
  ViewCoveragePredictor(const ViewSynthesizer& synthesizer,
                        const ViewCoverageOptions& options = {});

  // The prediction for viewpoints at (x, y) on the ground, at the options' height.
  ViewCoverageSample At(const Eigen::Vector2d& point_on_ground) const;

  double height_m() const { return height_m_; }
  const ViewSynthesizer& synthesizer() const { return synthesizer_; }
  const ViewCoverageOptions& options() const { return options_; }

 private:
  const ViewSynthesizer& synthesizer_;
  ViewCoverageOptions options_;
  double height_m_ = 0;
  std::vector<Eigen::Vector3d> centres_;  // thinned keyframe centres
};

// Where the coverage grid is laid out.
struct CoverageGridOptions {
  double cell_m = 2.0;     // cell edge; raised when the grid would exceed max_cells
  double margin_m = 30.0;  // around the keyframes' bounding box
  int max_cells = 12000;
  // Throws OptionsError naming the field.
  void Check() const;
};

// The prediction on a grid over the ground, row-major, row 0 at the smallest y. Cell (c, r)
// is centred at origin + (c, r) * cell_m.
struct ViewCoverageGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell_m = 1;
  int cols = 0, rows = 0;
  double height_m = 0;
  std::vector<float> score, point_share, source_angle_deg;

  bool empty() const { return score.empty(); }
  // The score of the cell holding `point_on_ground`; NaN outside the grid.
  double ScoreAt(const Eigen::Vector2d& point_on_ground) const;
};

// Computes the grid over the predictor's keyframes (in parallel). Reports progress and stops
// with CancelledError through `progress`.
ViewCoverageGrid ComputeViewCoverageGrid(const ViewCoveragePredictor& predictor,
                                         const CoverageGridOptions& options,
                                         const Progress& progress = {});

// A stretch of a polyline whose cells score below a threshold or lie off the grid.
struct CoverageGap {
  Eigen::Vector2d begin = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();
  double lowest_score = 0;  // NaN when the stretch leaves the grid
};

// The stretches of `polyline` (sampled every half cell) where ScoreAt is below min_score or
// undefined, in order along it.
std::vector<CoverageGap> FindCoverageGaps(const ViewCoverageGrid& grid,
                                          const std::vector<Eigen::Vector2d>& polyline,
                                          double min_score);

}  // namespace viewseq

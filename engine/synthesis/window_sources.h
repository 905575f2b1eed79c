#pragma once

#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/mapping/map.h"
#include "engine/synthesis/bucket_index.h"
#include "engine/synthesis/synthesis_options.h"

namespace viewseq::synthesis_detail {

// Map points in a source's line of sight are counted up to this (line_of_sight_fewest).
constexpr int kLineOfSightCountLimit = 64;

struct KeyframeGeometry {
  Rigid3d cam_from_world;
  Eigen::Vector3d centre;
  Eigen::Vector3d forward;
};

// The keyframes' geometry and a grid of their centres on the ground plane (x, y), the same
// for every view of a synthesizer (built once, LayOutKeyframes). Keyframes of grid cell c are
// cell_keyframes[cell_begin[c] .. cell_begin[c + 1]); without a grid (keyframes scattered far
// apart) grid_cols is 0.
struct KeyframeLayout {
  std::vector<KeyframeGeometry> geometry;  // one per keyframe
  Eigen::Vector2d grid_origin = Eigen::Vector2d::Zero();
  double grid_cell_m = 1;
  int grid_cols = 0, grid_rows = 0;
  double grid_z_min = 0, grid_z_max = 0;  // of every keyframe centre
  std::vector<int> cell_begin, cell_keyframes;
};

KeyframeLayout LayOutKeyframes(const std::vector<Keyframe>& keyframes);

// The keyframes as one new view sees them: the second step of ViewSynthesizer::Generate.
struct KeyframesAroundView {
  const KeyframeLayout* layout = nullptr;
  std::span<const KeyframeGeometry> geometry;  // the layout's, one per keyframe
  Eigen::Vector3d forward;                     // the new view's forward axis (world)
  // The 5-degree rule's keyframe for windows without points: the nearest of those looking
  // within sky_max_angle_deg of the view, or, with none (sky_within_limit false), the one
  // closest in direction.
  int sky_keyframe = -1;
  bool sky_within_limit = false;
  // sky_from_nearest_panorama: the panorama nearest to the viewpoint (-1: off or none), and
  // the sky_visibility_candidates nearest panoramas, nearest first.
  int nearest_panorama = -1;
  std::vector<int> panoramas_by_distance;
};

// The grid cells of `layout` that may hold keyframe centres within `radius` of `point`, or
// false when the ball covers more cells than there are keyframes (then scanning them all is
// cheaper).
bool GridCellsWithin(const KeyframeLayout& layout, const Eigen::Vector3d& point, double radius,
                     std::vector<int>* cells);

KeyframesAroundView FindKeyframesAroundView(const std::vector<Keyframe>& keyframes,
                                            const KeyframeLayout& layout,
                                            const SynthesisOptions& options,
                                            const Rigid3d& world_from_cam);

// The source of an empty window above the horizon (sky_from_nearest_panorama): the nearest
// candidate panorama that sees the window's directions (its column with
// sky_visibility_column) free of map points; with none, the nearest panorama's directions
// turned upwards by `lift` (sky_lift_max_deg, lift_deg > 0), or the fewest points'
// (sky_fewest_points), or the nearest panorama. With `surface_top` (sky_above_surface: the
// world point at the top edge of the nearest surface the view sees below the window in its
// column), only panoramas whose ray along the window's lowest direction `lowest_ray` (world)
// passes above that point count as seeing the directions free.
struct SkySource {
  int keyframe = -1;
  double lift_deg = 0;
  Eigen::Quaterniond lift = Eigen::Quaterniond::Identity();  // world frame
};
SkySource ChooseSkyPanorama(const BucketIndex& index, const SynthesisOptions& options,
                            const KeyframesAroundView& around, const Camera& camera,
                            const Rigid3d& world_from_cam, const cv::Rect& window,
                            const Eigen::Vector3d& centre_ray,
                            const Eigen::Vector3d* surface_top = nullptr,
                            const Eigen::Vector3d& lowest_ray = Eigen::Vector3d::Zero());

// Whether the ray from `centre` along `direction` (world, z up) passes above `top` where it
// reaches it horizontally (true when `top` is not ahead of `centre` along the direction).
bool RayPassesAbove(const Eigen::Vector3d& centre, const Eigen::Vector3d& direction,
                    const Eigen::Vector3d& top);

// A window's patch on its plane n . X = d (new camera frame): the four corner rays and the
// centre ray cut by it, in the world frame.
struct WindowPatch {
  Eigen::Vector3d in_world[5];
  Eigen::Vector3d normal;
  double distance = 0;
};

struct ChosenSource {
  int keyframe = -1;  // -1: no keyframe sees the patch
  bool whole = true;  // the keyframe sees all of the patch, not only its centre
  // Map points in the keyframe's line of sight to the patch (line_of_sight_candidates), at
  // most kLineOfSightCountLimit; -1 when not checked.
  int line_of_sight_points = -1;
  double distance_squared = 0;  // from the keyframe's centre to the patch centre, m^2
};

// The third step: the source keyframe of each window's patch, by the options' source rule
// (angle at the patch within angle_source_reach, or distance) with the line-of-sight search.
// The search runs first among the keyframes within the rule's reach of the patch, which rank
// before all others, and over all keyframes only when it runs out of those: the same choice,
// at a cost that grows with the keyframes near the patch rather than with the map's. Keeps
// its buffers between calls; one per thread.
class SourceChooser {
 public:
  SourceChooser(const BucketIndex& index, const SynthesisOptions& options,
                const std::vector<Keyframe>& keyframes, const KeyframesAroundView& around,
                const Rigid3d& world_from_cam);

  // `by_distance`: rank by distance to the patch whatever the source rule.
  ChosenSource Choose(const WindowPatch& patch, bool by_distance);

 private:
  // Keyframe k is on this camera's side of the plane and sees the patch (all of it).
  bool Sees(const WindowPatch& patch, int k, bool whole) const;
  // Map points in the pyramid from keyframe k's centre to the patch, counted up to limit, less
  // those inside the new view's own pyramid to the patch (unless line_of_sight_view_points).
  // Counted once per patch, keyframe and limit (a search run again in a wider ball asks
  // again).
  int PointsInTheWay(const WindowPatch& patch, int k, int limit);
  int CountPointsInTheWay(const WindowPatch& patch, int k, int limit) const;
  // Keyframes in order of a key (then of index), found as far as they are read: the grid
  // cells of the ball (or, without one, all keyframes as one cell) in order of a lower bound
  // of the key, each cell's keyframes scored once the bound is reached.
  struct Ranking {
    bool by_distance = false;  // key: squared distance to the patch, else the rule's score
    // Cells not yet scored, a min-heap of (lower bound, cell; -1: every keyframe).
    std::vector<std::pair<double, int>> cells;
    std::vector<std::pair<double, int>> heap;  // scored, not yet in order (a min-heap)
    std::vector<int> order;
  };
  void StartRanking(Ranking* ranking, bool by_distance) const;
  // The i-th keyframe of the ranking, or -1 past its end.
  int At(Ranking* ranking, std::size_t i);
  // The key of keyframe k for the current patch (its squared distance kept in distance2_).
  double Key(int k, bool by_distance);
  // A lower bound of the key over the keyframes of grid cell c.
  double CellBound(int c, bool by_distance) const;
  // The choice for the current patch among the ball's keyframes (with_ball_) or all; sets
  // `*exhausted` when a search ran out of keyframes before it ended by its own rule (then a
  // larger set could choose differently).
  ChosenSource ChooseAmong(const WindowPatch& patch, bool by_distance, bool* exhausted);
  // line_of_sight_candidates: the first keyframe by the rule that sees the whole patch with
  // nothing in front of it (or the fewest points in the way), then the nearest ones.
  void ChooseClearLineOfSight(const WindowPatch& patch, ChosenSource* chosen, bool* exhausted);

  const BucketIndex& index_;
  const SynthesisOptions& options_;
  const std::vector<Keyframe>& keyframes_;
  const KeyframesAroundView& around_;
  Rigid3d world_from_cam_, cam_from_world_;
  std::vector<double> distance2_;
  // The current patch: its centre, the view's ray to it, the angle rule's reach, and the
  // ball's radius and grid cells (with_ball_).
  Eigen::Vector3d patch_centre_ = Eigen::Vector3d::Zero(), view_ray_ = Eigen::Vector3d::Zero();
  double reach_ = 0, ball_radius_ = 0;
  bool with_ball_ = false;
  std::vector<int> ball_cells_;
  struct LineOfSightCount {
    int keyframe, limit, count;
  };
  std::vector<LineOfSightCount> in_the_way_;  // of the current patch
  Ranking by_score_, by_distance_;
};

}  // namespace viewseq::synthesis_detail

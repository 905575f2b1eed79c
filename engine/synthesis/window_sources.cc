#include "engine/synthesis/window_sources.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "engine/core/options.h"

namespace viewseq::synthesis_detail {

namespace {

// sky_fewest_points: counting the points a panorama sees in a window's directions stops here.
constexpr int kSkyPointCap = 256;
// sky_lift_max_deg: the directions are turned upwards in steps of this.
constexpr double kSkyLiftStepDeg = 5.0;
// sky_visibility_column: the column checked above an empty window reaches this elevation.
constexpr double kSkyColumnTopDeg = 80.0;
// Edge of the cells of the keyframe grid (KeyframesAroundView), metres.
constexpr double kKeyframeCellM = 8.0;

// The pyramid from `apex` through the quadrilateral `corners` (in order), from `near_m`
// beyond the apex up to `far_m` along the direction to `centre`.
Frustum PyramidTo(const Eigen::Vector3d& apex, const Eigen::Vector3d* corners,
                  const Eigen::Vector3d& centre, double near_m, double far_m) {
  Frustum f;
  const Eigen::Vector3d axis = (centre - apex).normalized();
  for (int c = 0; c < 4; ++c) {
    Eigen::Vector3d n = (corners[c] - apex).cross(corners[(c + 1) % 4] - apex);
    if (n.dot(centre - apex) < 0) n = -n;
    f.planes.push_back(Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(apex)));
  }
  f.planes.push_back(Eigen::Vector4d(axis.x(), axis.y(), axis.z(), -axis.dot(apex) - near_m));
  f.planes.push_back(Eigen::Vector4d(-axis.x(), -axis.y(), -axis.z(), axis.dot(apex) + far_m));
  // When every corner ray runs forwards along the axis and lies inside the four side planes
  // (the quadrilateral is convex as the apex sees it), the volume is the hull of its eight
  // vertices, the rays cut at near_m and far_m along the axis; their box, widened against
  // rounding, lets the index's walks drop boxes far from the pyramid without its planes. A
  // degenerate patch (an apex almost on it) gets no box.
  for (int p = 0; p < 4; ++p) {
    const Eigen::Vector3d n = f.planes[static_cast<std::size_t>(p)].head<3>();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d ray = corners[c] - apex;
      if (n.dot(ray) < -1e-9 * n.norm() * ray.norm()) return f;
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d ray = corners[c] - apex;
    const double along = ray.dot(axis);
    if (!(along > 1e-6 * ray.norm())) return f;
    for (const double depth : {near_m, far_m}) {
      const Eigen::Vector3d vertex = apex + ray * (depth / along);
      lo = lo.cwiseMin(vertex);
      hi = hi.cwiseMax(vertex);
    }
  }
  const Eigen::Vector3d margin =
      Eigen::Vector3d::Constant(1e-6 * (1.0 + lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff()));
  f.has_bounds = true;
  f.bounds_min = lo - margin;
  f.bounds_max = hi + margin;
  return f;
}

// The grid of a layout over the keyframe centres of layout->geometry.
void BuildKeyframeGrid(KeyframeLayout* layout) {
  const std::size_t count = layout->geometry.size();
  if (count == 0) return;
  Eigen::Vector3d lo = layout->geometry[0].centre, hi = lo;
  for (const KeyframeGeometry& g : layout->geometry) {
    lo = lo.cwiseMin(g.centre);
    hi = hi.cwiseMax(g.centre);
  }
  layout->grid_z_min = lo.z();
  layout->grid_z_max = hi.z();
  layout->grid_origin = lo.head<2>();
  layout->grid_cell_m = kKeyframeCellM;
  layout->grid_cols = static_cast<int>((hi.x() - lo.x()) / kKeyframeCellM) + 1;
  layout->grid_rows = static_cast<int>((hi.y() - lo.y()) / kKeyframeCellM) + 1;
  const std::size_t cells = static_cast<std::size_t>(layout->grid_cols) * layout->grid_rows;
  if (cells > 4 * count + 1024) {  // scattered far apart: no grid, the balls scan them all
    layout->grid_cols = layout->grid_rows = 0;
    return;
  }
  std::vector<int> cell_of(count);
  layout->cell_begin.assign(cells + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d at =
        (layout->geometry[k].centre.head<2>() - layout->grid_origin) / kKeyframeCellM;
    const int col = std::min(layout->grid_cols - 1, static_cast<int>(at.x()));
    const int row = std::min(layout->grid_rows - 1, static_cast<int>(at.y()));
    cell_of[k] = row * layout->grid_cols + col;
    ++layout->cell_begin[static_cast<std::size_t>(cell_of[k]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) layout->cell_begin[c + 1] += layout->cell_begin[c];
  layout->cell_keyframes.resize(count);
  std::vector<int> next(layout->cell_begin.begin(), layout->cell_begin.end() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    layout->cell_keyframes[static_cast<std::size_t>(next[static_cast<std::size_t>(cell_of[k])]++)] =
        static_cast<int>(k);
  }
}

}  // namespace

bool GridCellsWithin(const KeyframeLayout& layout, const Eigen::Vector3d& point, double radius,
                     std::vector<int>* cells) {
  if (layout.grid_cols == 0 || !(radius < 1e7)) return false;
  const double cell = layout.grid_cell_m;
  // The cells of the ball's box, widened against rounding (keyframes are tested exactly).
  const double widened = radius * (1 + 1e-9) + 1e-9;
  const auto first = [&](double v, double origin) {
    return static_cast<int>(std::floor((v - widened - origin) / cell));
  };
  const auto last = [&](double v, double origin) {
    return static_cast<int>(std::floor((v + widened - origin) / cell));
  };
  const int c0 = std::max(0, first(point.x(), layout.grid_origin.x()));
  const int c1 = std::min(layout.grid_cols - 1, last(point.x(), layout.grid_origin.x()));
  const int r0 = std::max(0, first(point.y(), layout.grid_origin.y()));
  const int r1 = std::min(layout.grid_rows - 1, last(point.y(), layout.grid_origin.y()));
  cells->clear();
  if (c0 > c1 || r0 > r1) return true;
  const std::size_t covered = static_cast<std::size_t>(c1 - c0 + 1) * (r1 - r0 + 1);
  if (covered > layout.geometry.size()) return false;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const int index = r * layout.grid_cols + c;
      if (layout.cell_begin[static_cast<std::size_t>(index)] <
          layout.cell_begin[static_cast<std::size_t>(index) + 1]) {
        cells->push_back(index);
      }
    }
  }
  return true;
}

bool RayPassesAbove(const Eigen::Vector3d& centre, const Eigen::Vector3d& direction,
                    const Eigen::Vector3d& top) {
  const double horizontal = direction.head<2>().norm();
  if (horizontal < 1e-9) return direction.z() > 0;
  const Eigen::Vector2d along = direction.head<2>() / horizontal;
  const double reach = (top - centre).head<2>().dot(along);
  if (reach <= 0) return true;
  return centre.z() + reach * direction.z() / horizontal >= top.z();
}

KeyframeLayout LayOutKeyframes(const std::vector<Keyframe>& keyframes) {
  KeyframeLayout layout;
  layout.geometry.resize(keyframes.size());
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const Rigid3d& world_from_kf = keyframes[k].world_from_cam;
    KeyframeGeometry& g = layout.geometry[k];
    g.cam_from_world = world_from_kf.Inverse();
    g.centre = world_from_kf.translation;
    g.forward = world_from_kf.rotation * Eigen::Vector3d::UnitZ();
  }
  BuildKeyframeGrid(&layout);
  return layout;
}

KeyframesAroundView FindKeyframesAroundView(const std::vector<Keyframe>& keyframes,
                                            const KeyframeLayout& layout,
                                            const SynthesisOptions& options,
                                            const Rigid3d& world_from_cam) {
  KeyframesAroundView around;
  const std::size_t keyframe_count = keyframes.size();
  around.layout = &layout;
  around.geometry = layout.geometry;
  around.forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  int closest_direction = -1;
  double sky_distance = std::numeric_limits<double>::infinity();
  double closest_angle = std::numeric_limits<double>::infinity();
  const double max_angle = DegToRad(options.sky_max_angle_deg);
  // The angle is needed only where the cosine could make it the closest so far or within the
  // limit (acos never increases with its argument; the limit's cosine taken with a margin).
  double closest_cos = -std::numeric_limits<double>::infinity();
  const double limit_cos = std::cos(max_angle) - 1e-9;
  for (std::size_t k = 0; k < keyframe_count; ++k) {
    const KeyframeGeometry& g = around.geometry[k];
    const double cos_angle = std::clamp(g.forward.dot(around.forward), -1.0, 1.0);
    if (cos_angle < closest_cos && cos_angle < limit_cos) continue;
    const double angle = std::acos(cos_angle);
    if (angle < closest_angle) {
      closest_angle = angle;
      closest_cos = cos_angle;
      closest_direction = static_cast<int>(k);
    }
    // Among the keyframes within the angle limit, the nearest: sky is at infinity, but a
    // window without points may also hold distant objects, which the nearest image shows best.
    const double distance = (g.centre - world_from_cam.translation).norm();
    if (angle <= max_angle && distance < sky_distance) {
      sky_distance = distance;
      around.sky_keyframe = static_cast<int>(k);
    }
  }
  around.sky_within_limit = around.sky_keyframe >= 0;
  if (!around.sky_within_limit) around.sky_keyframe = closest_direction;
  if (!options.sky_from_nearest_panorama) return around;

  // The panorama nearest to the viewpoint: it looks in every direction.
  double panorama_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < keyframe_count; ++k) {
    if (keyframes[k].camera.model() != CameraModel::kEquirectangular) continue;
    const double distance = (around.geometry[k].centre - world_from_cam.translation).norm();
    if (distance < panorama_distance) {
      panorama_distance = distance;
      around.nearest_panorama = static_cast<int>(k);
    }
  }
  // The panoramas nearest to the viewpoint, nearest first, for the visibility check.
  if (around.nearest_panorama >= 0 && options.sky_visibility_candidates > 0) {
    std::vector<std::pair<double, int>> by_distance;
    for (std::size_t k = 0; k < keyframe_count; ++k) {
      if (keyframes[k].camera.model() != CameraModel::kEquirectangular) continue;
      by_distance.push_back({(around.geometry[k].centre - world_from_cam.translation).squaredNorm(),
                             static_cast<int>(k)});
    }
    const std::size_t keep =
        std::min(by_distance.size(), static_cast<std::size_t>(options.sky_visibility_candidates));
    // (distance, index) pairs are all different: selecting then sorting the first ones gives
    // the order of sorting them all.
    std::nth_element(by_distance.begin(), by_distance.begin() + static_cast<long>(keep) - 1,
                     by_distance.end());
    std::sort(by_distance.begin(), by_distance.begin() + static_cast<long>(keep));
    for (std::size_t i = 0; i < keep; ++i) {
      around.panoramas_by_distance.push_back(by_distance[i].second);
    }
  }
  return around;
}

SkySource ChooseSkyPanorama(const BucketIndex& index, const SynthesisOptions& options,
                            const KeyframesAroundView& around, const Camera& camera,
                            const Rigid3d& world_from_cam, const cv::Rect& window,
                            const Eigen::Vector3d& centre_ray, const Eigen::Vector3d* surface_top,
                            const Eigen::Vector3d& lowest_ray) {
  const auto above_surface = [&](const Eigen::Vector3d& centre, const Eigen::Quaterniond& turn) {
    return surface_top == nullptr || RayPassesAbove(centre, turn * lowest_ray, *surface_top);
  };
  // The directions checked: the window widened by sky_visibility_margin_px on every side and,
  // with sky_visibility_column, up to kSkyColumnTopDeg above the horizon.
  const int margin = options.sky_visibility_margin_px;
  cv::Rect checked(window.x - margin, window.y - margin, window.width + 2 * margin,
                   window.height + 2 * margin);
  if (options.sky_visibility_column) {
    const int top =
        std::min(checked.y, static_cast<int>(std::floor(
                                camera.cy() - camera.fy() * std::tan(DegToRad(kSkyColumnTopDeg)))));
    checked = cv::Rect(checked.x, top, checked.width, checked.y + checked.height - top);
  }
  // The nearest candidate whose frustum of these directions, moved to its centre, holds no
  // map point; with sky_fewest_points and none free, the one that sees the fewest.
  SkySource sky;
  sky.keyframe = around.nearest_panorama;
  int fewest = options.sky_fewest_points ? kSkyPointCap : 1;
  bool free = false;
  for (int k : around.panoramas_by_distance) {
    if (!above_surface(around.geometry[k].centre, Eigen::Quaterniond::Identity())) continue;
    const Rigid3d at_panorama(world_from_cam.rotation, around.geometry[k].centre);
    const Frustum directions =
        Frustum::ForWindow(camera, at_panorama, checked, options.near_m, options.far_m);
    const int count = index.CountInside(directions, fewest);
    if (count == 0) {
      sky.keyframe = k;
      free = true;
      break;
    }
    if (count < fewest) {
      fewest = count;
      sky.keyframe = k;
    }
  }
  if (free || around.panoramas_by_distance.empty() || options.sky_lift_max_deg <= 0) return sky;
  // None free: the map sees nothing in these directions from the viewpoint, but every
  // candidate sees an object there (from the road, the buildings and crowns beside it rise
  // higher). The nearest panorama's directions turned upwards until they are free.
  sky.keyframe = around.nearest_panorama;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis =
      (world_from_cam.rotation * centre_ray).normalized().cross(up).normalized();
  // Over a surface the view sees below the window, the lift may go as far as the window's
  // centre direction reaching kSkyColumnTopDeg: a panorama close to a tall facade sees the
  // sky over it only high up.
  double max_lift = options.sky_lift_max_deg;
  if (surface_top != nullptr) {
    const Eigen::Vector3d d = (world_from_cam.rotation * centre_ray).normalized();
    const double elevation = RadToDeg(std::asin(std::clamp(d.z(), -1.0, 1.0)));
    max_lift = std::max(max_lift, kSkyColumnTopDeg - elevation);
  }
  for (double deg = kSkyLiftStepDeg; deg <= max_lift + 1e-9; deg += kSkyLiftStepDeg) {
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(DegToRad(deg), axis));
    const Rigid3d at_panorama(turn * world_from_cam.rotation, around.geometry[sky.keyframe].centre);
    const Frustum directions =
        Frustum::ForWindow(camera, at_panorama, checked, options.near_m, options.far_m);
    if (above_surface(at_panorama.translation, turn) && index.CountInside(directions, 1) == 0) {
      sky.lift_deg = deg;
      sky.lift = turn;
      break;
    }
  }
  return sky;
}

SourceChooser::SourceChooser(const BucketIndex& index, const SynthesisOptions& options,
                             const std::vector<Keyframe>& keyframes,
                             const KeyframesAroundView& around, const Rigid3d& world_from_cam)
    : index_(index),
      options_(options),
      keyframes_(keyframes),
      around_(around),
      world_from_cam_(world_from_cam),
      cam_from_world_(world_from_cam.Inverse()),
      distance2_(keyframes.size()) {}

bool SourceChooser::Sees(const WindowPatch& patch, int k, bool whole) const {
  const KeyframeGeometry& g = around_.geometry[k];
  const Eigen::Vector3d kf_in_new = cam_from_world_ * g.centre;
  if (patch.normal.dot(kf_in_new) >= patch.distance) return false;
  const Camera& kf_camera = keyframes_[k].camera;
  for (int c = whole ? 0 : 4; c < 5; ++c) {
    const auto pixel = kf_camera.Project(g.cam_from_world * patch.in_world[c]);
    if (!pixel || !kf_camera.IsInside(*pixel)) return false;
  }
  return true;
}

int SourceChooser::PointsInTheWay(const WindowPatch& patch, int k, int limit) {
  for (const LineOfSightCount& known : in_the_way_) {
    if (known.keyframe == k && known.limit == limit) return known.count;
  }
  const int count = CountPointsInTheWay(patch, k, limit);
  in_the_way_.push_back({k, limit, count});
  return count;
}

int SourceChooser::CountPointsInTheWay(const WindowPatch& patch, int k, int limit) const {
  const Eigen::Vector3d& centre = around_.geometry[k].centre;
  const double reach = (patch.in_world[4] - centre).norm();
  if (reach * options_.line_of_sight_fraction <= 0.5) return 0;
  const Frustum line = PyramidTo(centre, patch.in_world, patch.in_world[4], 0.5,
                                 options_.line_of_sight_fraction * reach);
  const Eigen::Vector3d& view_centre = world_from_cam_.translation;
  const double view_reach = (patch.in_world[4] - view_centre).norm();
  if (options_.line_of_sight_view_points || view_reach * options_.line_of_sight_fraction <= 0.5) {
    return index_.CountInside(line, limit);
  }
  // Points inside the new view's own pyramid to the patch are what the view itself sees in
  // front of it (the window's nearer points): not in the source's way.
  const Frustum own = PyramidTo(view_centre, patch.in_world, patch.in_world[4], 0.5,
                                options_.line_of_sight_fraction * view_reach);
  return std::min(limit, index_.CountInsideExcept(line, own, limit));
}

void SourceChooser::StartRanking(Ranking* ranking, bool by_distance) const {
  ranking->by_distance = by_distance;
  ranking->cells.clear();
  ranking->heap.clear();
  ranking->order.clear();
  if (!with_ball_) {
    ranking->cells.push_back({-std::numeric_limits<double>::infinity(), -1});
    return;
  }
  for (const int c : ball_cells_) ranking->cells.push_back({CellBound(c, by_distance), c});
  std::make_heap(ranking->cells.begin(), ranking->cells.end(),
                 std::greater<std::pair<double, int>>());
}

double SourceChooser::Key(int k, bool by_distance) {
  const Eigen::Vector3d& kf_centre = around_.geometry[static_cast<std::size_t>(k)].centre;
  const double d2 = (kf_centre - patch_centre_).squaredNorm();
  distance2_[static_cast<std::size_t>(k)] = d2;
  if (by_distance) return d2;
  if (reach_ > 0 && d2 > reach_ * reach_) return 2.0 + std::sqrt(d2);  // after all within
  // 1 - cos of the angle at the patch between this view's ray and the keyframe's.
  return 1.0 - view_ray_.dot((patch_centre_ - kf_centre).normalized());
}

double SourceChooser::CellBound(int c, bool by_distance) const {
  const double cell = around_.layout->grid_cell_m;
  const int col = c % around_.layout->grid_cols, row = c / around_.layout->grid_cols;
  const Eigen::Vector3d lo(around_.layout->grid_origin.x() + col * cell,
                           around_.layout->grid_origin.y() + row * cell,
                           around_.layout->grid_z_min);
  const Eigen::Vector3d hi(lo.x() + cell, lo.y() + cell, around_.layout->grid_z_max);
  // Kept below the exact bound, against the rounding of the keys.
  constexpr double kSlack = 1e-9;
  const Eigen::Vector3d gap =
      (lo - patch_centre_).cwiseMax(patch_centre_ - hi).cwiseMax(Eigen::Vector3d::Zero());
  if (by_distance) return gap.squaredNorm() * (1 - kSlack) - kSlack;
  // A box wholly beyond the reach holds keys of 2 + distance only.
  if (reach_ > 0 && gap.squaredNorm() > reach_ * reach_ * (1 + kSlack) + kSlack) {
    return (2.0 + std::sqrt(gap.squaredNorm())) * (1 - kSlack) - kSlack;
  }
  // The angle at the patch between the view's ray back to the viewpoint and any point of the
  // cell's box, at least that to the box's centre less the half-angle of its enclosing sphere.
  const Eigen::Vector3d to_centre = 0.5 * (lo + hi) - patch_centre_;
  const double distance = to_centre.norm(), radius = 0.5 * (hi - lo).norm();
  if (distance <= radius * (1 + kSlack) + kSlack) return -kSlack;
  // With A the angle to the centre and B the sphere's half-angle: 1 - cos(A - B), 0 when
  // A <= B.
  const double cos_a = std::clamp((-view_ray_).dot(to_centre) / distance, -1.0, 1.0);
  const double sin_b = std::min(1.0, radius / distance);
  const double cos_b = std::sqrt(1.0 - sin_b * sin_b);
  if (cos_a >= cos_b) return -kSlack;
  const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
  return (1.0 - (cos_a * cos_b + sin_a * sin_b)) * (1 - kSlack) - kSlack;
}

int SourceChooser::At(Ranking* ranking, std::size_t i) {
  // Min-heap by (key, index): the order of sorting by key with ties by index.
  const auto later = std::greater<std::pair<double, int>>();
  while (ranking->order.size() <= i) {
    const double next_bound = !ranking->cells.empty() ? ranking->cells.front().first
                                                      : std::numeric_limits<double>::infinity();
    // Every keyframe of a cell not yet scored has a key of at least that cell's bound.
    if (!ranking->heap.empty() && ranking->heap.front().first < next_bound) {
      std::pop_heap(ranking->heap.begin(), ranking->heap.end(), later);
      ranking->order.push_back(ranking->heap.back().second);
      ranking->heap.pop_back();
      continue;
    }
    if (!ranking->cells.empty()) {
      std::pop_heap(ranking->cells.begin(), ranking->cells.end(), later);
      const int c = ranking->cells.back().second;
      ranking->cells.pop_back();
      if (c < 0) {
        for (std::size_t k = 0; k < keyframes_.size(); ++k) {
          const int kf = static_cast<int>(k);
          ranking->heap.push_back({Key(kf, ranking->by_distance), kf});
        }
        std::make_heap(ranking->heap.begin(), ranking->heap.end(), later);
        continue;
      }
      const double radius2 = ball_radius_ * ball_radius_;
      for (int j = around_.layout->cell_begin[static_cast<std::size_t>(c)];
           j < around_.layout->cell_begin[static_cast<std::size_t>(c) + 1]; ++j) {
        const int kf = around_.layout->cell_keyframes[static_cast<std::size_t>(j)];
        const double key = Key(kf, ranking->by_distance);
        if (distance2_[static_cast<std::size_t>(kf)] > radius2) continue;  // outside the ball
        ranking->heap.push_back({key, kf});
        std::push_heap(ranking->heap.begin(), ranking->heap.end(), later);
      }
      continue;
    }
    if (ranking->heap.empty()) return -1;
    std::pop_heap(ranking->heap.begin(), ranking->heap.end(), later);
    ranking->order.push_back(ranking->heap.back().second);
    ranking->heap.pop_back();
  }
  return ranking->order[i];
}

void SourceChooser::ChooseClearLineOfSight(const WindowPatch& patch, ChosenSource* chosen,
                                           bool* exhausted) {
  int tried = 0;
  // Points in the way of the chosen candidate (without the fewest rule 1 means some).
  int fewest = options_.line_of_sight_fewest ? kLineOfSightCountLimit + 1 : 1;
  std::size_t i = 0;
  for (int k; (k = At(&by_score_, i)) >= 0; ++i) {
    if (tried >= options_.line_of_sight_candidates) break;
    if (!Sees(patch, k, true)) continue;
    if (chosen->keyframe < 0) chosen->keyframe = k;
    ++tried;
    const int in_the_way = PointsInTheWay(patch, k, options_.line_of_sight_fewest ? fewest : 1);
    if (in_the_way == 0) {
      chosen->keyframe = k;
      fewest = 0;
      break;
    }
    if (options_.line_of_sight_fewest && in_the_way < fewest) {
      chosen->keyframe = k;
      fewest = in_the_way;
    }
  }
  *exhausted |= fewest > 0 && tried < options_.line_of_sight_candidates;
  // line_of_sight_nearest: none of the rule's candidates is clear; the keyframes nearest to
  // the patch may see it from beside whatever stands in front of it along the ray.
  if (chosen->keyframe >= 0 && fewest > 0 && options_.line_of_sight_nearest > 0) {
    StartRanking(&by_distance_, true);
    int nearest_tried = 0;
    for (std::size_t j = 0;; ++j) {
      const int k = At(&by_distance_, j);
      if (k < 0) {
        *exhausted = true;
        break;
      }
      if (nearest_tried >= options_.line_of_sight_nearest) break;
      if (!Sees(patch, k, true)) continue;
      ++nearest_tried;
      const int in_the_way = PointsInTheWay(patch, k, fewest);
      if (in_the_way < fewest) {
        chosen->keyframe = k;
        fewest = in_the_way;
        if (fewest == 0) break;
      }
    }
  }
  if (chosen->keyframe >= 0) {
    chosen->line_of_sight_points = std::min(fewest, kLineOfSightCountLimit);
  }
}

ChosenSource SourceChooser::Choose(const WindowPatch& patch, bool by_distance) {
  patch_centre_ = patch.in_world[4];
  view_ray_ = (patch_centre_ - world_from_cam_.translation).normalized();
  reach_ = options_.angle_source_reach * (patch_centre_ - world_from_cam_.translation).norm();
  in_the_way_.clear();
  // A ball of keyframes is a prefix of both rankings (beyond the reach the angle rule ranks
  // by distance), so a search that does not run out of it decides; one that does is run
  // again in a ball four times as wide (the line-of-sight counts kept), and last over all.
  for (double radius = reach_;
       radius > 0 && GridCellsWithin(*around_.layout, patch_centre_, radius, &ball_cells_);
       radius *= 4) {
    with_ball_ = true;
    ball_radius_ = radius;
    bool exhausted = false;
    const ChosenSource chosen = ChooseAmong(patch, by_distance, &exhausted);
    if (!exhausted) return chosen;
  }
  with_ball_ = false;
  bool exhausted = false;
  return ChooseAmong(patch, by_distance, &exhausted);
}

ChosenSource SourceChooser::ChooseAmong(const WindowPatch& patch, bool by_distance,
                                        bool* exhausted) {
  StartRanking(&by_score_, by_distance);
  ChosenSource chosen;
  const int nearest = At(&by_score_, 0);
  if (nearest < 0) {  // an empty ball
    *exhausted = true;
    return chosen;
  }
  if (options_.line_of_sight_candidates > 0) ChooseClearLineOfSight(patch, &chosen, exhausted);
  if (chosen.keyframe < 0 && Sees(patch, nearest, true)) {
    chosen.keyframe = nearest;
  } else if (chosen.keyframe < 0) {
    // The first by the rule that sees the whole patch, else the first that sees its centre.
    for (const bool whole : {true, false}) {
      chosen.whole = whole;
      for (std::size_t i = 0;; ++i) {
        const int k = At(&by_score_, i);
        if (k < 0) break;
        if (Sees(patch, k, whole)) {
          chosen.keyframe = k;
          break;
        }
      }
      if (chosen.keyframe >= 0) break;
    }
    // Not found among them: a keyframe outside may see the patch.
    if (chosen.keyframe < 0 || !chosen.whole) *exhausted = true;
  }
  if (chosen.keyframe >= 0) {
    chosen.distance_squared =
        (around_.geometry[static_cast<std::size_t>(chosen.keyframe)].centre - patch_centre_)
            .squaredNorm();
  }
  return chosen;
}

}  // namespace viewseq::synthesis_detail

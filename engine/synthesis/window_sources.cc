#include "engine/synthesis/window_sources.h"

#include <algorithm>
#include <cmath>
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

}  // namespace

KeyframesAroundView FindKeyframesAroundView(const std::vector<Keyframe>& keyframes,
                                            const SynthesisOptions& options,
                                            const Rigid3d& world_from_cam) {
  KeyframesAroundView around;
  const std::size_t keyframe_count = keyframes.size();
  around.geometry.resize(keyframe_count);
  around.forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  int closest_direction = -1;
  double sky_distance = std::numeric_limits<double>::infinity();
  double closest_angle = std::numeric_limits<double>::infinity();
  const double max_angle = DegToRad(options.sky_max_angle_deg);
  for (std::size_t k = 0; k < keyframe_count; ++k) {
    const Rigid3d& world_from_kf = keyframes[k].world_from_cam;
    KeyframeGeometry& g = around.geometry[k];
    g.cam_from_world = world_from_kf.Inverse();
    g.centre = world_from_kf.translation;
    g.forward = world_from_kf.rotation * Eigen::Vector3d::UnitZ();
    const double angle = std::acos(std::clamp(g.forward.dot(around.forward), -1.0, 1.0));
    if (angle < closest_angle) {
      closest_angle = angle;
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
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<long>(keep),
                      by_distance.end());
    for (std::size_t i = 0; i < keep; ++i) {
      around.panoramas_by_distance.push_back(by_distance[i].second);
    }
  }
  return around;
}

SkySource ChooseSkyPanorama(const BucketIndex& index, const SynthesisOptions& options,
                            const KeyframesAroundView& around, const Camera& camera,
                            const Rigid3d& world_from_cam, const cv::Rect& window,
                            const Eigen::Vector3d& centre_ray) {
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
  for (double deg = kSkyLiftStepDeg; deg <= options.sky_lift_max_deg + 1e-9;
       deg += kSkyLiftStepDeg) {
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(DegToRad(deg), axis));
    const Rigid3d at_panorama(turn * world_from_cam.rotation, around.geometry[sky.keyframe].centre);
    const Frustum directions =
        Frustum::ForWindow(camera, at_panorama, checked, options.near_m, options.far_m);
    if (index.CountInside(directions, 1) == 0) {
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
      distance2_(keyframes.size()),
      score_(keyframes.size()) {}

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

int SourceChooser::PointsInTheWay(const WindowPatch& patch, int k, int limit) const {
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

void SourceChooser::SortByScore() {
  if (!order_.empty()) return;
  order_.resize(keyframes_.size());
  for (std::size_t k = 0; k < keyframes_.size(); ++k) order_[k] = static_cast<int>(k);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return score_[a] < score_[b]; });
}

void SourceChooser::ChooseClearLineOfSight(const WindowPatch& patch, ChosenSource* chosen) {
  SortByScore();
  int tried = 0;
  // Points in the way of the chosen candidate (without the fewest rule 1 means some).
  int fewest = options_.line_of_sight_fewest ? kLineOfSightCountLimit + 1 : 1;
  for (int k : order_) {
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
  // line_of_sight_nearest: none of the rule's candidates is clear; the keyframes nearest to
  // the patch may see it from beside whatever stands in front of it along the ray.
  if (chosen->keyframe >= 0 && fewest > 0 && options_.line_of_sight_nearest > 0) {
    nearest_order_.resize(keyframes_.size());
    for (std::size_t k = 0; k < keyframes_.size(); ++k) nearest_order_[k] = static_cast<int>(k);
    std::sort(nearest_order_.begin(), nearest_order_.end(),
              [&](int a, int b) { return distance2_[a] < distance2_[b]; });
    int nearest_tried = 0;
    for (int k : nearest_order_) {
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
  const Eigen::Vector3d& centre = patch.in_world[4];
  const Eigen::Vector3d view_ray = (centre - world_from_cam_.translation).normalized();
  const double reach = options_.angle_source_reach * (centre - world_from_cam_.translation).norm();
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    const Eigen::Vector3d& kf_centre = around_.geometry[k].centre;
    distance2_[k] = (kf_centre - centre).squaredNorm();
    if (by_distance) {
      score_[k] = distance2_[k];
    } else if (reach > 0 && distance2_[k] > reach * reach) {
      score_[k] = 2.0 + std::sqrt(distance2_[k]);  // after every keyframe within the reach
    } else {
      // 1 - cos of the angle at the patch between this view's ray and the keyframe's.
      score_[k] = 1.0 - view_ray.dot((centre - kf_centre).normalized());
    }
  }
  const int nearest =
      static_cast<int>(std::min_element(score_.begin(), score_.end()) - score_.begin());
  ChosenSource chosen;
  order_.clear();
  if (options_.line_of_sight_candidates > 0) ChooseClearLineOfSight(patch, &chosen);
  if (chosen.keyframe < 0 && Sees(patch, nearest, true)) {
    chosen.keyframe = nearest;
  } else if (chosen.keyframe < 0) {
    // The first by the rule that sees the whole patch, else the first that sees its centre.
    SortByScore();
    for (int k : order_) {
      if (Sees(patch, k, true)) {
        chosen.keyframe = k;
        break;
      }
    }
    if (chosen.keyframe < 0) {
      chosen.whole = false;
      for (int k : order_) {
        if (Sees(patch, k, false)) {
          chosen.keyframe = k;
          break;
        }
      }
    }
  }
  if (chosen.keyframe >= 0) chosen.distance_squared = distance2_[chosen.keyframe];
  return chosen;
}

}  // namespace viewseq::synthesis_detail

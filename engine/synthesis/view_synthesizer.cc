#include "engine/synthesis/view_synthesizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/synthesis/plane_sweep.h"
#include "engine/synthesis/second_source.h"
#include "engine/synthesis/window_planes.h"
#include "engine/synthesis/window_sampling.h"
#include "engine/synthesis/window_sources.h"

namespace viewseq {

using synthesis_detail::ComputeSamplePositions;
using synthesis_detail::FillFromOtherSources;
using synthesis_detail::ViewWarper;
using synthesis_detail::VirtualViewOf;
using synthesis_detail::WindowGrid;

const char* FillRuleName(FillRule rule) {
  switch (rule) {
    case FillRule::kHomography:
      return "homography";
    case FillRule::kSkyRotation:
      return "sky_rotation";
    case FillRule::kSkyRotationBeyond5Deg:
      return "sky_rotation_beyond_limit";
    case FillRule::kUnfilled:
      return "unfilled";
    case FillRule::kScaling:
      return "scaling";
    case FillRule::kNeighbourDepth:
      return "neighbour_depth";
    case FillRule::kPlaneOnGround:
      return "plane_on_ground";
    case FillRule::kSkyLifted:
      return "sky_lifted";
    case FillRule::kGroundNearby:
      return "ground_nearby";
    case FillRule::kSweptPlane:
      return "swept_plane";
  }
  return "unfilled";
}

const Eigen::Matrix3d& HomographyAt(const WindowRecord& record, double x, double y) {
  if (record.rule != FillRule::kPlaneOnGround) return record.homography;
  const Eigen::Vector3d pixel(x, y, 1.0);
  return record.ground_inverse_depth.dot(pixel) > record.plane_inverse_depth.dot(pixel)
             ? record.ground_homography
             : record.homography;
}

FillRule FillRuleFromName(const std::string& name) {
  for (FillRule rule : kAllFillRules) {
    if (name == FillRuleName(rule)) return rule;
  }
  throw InputError("unknown fill rule '" + name + "'");
}

// ---------------------------------------------------------------------------------------------
// The synthesizer

double GroundHeightOfMap(const Map& map) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json& p = map.provenance;
  if (p.is_object() && p.contains("ground_height_m") && p["ground_height_m"].is_number()) {
    const double given = p["ground_height_m"].get<double>();
    return std::isfinite(given) ? given : nan;
  }
  if (map.keyframes.empty() || !p.is_object() || p.value("method", "") != "visual_odometry" ||
      !p.value("metric_scale", false) || !p.contains("options") || !p["options"].is_object()) {
    return nan;
  }
  const nlohmann::json& height = p["options"].value("camera_height_m", nlohmann::json());
  if (!height.is_number()) return nan;
  std::vector<double> z;
  for (const Keyframe& k : map.keyframes) z.push_back(k.world_from_cam.translation.z());
  std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
  const double ground = z[z.size() / 2] - height.get<double>();
  return std::isfinite(ground) ? ground : nan;
}

ViewSynthesizer::ViewSynthesizer(const Map& map, const SynthesisOptions& options)
    : ViewSynthesizer(map, KeyframeImagesForMap(map, nullptr), options) {}

ViewSynthesizer::ViewSynthesizer(const Map& map, std::shared_ptr<const KeyframeImages> images,
                                 const SynthesisOptions& options)
    : options_(options), keyframes_(map.keyframes), images_(std::move(images)) {
  options_.Check();
  if (keyframes_.empty()) throw InputError("view synthesis: the map has no keyframes");
  if (!images_ || images_->size() != keyframes_.size()) {
    throw InputError("view synthesis: " + std::to_string(images_ ? images_->size() : 0) +
                     " source images for " + std::to_string(keyframes_.size()) + " keyframes");
  }
  for (const Keyframe& keyframe : keyframes_) {
    if (!keyframe.world_from_cam.IsFinite()) {
      throw InputError("view synthesis: keyframe " + std::to_string(keyframe.id) +
                       " has a non-finite pose");
    }
  }
  keyframe_layout_ = std::make_shared<const synthesis_detail::KeyframeLayout>(
      synthesis_detail::LayOutKeyframes(keyframes_));
  std::vector<Eigen::Vector3d> points;
  points.reserve(map.points.size());
  for (const MapPoint& p : map.points) points.push_back(p.point_in_world);
  const double bucket = options_.bucket_size_m > 0
                            ? options_.bucket_size_m
                            : (map.bucket_size_m > 0 ? map.bucket_size_m : 2.0);
  index_ = BucketIndex(points, bucket);
  if (options_.ground_fallback || options_.ground_under_planes) {
    if (std::isfinite(options_.ground_height_m)) {
      ground_z_ = options_.ground_height_m;
    } else {
      ground_z_ = GroundHeightOfMap(map);
    }
  }
  if (!points.empty()) {
    points_min_ = points_max_ = points.front();
    for (const Eigen::Vector3d& p : points) {
      points_min_ = points_min_.cwiseMin(p);
      points_max_ = points_max_.cwiseMax(p);
    }
  }
}

GeneratedView ViewSynthesizer::Generate(const Rigid3d& world_from_cam) const {
  return Generate(world_from_cam, options_.camera);
}

namespace {

using Clock = std::chrono::steady_clock;
using synthesis_detail::ChooseSkyPanorama;
using synthesis_detail::ChooseSweepSources;
using synthesis_detail::ChosenSource;
using synthesis_detail::FindKeyframesAroundView;
using synthesis_detail::FindWindowPlanes;
using synthesis_detail::GroundInView;
using synthesis_detail::KeyframesAroundView;
using synthesis_detail::SkySource;
using synthesis_detail::SourceChooser;
using synthesis_detail::SweepDepths;
using synthesis_detail::SweepSources;
using synthesis_detail::SweepWindowDepth;
using synthesis_detail::WindowPatch;
using synthesis_detail::WindowPlanes;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The plane a window is mapped through (n . X = d, new camera frame).
struct WindowPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0;
  bool empty = false;             // no plane: the sky rules fill the window
  bool ground = false;            // ground_fallback: an empty window on the ground plane
  bool from_neighbours = false;   // the depth of its neighbours (kNeighbourDepth)
  bool points_on_ground = false;  // its front points lie on the ground plane
};

// Maps the windows of one view, one at a time: plane, sky rules, source, homography.
class WindowMapper {
 public:
  WindowMapper(const ViewSynthesizer& synthesizer, const Camera& camera,
               const Rigid3d& world_from_cam, const WindowPlanes& planes,
               const GroundInView& ground, const KeyframesAroundView& around)
      : options_(synthesizer.options()),
        index_(synthesizer.index()),
        keyframes_(synthesizer.keyframes()),
        camera_(camera),
        world_from_cam_(world_from_cam),
        cam_from_world_(world_from_cam.Inverse()),
        K_new_inv_(camera.K().inverse()),
        planes_(planes),
        ground_(ground),
        with_ground_(ground.known && options_.ground_fallback),
        planes_on_ground_(ground.known && options_.ground_under_planes),
        around_(around),
        chooser_(index_, options_, keyframes_, around, world_from_cam),
        images_(synthesizer.images()) {
    if (options_.sweep_empty_windows) {
      sweep_sources_ =
          ChooseSweepSources(keyframes_, around_.nearest_panorama, options_.sweep_baseline_m);
    }
  }

  void Map(std::size_t w, const cv::Rect& r, GeneratedView* view) {
    WindowRecord& record = view->windows[w];
    record.rect = r;
    record.point_count = planes_.counts[w];
    const double x0 = r.x - 0.5, x1 = r.x + r.width - 0.5, y0 = r.y - 0.5,
                 y1 = r.y + r.height - 0.5;
    const Eigen::Vector3d rays[5] = {RayOf(x0, y0), RayOf(x1, y0), RayOf(x1, y1), RayOf(x0, y1),
                                     RayOf(0.5 * (x0 + x1), 0.5 * (y0 + y1))};
    WindowPlane plane = PlaneOf(w, rays, &record);
    // sweep_empty_windows: an empty window above the horizon at the depth the images agree on.
    bool swept = false;
    if (plane.empty && sweep_sources_.reference >= 0 && AboveHorizon(rays[4])) {
      const double depth = SweptDepth(r);
      if (depth > 0) {
        plane.empty = false;
        plane.distance = depth;
        record.plane_depth_m = depth;
        swept = true;
      }
    }
    if (plane.empty) {
      FillEmpty(w, rays[4], &record, view);
      ++view->empty_windows;
      return;
    }
    // A plane standing on the ground: where the ground is nearer along a ray, the ray ends
    // there.
    bool on_ground = false;
    if (planes_on_ground_ && !plane.ground && !plane.points_on_ground) {
      for (int c = 0; c < 5 && !on_ground; ++c) {
        on_ground = ground_.normal.dot(rays[c]) / ground_.distance >
                    plane.normal.dot(rays[c]) / plane.distance;
      }
    }
    // The plane patch: the window's corner rays and centre ray cut by the plane (or by the
    // ground where it is nearer).
    WindowPatch patch;
    patch.normal = plane.normal;
    patch.distance = plane.distance;
    for (int c = 0; c < 5; ++c) {
      double inverse_depth = plane.normal.dot(rays[c]) / plane.distance;
      if (on_ground) {
        inverse_depth = std::max(inverse_depth, ground_.normal.dot(rays[c]) / ground_.distance);
      }
      patch.in_world[c] = world_from_cam_ * (rays[c] / inverse_depth);
    }
    // The patch lies on the ground: its front points do, or the ground of a plane standing on
    // it at the window's centre.
    const bool patch_on_ground =
        plane.points_on_ground || (on_ground && ground_.normal.dot(rays[4]) / ground_.distance >
                                                    plane.normal.dot(rays[4]) / plane.distance);
    const bool by_distance = options_.source_choice == SourceChoice::kNearest ||
                             (options_.ground_source_nearest && (patch_on_ground || plane.ground));
    ChosenSource chosen = chooser_.Choose(patch, by_distance);
    record.line_of_sight_points = chosen.line_of_sight_points;
    // occluded_ground_nearby: a ground patch that no candidate sees clear is pasted as the
    // empty windows below the horizon are (rule ground_nearby).
    if (options_.occluded_ground_nearby && patch_on_ground && record.line_of_sight_points > 0) {
      FillRotation(&record, around_.sky_keyframe, around_.sky_within_limit);
      record.rule = FillRule::kGroundNearby;
      ++view->ground_nearby_windows;
      return;
    }
    const double ground_reach = options_.ground_max_source_distance_m;
    if (plane.ground && (chosen.keyframe < 0 || !chosen.whole ||
                         chosen.distance_squared > ground_reach * ground_reach)) {
      chosen.keyframe = -1;
    }
    if (chosen.keyframe < 0) {
      // No keyframe sees the patch at all: the rotation rule is the best left.
      FillRotation(&record, around_.sky_keyframe, around_.sky_within_limit);
      record.patch_fully_visible = false;
      if (plane.ground) ++view->empty_windows;
      return;
    }
    SetPlaneHomography(plane, patch, on_ground, chosen, &record);
    if (swept && !on_ground) {
      record.rule = FillRule::kSweptPlane;
      ++view->swept_plane_windows;
    }
    if (on_ground) ++view->plane_on_ground_windows;
    if (plane.ground) ++view->ground_windows;
  }

 private:
  Eigen::Vector3d RayOf(double u, double v) const {
    return Eigen::Vector3d((u - camera_.cx()) / camera_.fx(), (v - camera_.cy()) / camera_.fy(),
                           1.0);
  }

  // The window's plane: the ground under its front points, a plane fitted to them, the
  // fronto-parallel plane at their depth (or at its neighbours'), or, without points, the
  // ground when all four corner rays meet it within far_m (ground_fallback).
  WindowPlane PlaneOf(std::size_t w, const Eigen::Vector3d* rays, WindowRecord* record) const {
    WindowPlane plane;
    const double plane_depth = planes_.plane_depth[w];
    plane.from_neighbours =
        !std::isfinite(plane_depth) && std::isfinite(planes_.neighbour_depth[w]);
    bool fitted = std::isfinite(planes_.fitted_distance[w]);
    for (int c = 0; c < 4 && fitted; ++c) {
      fitted = planes_.fitted_normal[w].dot(rays[c].normalized()) > 0.05;
    }
    plane.points_on_ground = planes_.front_on_ground[w];
    for (int c = 0; c < 4 && plane.points_on_ground; ++c) {
      plane.points_on_ground = ground_.normal.dot(rays[c].normalized()) > 0.05;
    }
    if (plane.points_on_ground) {
      plane.normal = ground_.normal;
      plane.distance = ground_.distance;
      record->plane_depth_m = plane_depth;
    } else if (fitted) {
      plane.normal = planes_.fitted_normal[w];
      plane.distance = planes_.fitted_distance[w];
      record->plane_depth_m = plane_depth;
    } else if (std::isfinite(plane_depth) || plane.from_neighbours) {
      plane.distance = plane.from_neighbours ? planes_.neighbour_depth[w] : plane_depth;
      record->plane_depth_m = plane.distance;
    } else if (with_ground_) {
      plane.ground = true;
      for (int c = 0; c < 4 && plane.ground; ++c) {
        const double along = ground_.normal.dot(rays[c]);
        plane.ground = along > 0 && ground_.distance / along * rays[c].norm() <= options_.far_m;
      }
      plane.normal = ground_.normal;
      plane.distance = ground_.distance;
    }
    plane.empty = !std::isfinite(plane_depth) && !plane.from_neighbours && !plane.ground;
    return plane;
  }

  bool AboveHorizon(const Eigen::Vector3d& ray) const {
    return (world_from_cam_.rotation * ray).normalized().z() > 1e-9;
  }

  // The swept depth of window `r` (0: none wins): 6 x 6 sample rays over the window.
  double SweptDepth(const cv::Rect& r) const {
    static const std::vector<double> kDepths = SweepDepths(5.0, 160.0, 16);
    constexpr int kSamples = 6;
    std::vector<Eigen::Vector3d> rays;
    rays.reserve(kSamples * kSamples);
    for (int j = 0; j < kSamples; ++j) {
      for (int i = 0; i < kSamples; ++i) {
        rays.push_back(RayOf(r.x + (i + 0.5) * r.width / kSamples - 0.5,
                             r.y + (j + 0.5) * r.height / kSamples - 0.5));
      }
    }
    return SweepWindowDepth(images_, keyframes_, sweep_sources_, world_from_cam_, rays, kDepths,
                            /*min_texture_grey=*/4.0, /*min_score=*/0.7, /*min_margin=*/0.15)
        .depth;
  }

  // A window without a plane: above the horizon the sky from a nearby panorama
  // (sky_from_nearest_panorama), else the 5-degree rule.
  void FillEmpty(std::size_t w, const Eigen::Vector3d& centre_ray, WindowRecord* record,
                 GeneratedView* view) {
    const bool above_horizon = AboveHorizon(centre_ray);
    if (around_.nearest_panorama < 0 || !above_horizon) {
      FillRotation(record, around_.sky_keyframe, around_.sky_within_limit);
      return;
    }
    const cv::Rect& r = record->rect;
    const double u = r.x + 0.5 * (r.width - 1);
    Eigen::Vector3d top;
    const bool with_top = options_.sky_above_surface && SurfaceTopBelow(w, u, &top);
    const Eigen::Vector3d lowest_ray = world_from_cam_.rotation * RayOf(u, r.y + r.height - 0.5);
    const SkySource sky = ChooseSkyPanorama(index_, options_, around_, camera_, world_from_cam_, r,
                                            centre_ray, with_top ? &top : nullptr, lowest_ray);
    FillRotation(record, sky.keyframe, true, sky.lift);
    if (sky.lift_deg > 0) {
      record->rule = FillRule::kSkyLifted;
      record->sky_lift_deg = sky.lift_deg;
      ++view->sky_lifted_windows;
    }
  }

  // sky_above_surface: the world point at the top edge of the first window below window w in
  // its column with a fronto-parallel plane that is not on the ground, at pixel column u.
  bool SurfaceTopBelow(std::size_t w, double u, Eigen::Vector3d* top) const {
    const std::size_t cols =
        static_cast<std::size_t>((camera_.width() + options_.window_px - 1) / options_.window_px);
    for (std::size_t b = w + cols; b < planes_.plane_depth.size(); b += cols) {
      const double depth = planes_.plane_depth[b];
      if (!std::isfinite(depth) || planes_.front_on_ground[b]) continue;
      const double v = static_cast<double>(b / cols) * options_.window_px - 0.5;
      *top = world_from_cam_ * (RayOf(u, v) * depth);
      return true;
    }
    return false;
  }

  // The rotation-only mapping from keyframe k, its directions first turned by `lift` (world
  // frame; kSkyLifted).
  void FillRotation(WindowRecord* record, int k, bool within_limit,
                    const Eigen::Quaterniond& lift = Eigen::Quaterniond::Identity()) const {
    const Rigid3d lifted_pose(lift * world_from_cam_.rotation, world_from_cam_.translation);
    const Rigid3d src_from_new = around_.geometry[k].cam_from_world * lifted_pose;
    const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
    const cv::Rect& r = record->rect;
    const Eigen::Vector3d centre_ray = RayOf(r.x + 0.5 * (r.width - 1), r.y + 0.5 * (r.height - 1));
    VirtualViewOf(keyframes_[k].camera, R_sn * centre_ray, &record->source_from_virtual,
                  &record->virtual_K);
    record->homography =
        record->virtual_K * record->source_from_virtual.transpose() * R_sn * K_new_inv_;
    record->source_keyframe = k;
    record->rule = within_limit ? FillRule::kSkyRotation : FillRule::kSkyRotationBeyond5Deg;
    record->direction_angle_deg = DirectionAngleDeg(k);
  }

  // The homography window -> plane -> the chosen keyframe's virtual view, and with on_ground
  // the ground's beside it.
  void SetPlaneHomography(const WindowPlane& plane, const WindowPatch& patch, bool on_ground,
                          const ChosenSource& chosen, WindowRecord* record) const {
    const int k = chosen.keyframe;
    const Rigid3d& kf_from_world = around_.geometry[k].cam_from_world;
    const Rigid3d src_from_new = kf_from_world * world_from_cam_;
    const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
    // Points X on the plane n . X = d of the new camera map to R X + t (n^T X) / d.
    const Eigen::Matrix3d plane_map =
        R_sn + src_from_new.translation * plane.normal.transpose() / plane.distance;
    VirtualViewOf(keyframes_[k].camera, kf_from_world * patch.in_world[4],
                  &record->source_from_virtual, &record->virtual_K);
    record->homography =
        record->virtual_K * record->source_from_virtual.transpose() * plane_map * K_new_inv_;
    if (on_ground) {
      record->ground_homography =
          record->virtual_K * record->source_from_virtual.transpose() *
          (R_sn + src_from_new.translation * ground_.normal.transpose() / ground_.distance) *
          K_new_inv_;
      record->plane_inverse_depth = K_new_inv_.transpose() * plane.normal / plane.distance;
      record->ground_inverse_depth = K_new_inv_.transpose() * ground_.normal / ground_.distance;
    }
    record->source_keyframe = k;
    record->rule = on_ground               ? FillRule::kPlaneOnGround
                   : plane.from_neighbours ? FillRule::kNeighbourDepth
                                           : FillRule::kHomography;
    record->patch_fully_visible = chosen.whole;
    record->ground_plane = plane.ground || plane.points_on_ground;
    record->plane_normal = plane.normal;
    record->plane_distance_m = plane.distance;
    record->source_distance_m = std::sqrt(chosen.distance_squared);
    record->direction_angle_deg = DirectionAngleDeg(k);
  }

  double DirectionAngleDeg(int k) const {
    return RadToDeg(
        std::acos(std::clamp(around_.geometry[k].forward.dot(around_.forward), -1.0, 1.0)));
  }

  const SynthesisOptions& options_;
  const BucketIndex& index_;
  const std::vector<Keyframe>& keyframes_;
  const Camera& camera_;
  const Rigid3d world_from_cam_, cam_from_world_;
  const Eigen::Matrix3d K_new_inv_;
  const WindowPlanes& planes_;
  const GroundInView& ground_;
  const bool with_ground_, planes_on_ground_;
  const KeyframesAroundView& around_;
  SourceChooser chooser_;
  const KeyframeImages& images_;
  SweepSources sweep_sources_;
};

// Every window warped from its source (ViewWarper), then the pixels the sources do not see
// from the other keyframes (second_source.h).
void WarpWindows(const std::vector<Keyframe>& keyframes, const KeyframeImages& images,
                 const SynthesisOptions& options, GeneratedView* view) {
  const Camera& camera = view->camera;
  // The warp writes every pixel of the windows it maps; only the others are filled here.
  view->image = cv::Mat(camera.height(), camera.width(), CV_8UC3);
  if (images.has_labels()) {
    view->labels = cv::Mat(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  }
  ViewWarper warper(options.unfilled_gray, &view->image, &view->labels);
  for (WindowRecord& record : view->windows) {
    if (record.source_keyframe < 0) {
      view->image(record.rect).setTo(cv::Scalar::all(options.unfilled_gray));
      record.unfilled_pixels = record.rect.area();
      view->unfilled_pixels += record.unfilled_pixels;
      continue;
    }
    record.unfilled_pixels =
        warper.Warp(record, keyframes[record.source_keyframe].camera, options.mapping_grid_px,
                    images.Image(record.source_keyframe), images.Labels(record.source_keyframe));
    view->unfilled_pixels += record.unfilled_pixels;
  }
  warper.Flush();
  FillFromOtherSources(keyframes, images, options.second_source_candidates, options.mapping_grid_px,
                       view);
}

}  // namespace

GeneratedView ViewSynthesizer::Generate(const Rigid3d& world_from_cam, const Camera& camera) const {
  const Clock::time_point start = Clock::now();
  if (!world_from_cam.IsFinite()) throw InputError("view synthesis: the pose is not finite");
  if (camera.model() != CameraModel::kPinhole || camera.HasDistortion()) {
    throw InputError("view synthesis: new views must be pinhole cameras without distortion");
  }
  CheckImagePixels(camera);
  GeneratedView view;
  view.camera = camera;
  view.world_from_cam = world_from_cam;
  const std::vector<cv::Rect> rects =
      WindowGrid(camera.width(), camera.height(), options_.window_px);

  // 1. The map points of the view, binned into windows: each window's plane.
  const Rigid3d cam_from_world = world_from_cam.Inverse();
  GroundInView ground;
  ground.known = std::isfinite(ground_z_) && world_from_cam.translation.z() > ground_z_;
  ground.normal = -(cam_from_world.RotationMatrix() * Eigen::Vector3d::UnitZ());
  ground.distance = world_from_cam.translation.z() - ground_z_;
  const Frustum frustum = Frustum::ForView(camera, world_from_cam, options_.near_m, options_.far_m);
  const WindowPlanes planes =
      FindWindowPlanes(index_, options_, frustum, cam_from_world, camera, rects, ground,
                       ground.known && options_.ground_under_planes);
  view.points_in_view = planes.points_in_view;

  // 2. The keyframes as this view sees them; 3. each window's source and homography.
  const KeyframesAroundView around =
      FindKeyframesAroundView(keyframes_, *keyframe_layout_, options_, world_from_cam);
  WindowMapper mapper(*this, camera, world_from_cam, planes, ground, around);
  view.windows.resize(rects.size());
  for (std::size_t w = 0; w < rects.size(); ++w) mapper.Map(w, rects[w], &view);
  view.timings.lookup_ms = MsSince(start);

  // 4. The warp.
  const Clock::time_point warp_start = Clock::now();
  WarpWindows(keyframes_, *images_, options_, &view);
  view.timings.warp_ms = MsSince(warp_start);
  view.timings.total_ms = MsSince(start);

  if (view.points_in_view == 0) {
    view.warnings.push_back(
        "no map point is visible from this pose; every window was filled "
        "by the rotation-only rule");
  }
  if (!around.sky_within_limit) {
    view.warnings.push_back("no keyframe looks within " +
                            std::to_string(options_.sky_max_angle_deg) +
                            " degrees of this view; windows without points use the closest one");
  }
  if (!index_.points().empty()) {
    const Eigen::Vector3d& p = world_from_cam.translation;
    const double margin = 20.0;
    if ((p.array() < points_min_.array() - margin).head<2>().any() ||
        (p.array() > points_max_.array() + margin).head<2>().any()) {
      view.warnings.push_back("the pose lies outside the map (more than 20 m beyond its points)");
    }
  }
  return view;
}

std::optional<Eigen::Vector2d> SourcePixelOf(const WindowRecord& record,
                                             const Camera& source_camera,
                                             const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d q =
      HomographyAt(record, pixel.x(), pixel.y()) * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  const Eigen::Vector3d ray = record.source_from_virtual * record.virtual_K.inverse() * q;
  return source_camera.Project(ray);
}

std::vector<Eigen::Vector2d> EngineSamplePositions(const WindowRecord& record,
                                                   const Camera& source_camera,
                                                   int mapping_grid_px) {
  std::vector<Eigen::Vector2f> positions;
  ComputeSamplePositions(record, source_camera, mapping_grid_px, &positions);
  std::vector<Eigen::Vector2d> result;
  result.reserve(positions.size());
  for (const Eigen::Vector2f& p : positions) result.push_back(p.cast<double>());
  return result;
}

nlohmann::json GeneratedViewRecordsToJson(const GeneratedView& view) {
  auto matrix = [](const Eigen::Matrix3d& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
    return rows;
  };
  nlohmann::json windows = nlohmann::json::array();
  for (const WindowRecord& w : view.windows) {
    windows.push_back(
        {{"rect", {w.rect.x, w.rect.y, w.rect.width, w.rect.height}},
         {"point_count", w.point_count},
         {"plane_depth_m", w.plane_depth_m},
         {"source_keyframe", w.source_keyframe},
         {"source_distance_m", w.source_distance_m},
         {"direction_angle_deg", w.direction_angle_deg},
         {"patch_fully_visible", w.patch_fully_visible},
         {"line_of_sight_points", w.line_of_sight_points},
         {"rule", FillRuleName(w.rule)},
         {"ground_plane", w.ground_plane},
         {"plane_normal", {w.plane_normal.x(), w.plane_normal.y(), w.plane_normal.z()}},
         {"plane_distance_m", w.plane_distance_m},
         {"homography", matrix(w.homography)},
         {"ground_homography", matrix(w.ground_homography)},
         {"plane_inverse_depth",
          {w.plane_inverse_depth.x(), w.plane_inverse_depth.y(), w.plane_inverse_depth.z()}},
         {"ground_inverse_depth",
          {w.ground_inverse_depth.x(), w.ground_inverse_depth.y(), w.ground_inverse_depth.z()}},
         {"source_from_virtual", matrix(w.source_from_virtual)},
         {"virtual_K", matrix(w.virtual_K)},
         {"unfilled_pixels", w.unfilled_pixels},
         {"second_source_pixels", w.second_source_pixels},
         {"sky_lift_deg", w.sky_lift_deg}});
  }
  const Rigid3d& p = view.world_from_cam;
  return {{"format", "viewseq-window-records"},
          {"version", 1},
          {"camera", view.camera.ToString()},
          {"pose",
           {p.translation.x(), p.translation.y(), p.translation.z(), p.rotation.x(), p.rotation.y(),
            p.rotation.z(), p.rotation.w()}},
          {"points_in_view", view.points_in_view},
          {"empty_windows", view.empty_windows},
          {"ground_windows", view.ground_windows},
          {"plane_on_ground_windows", view.plane_on_ground_windows},
          {"sky_lifted_windows", view.sky_lifted_windows},
          {"swept_plane_windows", view.swept_plane_windows},
          {"ground_nearby_windows", view.ground_nearby_windows},
          {"unfilled_pixels", view.unfilled_pixels},
          {"timings_ms",
           {{"lookup", view.timings.lookup_ms},
            {"warp", view.timings.warp_ms},
            {"total", view.timings.total_ms}}},
          {"warnings", view.warnings},
          {"windows", windows}};
}

}  // namespace viewseq

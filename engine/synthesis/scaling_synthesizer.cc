#include "engine/synthesis/scaling_synthesizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/synthesis/window_sampling.h"

namespace viewseq {

using synthesis_detail::ViewWarper;
using synthesis_detail::VirtualViewOf;
using synthesis_detail::WindowGrid;

ScalingSynthesizer::ScalingSynthesizer(const Map& map, std::shared_ptr<const KeyframeImages> images,
                                       const ScalingOptions& options)
    : options_(options), keyframes_(map.keyframes), images_(std::move(images)) {
  options_.Check();
  CheckOption(options_.window_px >= 1, "window_px", "must be positive");
  CheckOption(options_.mapping_grid_px >= 1 && options_.mapping_grid_px <= 64, "mapping_grid_px",
              "must be in [1, 64]");
  if (keyframes_.empty()) throw InputError("scaling synthesis: the map has no keyframes");
  if (!images_ || images_->size() != keyframes_.size()) {
    throw InputError("scaling synthesis: the number of source images differs from the keyframes");
  }
}

ScalingSynthesizer::ScalingSynthesizer(const Map& map, const ScalingOptions& options)
    : ScalingSynthesizer(map, KeyframeImagesForMap(map, nullptr), options) {}

int ScalingSynthesizer::NearestKeyframe(const Rigid3d& world_from_cam,
                                        int excluded_keyframe) const {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    if (static_cast<int>(k) == excluded_keyframe) continue;
    const double d = (keyframes_[k].world_from_cam.translation - world_from_cam.translation).norm();
    if (d < best_distance) {
      best_distance = d;
      best = static_cast<int>(k);
    }
  }
  return best;
}

double ScalingSynthesizer::ScaleFactor(const Rigid3d& world_from_source,
                                       const Rigid3d& world_from_cam) const {
  const Eigen::Vector3d forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  const double moved = (world_from_cam.translation - world_from_source.translation).dot(forward);
  const double depth = options_.nominal_depth_m;
  const double remaining = depth - moved;
  const double s = remaining > depth / options_.max_scale ? depth / remaining : options_.max_scale;
  return std::clamp(s, 1.0 / options_.max_scale, options_.max_scale);
}

GeneratedView ScalingSynthesizer::Generate(const Rigid3d& world_from_cam) const {
  return Generate(world_from_cam, options_.camera, -1);
}

GeneratedView ScalingSynthesizer::Generate(const Rigid3d& world_from_cam,
                                           const Camera& camera) const {
  return Generate(world_from_cam, camera, -1);
}

GeneratedView ScalingSynthesizer::Generate(const Rigid3d& world_from_cam, const Camera& camera,
                                           int excluded_keyframe) const {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  if (!world_from_cam.IsFinite()) throw InputError("scaling synthesis: the pose is not finite");
  if (camera.model() != CameraModel::kPinhole || camera.HasDistortion()) {
    throw InputError("scaling synthesis: new views must be pinhole cameras without distortion");
  }
  CheckImagePixels(camera);
  const int k = NearestKeyframe(world_from_cam, excluded_keyframe);
  if (k < 0) throw InputError("scaling synthesis: no keyframe left to scale from");
  GeneratedView view;
  view.camera = camera;
  view.world_from_cam = world_from_cam;
  const Keyframe& keyframe = keyframes_[k];
  const double s = ScaleFactor(keyframe.world_from_cam, world_from_cam);
  const Rigid3d src_from_new = keyframe.world_from_cam.Inverse() * world_from_cam;
  const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
  // New pixel x is read from the unscaled rotated view at c + (x - c) / s.
  Eigen::Matrix3d unscale;
  unscale << 1 / s, 0, camera.cx() * (1 - 1 / s), 0, 1 / s, camera.cy() * (1 - 1 / s), 0, 0, 1;
  WindowRecord base;
  VirtualViewOf(keyframe.camera, R_sn * Eigen::Vector3d::UnitZ(), &base.source_from_virtual,
                &base.virtual_K);
  base.homography =
      base.virtual_K * base.source_from_virtual.transpose() * R_sn * camera.K().inverse() * unscale;
  base.source_keyframe = k;
  base.rule = FillRule::kScaling;
  base.source_distance_m =
      (keyframe.world_from_cam.translation - world_from_cam.translation).norm();
  const Eigen::Vector3d forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d source_forward =
      keyframe.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  base.direction_angle_deg =
      RadToDeg(std::acos(std::clamp(forward.dot(source_forward), -1.0, 1.0)));
  base.plane_depth_m = options_.nominal_depth_m;
  view.timings.lookup_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();

  const Clock::time_point warp_start = Clock::now();
  // Every window is warped, which writes all its pixels.
  view.image = cv::Mat(camera.height(), camera.width(), CV_8UC3);
  if (images_->has_labels()) view.labels = cv::Mat(camera.height(), camera.width(), CV_8UC1, 0.0);
  const cv::Mat& image = images_->Image(k);
  const cv::Mat& labels = images_->Labels(k);
  ViewWarper warper(0, &view.image, &view.labels);
  for (const cv::Rect& rect : WindowGrid(camera.width(), camera.height(), options_.window_px)) {
    WindowRecord record = base;
    record.rect = rect;
    record.unfilled_pixels =
        warper.Warp(record, keyframe.camera, options_.mapping_grid_px, image, labels);
    view.unfilled_pixels += record.unfilled_pixels;
    view.windows.push_back(record);
  }
  warper.Flush();
  view.timings.warp_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - warp_start).count();
  view.timings.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return view;
}

}  // namespace viewseq

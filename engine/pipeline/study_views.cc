#include "engine/pipeline/study_views.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/world/condition.h"

namespace viewseq {

DepthPanoramas RenderDepthPanoramas(const Renderer& renderer,
                                    const std::vector<Rigid3d>& world_from_cam, int frame_step,
                                    int width) {
  DepthPanoramas out;
  out.camera = Camera::Equirectangular(width, width / 2);
  for (std::size_t i = 0; i < world_from_cam.size(); i += static_cast<std::size_t>(frame_step)) {
    out.frame.push_back(static_cast<int>(i));
    out.world_from_cam.push_back(world_from_cam[i]);
    out.cam_from_world.push_back(world_from_cam[i].Inverse());
  }
  out.depth.resize(out.world_from_cam.size());
  const Condition condition = ConditionPreset("acquisition");
  ParallelFor(out.depth.size(), [&](std::size_t i) {
    RenderOptions options;
    options.threads = 1;
    options.shadows = false;
    options.sensor_noise = false;
    out.depth[i] = renderer.Render(out.camera, out.world_from_cam[i], condition, options).depth;
  });
  return out;
}

namespace {

// Whether panorama k sees the world point `x` (finite) or, for `sky`, sees sky along the
// world direction `x`.
bool PanoramaSees(const DepthPanoramas& p, std::size_t k, const Eigen::Vector3d& x, bool sky) {
  const Eigen::Vector3d in_cam = sky ? Eigen::Vector3d(p.cam_from_world[k].rotation * x)
                                     : Eigen::Vector3d(p.cam_from_world[k] * x);
  const auto pixel = p.camera.Project(in_cam);
  if (!pixel) return false;
  const cv::Mat& depth = p.depth[k];
  const double distance = in_cam.norm();
  // Pixel centres are at integer coordinates: the four around the projection.
  const int u0 = static_cast<int>(std::floor(pixel->x()));
  const int v0 = static_cast<int>(std::floor(pixel->y()));
  for (int dv = 0; dv <= 1; ++dv) {
    const int v = std::clamp(v0 + dv, 0, depth.rows - 1);
    for (int du = 0; du <= 1; ++du) {
      const int u = ((u0 + du) % depth.cols + depth.cols) % depth.cols;
      const float d = depth.at<float>(v, u);
      if (sky) {
        if (!std::isfinite(d)) return true;
      } else if (std::isfinite(d) && std::abs(d - distance) <= 0.03 * distance + 0.2) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

cv::Mat SeenMask(const DepthPanoramas& panoramas, const Camera& camera,
                 const Rigid3d& world_from_cam, const cv::Mat& depth, int step) {
  cv::Mat seen(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  if (panoramas.depth.empty()) return seen;
  // Panoramas nearest to the viewpoint first: they see most of what the view sees.
  std::vector<std::size_t> order(panoramas.depth.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> distance(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    distance[k] = (panoramas.world_from_cam[k].translation - world_from_cam.translation).norm();
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
  const std::size_t sky_candidates = std::min<std::size_t>(order.size(), 16);
  for (int v = 0; v < camera.height(); v += step) {
    for (int u = 0; u < camera.width(); u += step) {
      const int cu = std::min(u + step / 2, camera.width() - 1);
      const int cv_ = std::min(v + step / 2, camera.height() - 1);
      const float d = depth.at<float>(cv_, cu);
      const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(cu, cv_)).normalized();
      const bool sky = !std::isfinite(d);
      const Eigen::Vector3d x = sky ? Eigen::Vector3d(world_from_cam.rotation * ray)
                                    : Eigen::Vector3d(world_from_cam * (d * ray));
      bool any = false;
      const std::size_t candidates = sky ? sky_candidates : order.size();
      for (std::size_t i = 0; i < candidates && !any; ++i) {
        any = PanoramaSees(panoramas, order[i], x, sky);
      }
      if (any) {
        seen(
            cv::Rect(u, v, std::min(step, camera.width() - u), std::min(step, camera.height() - v)))
            .setTo(255);
      }
    }
  }
  return seen;
}

void ApplySeenMask(const cv::Mat& seen, int gray, cv::Mat* color, cv::Mat* labels) {
  cv::Mat unseen;
  cv::bitwise_not(seen, unseen);
  color->setTo(cv::Scalar::all(gray), unseen);
  if (labels && !labels->empty()) labels->setTo(cv::Scalar(0), unseen);
}

Map DenseDepthMap(const std::vector<Keyframe>& keyframes, const std::vector<Rigid3d>& truth,
                  const DepthPanoramas& panoramas, DenseMapPoses poses, int frame_step,
                  int pixel_step, double max_depth_m) {
  Map map;
  map.keyframes = keyframes;
  std::map<int, Rigid3d> keyframe_pose;
  for (Keyframe& k : map.keyframes) {
    if (poses == DenseMapPoses::kTrue && k.id >= 0 && k.id < static_cast<int>(truth.size())) {
      k.world_from_cam = truth[k.id];
    }
    keyframe_pose[k.id] = k.world_from_cam;
  }
  map.id = poses == DenseMapPoses::kTrue ? "perfect-geometry" : "dense-at-map-poses";
  // The campus ground is the plane z = 0.
  map.provenance = {{"method", poses == DenseMapPoses::kTrue ? "rendered_depth_true_poses"
                                                             : "rendered_depth_map_poses"},
                    {"ground_height_m", 0.0}};
  for (std::size_t k = 0; k < panoramas.depth.size(); k += static_cast<std::size_t>(frame_step)) {
    Rigid3d world_from_cam = panoramas.world_from_cam[k];
    if (poses == DenseMapPoses::kMap) {
      const auto found = keyframe_pose.find(panoramas.frame[k]);
      if (found == keyframe_pose.end()) continue;
      world_from_cam = found->second;
    }
    const cv::Mat& depth = panoramas.depth[k];
    for (int v = pixel_step / 2; v < depth.rows; v += pixel_step) {
      for (int u = pixel_step / 2; u < depth.cols; u += pixel_step) {
        const float d = depth.at<float>(v, u);
        if (!std::isfinite(d) || d > max_depth_m) continue;
        MapPoint point;
        point.point_in_world =
            world_from_cam * (d * panoramas.camera.Unproject(Eigen::Vector2d(u, v)).normalized());
        map.points.push_back(point);
      }
    }
  }
  return map;
}

Map ThinnedMap(const Map& map, std::size_t count, std::uint64_t seed) {
  Map out;
  out.id = map.id + "-thinned";
  out.keyframes = map.keyframes;
  out.provenance = map.provenance;
  if (count >= map.points.size()) {
    out.points = map.points;
    return out;
  }
  std::vector<std::size_t> order(map.points.size());
  std::iota(order.begin(), order.end(), 0);
  // Ordered by a hash of the index: the same draw on every platform.
  std::vector<std::uint64_t> key(order.size());
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = HashMix(seed, i);
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  order.resize(count);
  std::sort(order.begin(), order.end());
  out.points.reserve(count);
  for (std::size_t i : order) out.points.push_back(map.points[i]);
  return out;
}

}  // namespace viewseq

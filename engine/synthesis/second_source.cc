#include "engine/synthesis/second_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/synthesis/window_sampling.h"

namespace viewseq::synthesis_detail {
namespace {

bool IsSkyRule(FillRule rule) {
  return rule == FillRule::kSkyRotation || rule == FillRule::kSkyRotationBeyond5Deg ||
         rule == FillRule::kGroundNearby;
}

// The window's centre ray in the new camera's frame (z = 1).
Eigen::Vector3d CentreRay(const WindowRecord& record, const Camera& camera) {
  const cv::Rect& r = record.rect;
  return {(r.x + 0.5 * (r.width - 1) - camera.cx()) / camera.fx(),
          (r.y + 0.5 * (r.height - 1) - camera.cy()) / camera.fy(), 1.0};
}

// The point of the record's plane(s) on the window's centre ray, in the new camera's frame.
Eigen::Vector3d PatchCentre(const WindowRecord& record, const Camera& camera) {
  const Eigen::Vector3d ray = CentreRay(record, camera);
  double inverse_depth = record.plane_normal.dot(ray) / record.plane_distance_m;
  if (record.rule == FillRule::kPlaneOnGround) {
    const Eigen::Vector3d pixel = camera.K() * ray;
    inverse_depth = std::max(inverse_depth, record.ground_inverse_depth.dot(pixel));
  }
  return ray / inverse_depth;
}

}  // namespace

void MapWindowFrom(const std::vector<Keyframe>& keyframes, int source,
                   const Rigid3d& world_from_cam, const Camera& camera, WindowRecord* record) {
  const Keyframe& keyframe = keyframes[static_cast<std::size_t>(source)];
  const Rigid3d src_from_new = keyframe.world_from_cam.Inverse() * world_from_cam;
  const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
  const Eigen::Matrix3d K_new_inv = camera.K().inverse();
  const bool sky = IsSkyRule(record->rule);
  const Eigen::Vector3d towards =
      sky ? Eigen::Vector3d(R_sn * CentreRay(*record, camera))
          : Eigen::Vector3d(src_from_new * PatchCentre(*record, camera));
  VirtualViewOf(keyframe.camera, towards, &record->source_from_virtual, &record->virtual_K);
  const Eigen::Matrix3d to_virtual = record->virtual_K * record->source_from_virtual.transpose();
  if (sky) {
    record->homography = to_virtual * R_sn * K_new_inv;
  } else {
    record->homography = to_virtual *
                         (R_sn + src_from_new.translation * record->plane_normal.transpose() /
                                     record->plane_distance_m) *
                         K_new_inv;
    if (record->rule == FillRule::kPlaneOnGround) {
      // ground_inverse_depth = K^-T n / d, so n^T / d = ground_inverse_depth^T K.
      const Eigen::RowVector3d n_over_d = record->ground_inverse_depth.transpose() * camera.K();
      record->ground_homography =
          to_virtual * (R_sn + src_from_new.translation * n_over_d) * K_new_inv;
    }
  }
  record->source_keyframe = source;
}

int FillFromOtherSources(const std::vector<Keyframe>& keyframes, const KeyframeImages& images,
                         int candidates, int grid_px, GeneratedView* view) {
  if (candidates <= 0 || view->unfilled_pixels == 0) return 0;
  const Camera& camera = view->camera;
  const Rigid3d& world_from_cam = view->world_from_cam;
  const Rigid3d cam_from_world = world_from_cam.Inverse();
  const Eigen::Vector3d forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  // The warp's own sampler, writing only the pixels still unfilled.
  ViewWarper warper(0, &view->image, &view->labels);
  std::vector<char> unfilled;
  std::vector<double> score(keyframes.size());
  std::vector<int> order(keyframes.size());
  int filled_total = 0;
  for (WindowRecord& record : view->windows) {
    // kSkyLifted windows come from panoramas, which see every direction.
    if (record.unfilled_pixels == 0 || record.source_keyframe < 0 ||
        record.rule == FillRule::kSkyLifted) {
      continue;
    }
    const bool sky = IsSkyRule(record.rule);
    const Camera& first_camera = keyframes[static_cast<std::size_t>(record.source_keyframe)].camera;
    int remaining = warper.OutsidePixels(record, first_camera, grid_px,
                                         images.Image(record.source_keyframe), &unfilled);
    // The other keyframes by the source rule.
    const Eigen::Vector3d patch =
        sky ? Eigen::Vector3d::Zero()
            : Eigen::Vector3d(world_from_cam * PatchCentre(record, camera));
    const Eigen::Vector3d view_ray = (patch - world_from_cam.translation).normalized();
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      const Rigid3d& world_from_kf = keyframes[k].world_from_cam;
      if (sky) {
        score[k] = 1.0 - (world_from_kf.rotation * Eigen::Vector3d::UnitZ()).dot(forward);
      } else if (record.plane_normal.dot(cam_from_world * world_from_kf.translation) >=
                 record.plane_distance_m) {
        score[k] = std::numeric_limits<double>::infinity();  // behind the plane
      } else {
        score[k] = 1.0 - view_ray.dot((patch - world_from_kf.translation).normalized());
      }
    }
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return score[a] < score[b]; });
    int tried = 0;
    for (int k : order) {
      if (remaining == 0 || tried >= candidates || !std::isfinite(score[k])) break;
      if (k == record.source_keyframe) continue;
      WindowRecord other = record;
      MapWindowFrom(keyframes, k, world_from_cam, camera, &other);
      const int filled = warper.WarpMasked(other, keyframes[static_cast<std::size_t>(k)].camera,
                                           grid_px, images.Image(k), images.Labels(k), &unfilled);
      ++tried;
      remaining -= filled;
      record.second_source_pixels += filled;
      filled_total += filled;
    }
    view->unfilled_pixels += remaining - record.unfilled_pixels;
    record.unfilled_pixels = remaining;
  }
  return filled_total;
}

}  // namespace viewseq::synthesis_detail

#include "widgets/image_browsing.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/io/dataset.h"
#include "engine/mapping/map.h"

namespace viewseq::widgets {
namespace {

QString ToQString(const std::filesystem::path& p) { return QString::fromStdString(p.string()); }

RunFrame FrameAt(int id, double timestamp, const Rigid3d& world_from_cam,
                 const std::filesystem::path& image) {
  RunFrame f;
  f.id = id;
  f.timestamp = timestamp;
  f.position = world_from_cam.translation;
  f.forward = world_from_cam.RotationMatrix().col(2);
  f.image_path = ToQString(image);
  return f;
}

}  // namespace

std::vector<RunFrame> AcquisitionRun(const Dataset* dataset, const Map* map) {
  std::vector<RunFrame> run;
  std::map<int, const Keyframe*> keyframes;
  if (map != nullptr) {
    for (const Keyframe& k : map->keyframes) keyframes[k.id] = &k;
  }
  if (dataset == nullptr) {
    for (const auto& [id, k] : keyframes) {
      run.push_back(FrameAt(id, k->timestamp, k->world_from_cam, k->image_path));
    }
    return run;
  }
  for (const DatasetFrame& f : dataset->frames) {
    if (f.image_path.empty()) continue;
    if (const auto it = keyframes.find(f.index); it != keyframes.end()) {
      run.push_back(FrameAt(f.index, f.timestamp, it->second->world_from_cam, f.image_path));
    } else if (f.world_from_cam_truth) {
      run.push_back(FrameAt(f.index, f.timestamp, *f.world_from_cam_truth, f.image_path));
    } else if (f.odometry) {
      RunFrame r;
      r.id = f.index;
      r.timestamp = f.timestamp;
      r.position = Eigen::Vector3d(f.odometry->x, f.odometry->y, 0);
      r.forward = Eigen::Vector3d(std::cos(f.odometry->yaw), std::sin(f.odometry->yaw), 0);
      r.image_path = ToQString(f.image_path);
      run.push_back(r);
    }
  }
  return run;
}

std::vector<PointSighting> KeyframesSeeing(const Map& map, const Eigen::Vector3d& point_in_world,
                                           int observations, int limit) {
  std::vector<PointSighting> seen;
  for (const Keyframe& k : map.keyframes) {
    const Eigen::Vector3d in_cam = k.world_from_cam.Inverse() * point_in_world;
    if (in_cam.z() <= 0 && k.camera.model() == CameraModel::kPinhole) continue;
    const std::optional<Eigen::Vector2d> pixel = k.camera.Project(in_cam);
    if (!pixel || !k.camera.IsInside(*pixel)) continue;
    PointSighting s;
    s.frame_id = k.id;
    s.distance_m = in_cam.norm();
    s.pixel = *pixel;
    s.image_path = ToQString(k.image_path);
    seen.push_back(s);
  }
  std::sort(seen.begin(), seen.end(), [](const PointSighting& a, const PointSighting& b) {
    return a.distance_m < b.distance_m;
  });
  const int keep = std::min(std::max(2, observations), std::max(0, limit));
  if (static_cast<int>(seen.size()) > keep) seen.resize(keep);
  return seen;
}

}  // namespace viewseq::widgets

#include "widgets/map_scene_builder.h"

namespace viewseq::widgets {
namespace {

SceneCamera CameraGlyph(int id, const Rigid3d& world_from_cam) {
  SceneCamera c;
  c.id = id;
  c.position = world_from_cam.translation;
  const Eigen::Matrix3d r = world_from_cam.RotationMatrix();
  c.forward = r.col(2);
  c.up = -r.col(1);  // camera y points down
  return c;
}

Rgb ToRgb(const Eigen::Vector3d& c) { return {c.x(), c.y(), c.z()}; }

}  // namespace

void AddDatasetToScene(const Dataset& dataset, bool cameras, MapScene* scene) {
  for (const DatasetFrame& f : dataset.frames) {
    if (f.world_from_cam_truth) {
      scene->truth_trajectory.push_back(f.world_from_cam_truth->translation);
      if (cameras) scene->cameras.push_back(CameraGlyph(f.index, *f.world_from_cam_truth));
    } else if (f.odometry) {
      scene->truth_trajectory.emplace_back(f.odometry->x, f.odometry->y, 0.0);
    }
  }
}

void AddMapToScene(const Map& map, MapScene* scene) {
  scene->points.reserve(scene->points.size() + map.points.size());
  for (const MapPoint& p : map.points) {
    ScenePoint s;
    s.position = p.point_in_world;
    s.color = {p.r / 255.0, p.g / 255.0, p.b / 255.0};
    s.observations = p.observations;
    scene->points.push_back(s);
  }
  for (const Keyframe& k : map.keyframes) {
    scene->estimated_trajectory.push_back(k.world_from_cam.translation);
    scene->cameras.push_back(CameraGlyph(k.id, k.world_from_cam));
  }
}

void AddWorldToScene(const Scene& world, MapScene* scene) {
  for (const SceneBuilding& b : world.buildings) {
    SceneBox box;
    box.min = Eigen::Vector3d(b.min_xy.x(), b.min_xy.y(), 0);
    box.max = Eigen::Vector3d(b.max_xy.x(), b.max_xy.y(), b.height_m);
    box.color = ToRgb(b.wall_color);
    scene->boxes.push_back(box);
  }
  for (const SceneProp& p : world.props) {
    SceneBox box;
    if (p.kind == PropKind::kPole) {
      const Eigen::Vector2d r(p.radius_m, p.radius_m);
      box.min = Eigen::Vector3d(p.min_xy.x() - r.x(), p.min_xy.y() - r.y(), 0);
      box.max = Eigen::Vector3d(p.min_xy.x() + r.x(), p.min_xy.y() + r.y(), p.height_m);
    } else {
      box.min = Eigen::Vector3d(p.min_xy.x(), p.min_xy.y(), 0);
      box.max = Eigen::Vector3d(p.max_xy.x(), p.max_xy.y(), p.height_m);
    }
    box.color = ToRgb(p.color);
    scene->boxes.push_back(box);
  }
  for (const viewseq::SceneTree& t : world.trees) {
    widgets::SceneTree s;
    s.base = Eigen::Vector3d(t.trunk_xy.x(), t.trunk_xy.y(), 0);
    s.trunk_radius_m = t.trunk_radius_m;
    s.crown_radius_m = t.crown_radii.head<2>().maxCoeff();
    s.trunk_height_m = std::max(0.5, t.crown_center.z() - s.crown_radius_m);
    scene->trees.push_back(s);
  }
}

}  // namespace viewseq::widgets

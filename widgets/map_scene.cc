#include "widgets/map_scene.h"

#include <limits>

namespace viewseq::widgets {

bool MapScene::Empty() const {
  return points.empty() && estimated_trajectory.empty() && truth_trajectory.empty() &&
         cameras.empty() && boxes.empty() && trees.empty() && routes.empty();
}

void MapScene::Bounds(Eigen::Vector3d* min, Eigen::Vector3d* max) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf);
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const ScenePoint& p : points) add(p.position);
  for (const Eigen::Vector3d& p : estimated_trajectory) add(p);
  for (const Eigen::Vector3d& p : truth_trajectory) add(p);
  for (const SceneCamera& c : cameras) add(c.position);
  for (const SceneBox& b : boxes) {
    add(b.min);
    add(b.max);
  }
  for (const SceneTree& t : trees) {
    add(t.base - Eigen::Vector3d(t.crown_radius_m, t.crown_radius_m, 0));
    add(t.base + Eigen::Vector3d(t.crown_radius_m, t.crown_radius_m,
                                 t.trunk_height_m + 2 * t.crown_radius_m));
  }
  for (const SceneRoute& r : routes) {
    for (const Eigen::Vector2d& v : r.vertices) add(Eigen::Vector3d(v.x(), v.y(), 0));
  }
  if (!(lo.array() <= hi.array()).all()) {
    lo = Eigen::Vector3d(-1, -1, -1);
    hi = Eigen::Vector3d(1, 1, 1);
  }
  *min = lo;
  *max = hi;
}

}  // namespace viewseq::widgets

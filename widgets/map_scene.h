#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace viewseq::widgets {

// What the map view draws, as plain data in world coordinates (metres, z up). The view owns
// no engine objects: the window fills a MapScene from a dataset, a map, a world and the
// routes, and hands it over. Value type; build it on any thread, pass it to the GUI thread.

// A colour in 0..1 per channel.
struct Rgb {
  double r = 1, g = 1, b = 1;
};

struct ScenePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Rgb color;
  int observations = 0;
};

// A camera pose drawn as a small frustum glyph; `forward` is the camera's z axis in world.
struct SceneCamera {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
};

// An axis-aligned box of the synthetic world (a building, a hedge, a bench).
struct SceneBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
  Rgb color;
};

// A tree: a trunk cylinder from the ground and a spherical crown.
struct SceneTree {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  double trunk_height_m = 2.5;
  double trunk_radius_m = 0.2;
  double crown_radius_m = 2.0;
};

// A viewpoint of a route: position and heading (counter-clockwise from +x).
struct SceneLocation {
  int id = 0;        // index along the route
  std::string name;  // the engine's location id ("P03", "P04a"); shown as the label
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double heading_rad = 0;
};

// A route as drawn: its polyline on the ground and its placed locations.
struct SceneRoute {
  int id = 0;  // RouteDocument id
  std::string name;
  std::vector<Eigen::Vector2d> vertices;
  std::vector<SceneLocation> locations;
  Rgb color{0.95, 0.55, 0.1};
  bool editable = true;
};

struct MapScene {
  std::vector<ScenePoint> points;
  std::vector<Eigen::Vector3d> estimated_trajectory;  // blue line
  std::vector<Eigen::Vector3d> truth_trajectory;      // dashed line
  std::vector<SceneCamera> cameras;                   // dataset cameras / keyframes
  std::vector<SceneBox> boxes;                        // world geometry
  std::vector<SceneTree> trees;                       // world geometry
  std::vector<SceneRoute> routes;

  bool Empty() const;
  // Axis-aligned bounds of everything in the scene; a unit box around the origin when empty.
  void Bounds(Eigen::Vector3d* min, Eigen::Vector3d* max) const;
};

}  // namespace viewseq::widgets

#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/core/object_class.h"

namespace viewseq {

// An sRGB-like linear colour, components in [0, 1], order r, g, b.
using Rgb = Eigen::Vector3d;

// A building: an axis-aligned box standing on the ground with a procedural facade (a wall
// texture with a window grid and floor lines) and a flat roof. Labelled `building`.
struct SceneBuilding {
  std::string name;
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();  // footprint corners, world metres
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();
  double height_m = 10;
  Rgb wall_color = Rgb(0.7, 0.65, 0.6);
  Rgb window_color = Rgb(0.15, 0.2, 0.28);
  Rgb roof_color = Rgb(0.35, 0.35, 0.37);
  double floor_height_m = 3.5;    // distance between floor lines
  double window_spacing_m = 3.0;  // horizontal period of the window grid
  double window_width_m = 1.6;    // window width inside one period
  double window_height_m = 1.8;   // window height inside one floor
  double brick_scale_m = 0.25;    // period of the wall's brick / panel noise
  std::uint64_t texture_seed = 0;
};

// A tree: a vertical cylindrical trunk and an axis-aligned ellipsoidal crown with a noisy
// foliage texture. Both parts are labelled `tree`.
struct SceneTree {
  Eigen::Vector2d trunk_xy = Eigen::Vector2d::Zero();
  double trunk_radius_m = 0.2;
  double trunk_height_m = 3.0;  // trunk top (it continues inside the crown)
  Eigen::Vector3d crown_center = Eigen::Vector3d(0, 0, 5);
  Eigen::Vector3d crown_radii = Eigen::Vector3d(2.5, 2.5, 2.5);
  double foliage_tint = 0;  // -1..1, shifts the season's foliage colour per tree
  std::uint64_t texture_seed = 0;
};

// Small objects, labelled `other`: poles (vertical cylinders), benches and hedges (boxes).
enum class PropKind { kPole, kBench, kHedge };
struct SceneProp {
  PropKind kind = PropKind::kPole;
  // Pole: centre of the base in min_xy (max_xy unused) and radius; box props: footprint.
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();
  double radius_m = 0.08;  // poles only
  double height_m = 1.0;
  Rgb color = Rgb(0.4, 0.4, 0.4);
};

// Ground surfaces drawn over the lawn, labelled `uniform` like the lawn itself.
enum class GroundKind { kAsphalt, kPaving, kGravel };
struct GroundStrip {
  GroundKind kind = GroundKind::kAsphalt;
  std::vector<Eigen::Vector2d> polyline;  // centre line; a single point makes a disc
  double width_m = 6;
  bool center_line = false;  // painted dashed centre line (roads)
};
struct GroundArea {
  GroundKind kind = GroundKind::kPaving;
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();
  double tile_m = 1.0;  // paving tile size (joints give corners to track)
};

// Sky appearance that belongs to the place rather than the day: cloud pattern seed and scale.
struct SceneSky {
  std::uint64_t cloud_seed = 7;
  double cloud_height_m = 800;
  double cloud_scale_m = 350;  // feature size of the cloud pattern on the cloud layer
};

// A world described in data: JSON-serialisable (docs/formats.md, "Scene JSON"), built from a
// seed by BuildCampusScene or read from a file. World frame: x east, y north, z up, ground
// at z = 0, metres.
struct Scene {
  std::string name = "campus";
  std::uint64_t seed = 1;
  Eigen::Vector2d min_xy = Eigen::Vector2d(-75, -75);  // extent of the ground (lawn)
  Eigen::Vector2d max_xy = Eigen::Vector2d(75, 75);
  Rgb lawn_color = Rgb(0.30, 0.45, 0.18);
  std::vector<SceneBuilding> buildings;
  std::vector<SceneTree> trees;
  std::vector<SceneProp> props;
  std::vector<GroundArea> ground_areas;
  std::vector<GroundStrip> ground_strips;
  SceneSky sky;
  // Named ground polylines (x, y) in world metres, e.g. "acquisition" and "test".
  std::map<std::string, std::vector<Eigen::Vector2d>> routes;
};

// The built-in campus (about 150 m x 150 m): two long wall-like buildings along the
// acquisition road, further buildings around an open paved square crossed by the test
// route, trees along the roads and around the square, poles, benches and hedges. The layout
// of buildings and routes is fixed; the seed varies tree placement, colours and textures.
Scene BuildCampusScene(std::uint64_t seed = 1);

// Names of the built-in worlds ("campus").
std::vector<std::string> BuiltInWorldNames();

// A built-in world by name, or a scene JSON file when the argument names an existing file
// or ends in ".json". Throws InputError for an unknown name (listing the known ones), IoError
// when the file cannot be read and InputError naming file and field for malformed JSON.
Scene ResolveWorld(const std::string& name_or_json_path);

// JSON form of a scene (docs/formats.md). FromJson throws InputError naming `file_name`, the
// line (for syntax errors) and the field path (`buildings[3].height_m`).
nlohmann::json SceneToJson(const Scene& scene);
Scene SceneFromJson(const nlohmann::json& json, const std::string& file_name);
// Atomic write; throws IoError.
void SaveSceneJson(const Scene& scene, const std::filesystem::path& path);
// Throws IoError when unreadable, InputError when malformed.
Scene LoadSceneJson(const std::filesystem::path& path);

// A named route of the scene. Throws InputError for an unknown name (listing the known ones).
std::vector<Eigen::Vector2d> SceneRoute(const Scene& scene, const std::string& name);

// Length in metres of a ground polyline.
double PolylineLength(const std::vector<Eigen::Vector2d>& polyline);

// Distance from a point to a ground polyline (to its nearest segment).
double DistanceToPolyline(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& line);

// Height of the tallest object of the scene (metres).
double SceneMaxHeight(const Scene& scene);

const char* PropKindName(PropKind kind);
const char* GroundKindName(GroundKind kind);

}  // namespace viewseq

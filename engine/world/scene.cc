#include "engine/world/scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/json_util.h"

namespace viewseq {
namespace {

constexpr int kSceneFormatVersion = 1;

nlohmann::json Vec2ToJson(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
nlohmann::json Vec3ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json PolylineToJson(const std::vector<Eigen::Vector2d>& line) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : line) out.push_back(Vec2ToJson(p));
  return out;
}

Eigen::VectorXd NumbersOf(const JsonView& view, std::size_t count) {
  if (!view.IsArray() || view.size() != count) {
    view.Fail("must be an array of " + std::to_string(count) + " numbers");
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(count));
  for (std::size_t i = 0; i < count; ++i) out[static_cast<Eigen::Index>(i)] = view.DoubleAt(i);
  return out;
}

Eigen::Vector2d Vec2Of(const JsonView& object, const std::string& key) {
  return NumbersOf(object.Member(key), 2);
}

Eigen::Vector3d Vec3Of(const JsonView& object, const std::string& key) {
  return NumbersOf(object.Member(key), 3);
}

Rgb ColorOf(const JsonView& object, const std::string& key, const Rgb& fallback) {
  if (!object.Has(key)) return fallback;
  const Rgb color = NumbersOf(object.Member(key), 3);
  for (int i = 0; i < 3; ++i) {
    if (color[i] < 0 || color[i] > 1) object.Member(key).Fail("components must be in [0, 1]");
  }
  return color;
}

std::vector<Eigen::Vector2d> PolylineOf(const JsonView& view) {
  if (!view.IsArray()) view.Fail("must be an array of [x, y] points");
  std::vector<Eigen::Vector2d> line;
  for (std::size_t i = 0; i < view.size(); ++i) line.push_back(NumbersOf(view.At(i), 2));
  return line;
}

double PositiveOf(const JsonView& object, const std::string& key, double fallback) {
  const double value = object.DoubleOr(key, fallback);
  if (!(value > 0)) object.Fail(key, "must be positive");
  return value;
}

std::uint64_t SeedOf(const JsonView& object, const std::string& key, std::uint64_t fallback) {
  if (!object.Has(key)) return fallback;
  const nlohmann::json& value = object.value().at(key);
  if (!value.is_number_integer() ||
      (value.is_number_integer() && !value.is_number_unsigned() && value.get<std::int64_t>() < 0)) {
    object.Fail(key, "must be a non-negative integer");
  }
  return value.get<std::uint64_t>();
}

void CheckFootprint(const JsonView& object, const Eigen::Vector2d& min_xy,
                    const Eigen::Vector2d& max_xy) {
  if (!(min_xy.x() < max_xy.x() && min_xy.y() < max_xy.y())) {
    object.Fail("max_xy", "must be greater than min_xy in x and y");
  }
}

PropKind PropKindOf(const JsonView& object) {
  const std::string kind = object.String("kind");
  for (PropKind k : {PropKind::kPole, PropKind::kBench, PropKind::kHedge}) {
    if (kind == PropKindName(k)) return k;
  }
  object.Fail("kind", "'" + kind + "' is not one of pole, bench, hedge");
}

GroundKind GroundKindOf(const JsonView& object) {
  const std::string kind = object.String("kind");
  for (GroundKind k : {GroundKind::kAsphalt, GroundKind::kPaving, GroundKind::kGravel}) {
    if (kind == GroundKindName(k)) return k;
  }
  object.Fail("kind", "'" + kind + "' is not one of asphalt, paving, gravel");
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

const char* PropKindName(PropKind kind) {
  switch (kind) {
    case PropKind::kPole:
      return "pole";
    case PropKind::kBench:
      return "bench";
    case PropKind::kHedge:
      return "hedge";
  }
  return "pole";
}

const char* GroundKindName(GroundKind kind) {
  switch (kind) {
    case GroundKind::kAsphalt:
      return "asphalt";
    case GroundKind::kPaving:
      return "paving";
    case GroundKind::kGravel:
      return "gravel";
  }
  return "asphalt";
}

nlohmann::json SceneToJson(const Scene& scene) {
  nlohmann::json json;
  json["format"] = "viewseq-scene";
  json["version"] = kSceneFormatVersion;
  json["name"] = scene.name;
  json["seed"] = scene.seed;
  json["min_xy"] = Vec2ToJson(scene.min_xy);
  json["max_xy"] = Vec2ToJson(scene.max_xy);
  json["lawn_color"] = Vec3ToJson(scene.lawn_color);
  json["sky"] = {{"cloud_seed", scene.sky.cloud_seed},
                 {"cloud_height_m", scene.sky.cloud_height_m},
                 {"cloud_scale_m", scene.sky.cloud_scale_m}};
  nlohmann::json buildings = nlohmann::json::array();
  for (const SceneBuilding& b : scene.buildings) {
    buildings.push_back({{"name", b.name},
                         {"min_xy", Vec2ToJson(b.min_xy)},
                         {"max_xy", Vec2ToJson(b.max_xy)},
                         {"height_m", b.height_m},
                         {"wall_color", Vec3ToJson(b.wall_color)},
                         {"window_color", Vec3ToJson(b.window_color)},
                         {"roof_color", Vec3ToJson(b.roof_color)},
                         {"floor_height_m", b.floor_height_m},
                         {"window_spacing_m", b.window_spacing_m},
                         {"window_width_m", b.window_width_m},
                         {"window_height_m", b.window_height_m},
                         {"brick_scale_m", b.brick_scale_m},
                         {"texture_seed", b.texture_seed}});
  }
  json["buildings"] = buildings;
  nlohmann::json trees = nlohmann::json::array();
  for (const SceneTree& t : scene.trees) {
    trees.push_back({{"trunk_xy", Vec2ToJson(t.trunk_xy)},
                     {"trunk_radius_m", t.trunk_radius_m},
                     {"trunk_height_m", t.trunk_height_m},
                     {"crown_center", Vec3ToJson(t.crown_center)},
                     {"crown_radii", Vec3ToJson(t.crown_radii)},
                     {"foliage_tint", t.foliage_tint},
                     {"texture_seed", t.texture_seed}});
  }
  json["trees"] = trees;
  nlohmann::json props = nlohmann::json::array();
  for (const SceneProp& p : scene.props) {
    nlohmann::json prop = {
        {"kind", PropKindName(p.kind)}, {"height_m", p.height_m}, {"color", Vec3ToJson(p.color)}};
    if (p.kind == PropKind::kPole) {
      prop["center_xy"] = Vec2ToJson(p.min_xy);
      prop["radius_m"] = p.radius_m;
    } else {
      prop["min_xy"] = Vec2ToJson(p.min_xy);
      prop["max_xy"] = Vec2ToJson(p.max_xy);
    }
    props.push_back(prop);
  }
  json["props"] = props;
  nlohmann::json areas = nlohmann::json::array();
  for (const GroundArea& a : scene.ground_areas) {
    areas.push_back({{"kind", GroundKindName(a.kind)},
                     {"min_xy", Vec2ToJson(a.min_xy)},
                     {"max_xy", Vec2ToJson(a.max_xy)},
                     {"tile_m", a.tile_m}});
  }
  json["ground_areas"] = areas;
  nlohmann::json strips = nlohmann::json::array();
  for (const GroundStrip& s : scene.ground_strips) {
    strips.push_back({{"kind", GroundKindName(s.kind)},
                      {"polyline", PolylineToJson(s.polyline)},
                      {"width_m", s.width_m},
                      {"center_line", s.center_line}});
  }
  json["ground_strips"] = strips;
  nlohmann::json routes = nlohmann::json::object();
  for (const auto& [name, line] : scene.routes) routes[name] = PolylineToJson(line);
  json["routes"] = routes;
  return json;
}

namespace {

SceneBuilding BuildingFromJson(const JsonView& b, std::size_t i) {
  SceneBuilding building;
  building.name = b.StringOr("name", "building-" + std::to_string(i));
  building.min_xy = Vec2Of(b, "min_xy");
  building.max_xy = Vec2Of(b, "max_xy");
  CheckFootprint(b, building.min_xy, building.max_xy);
  building.height_m = PositiveOf(b, "height_m", building.height_m);
  building.wall_color = ColorOf(b, "wall_color", building.wall_color);
  building.window_color = ColorOf(b, "window_color", building.window_color);
  building.roof_color = ColorOf(b, "roof_color", building.roof_color);
  building.floor_height_m = PositiveOf(b, "floor_height_m", building.floor_height_m);
  building.window_spacing_m = PositiveOf(b, "window_spacing_m", building.window_spacing_m);
  building.window_width_m = PositiveOf(b, "window_width_m", building.window_width_m);
  building.window_height_m = PositiveOf(b, "window_height_m", building.window_height_m);
  building.brick_scale_m = PositiveOf(b, "brick_scale_m", building.brick_scale_m);
  building.texture_seed = SeedOf(b, "texture_seed", i);
  if (building.window_width_m >= building.window_spacing_m) {
    b.Fail("window_width_m", "must be smaller than window_spacing_m");
  }
  if (building.window_height_m >= building.floor_height_m) {
    b.Fail("window_height_m", "must be smaller than floor_height_m");
  }
  return building;
}

SceneTree TreeFromJson(const JsonView& t, std::size_t i) {
  SceneTree tree;
  tree.trunk_xy = Vec2Of(t, "trunk_xy");
  tree.trunk_radius_m = PositiveOf(t, "trunk_radius_m", tree.trunk_radius_m);
  tree.trunk_height_m = PositiveOf(t, "trunk_height_m", tree.trunk_height_m);
  tree.crown_center = Vec3Of(t, "crown_center");
  tree.crown_radii = Vec3Of(t, "crown_radii");
  if (!(tree.crown_radii.minCoeff() > 0)) t.Fail("crown_radii", "must be positive");
  tree.foliage_tint = t.DoubleOr("foliage_tint", 0);
  tree.texture_seed = SeedOf(t, "texture_seed", i);
  return tree;
}

SceneProp PropFromJson(const JsonView& p) {
  SceneProp prop;
  prop.kind = PropKindOf(p);
  prop.height_m = PositiveOf(p, "height_m", prop.height_m);
  prop.color = ColorOf(p, "color", prop.color);
  if (prop.kind == PropKind::kPole) {
    prop.min_xy = Vec2Of(p, "center_xy");
    prop.max_xy = prop.min_xy;
    prop.radius_m = PositiveOf(p, "radius_m", prop.radius_m);
  } else {
    prop.min_xy = Vec2Of(p, "min_xy");
    prop.max_xy = Vec2Of(p, "max_xy");
    CheckFootprint(p, prop.min_xy, prop.max_xy);
  }
  return prop;
}

GroundArea GroundAreaFromJson(const JsonView& a) {
  GroundArea area;
  area.kind = GroundKindOf(a);
  area.min_xy = Vec2Of(a, "min_xy");
  area.max_xy = Vec2Of(a, "max_xy");
  CheckFootprint(a, area.min_xy, area.max_xy);
  area.tile_m = PositiveOf(a, "tile_m", area.tile_m);
  return area;
}

GroundStrip GroundStripFromJson(const JsonView& s) {
  GroundStrip strip;
  strip.kind = GroundKindOf(s);
  strip.polyline = PolylineOf(s.Member("polyline"));
  if (strip.polyline.empty()) s.Fail("polyline", "must have at least one point");
  strip.width_m = PositiveOf(s, "width_m", strip.width_m);
  strip.center_line = s.BoolOr("center_line", false);
  return strip;
}

}  // namespace

Scene SceneFromJson(const nlohmann::json& json, const std::string& file_name) {
  const JsonView root(json, file_name);
  if (!root.IsObject()) root.Fail("a scene file must be a JSON object");
  if (root.StringOr("format", "viewseq-scene") != "viewseq-scene") {
    root.Fail("format", "must be 'viewseq-scene'");
  }
  const int version = root.Int("version");
  if (version != kSceneFormatVersion) {
    root.Fail("version", "unsupported version " + std::to_string(version) + " (expected " +
                             std::to_string(kSceneFormatVersion) + ")");
  }
  Scene scene;
  scene.name = root.StringOr("name", "scene");
  scene.seed = SeedOf(root, "seed", 1);
  scene.min_xy = Vec2Of(root, "min_xy");
  scene.max_xy = Vec2Of(root, "max_xy");
  CheckFootprint(root, scene.min_xy, scene.max_xy);
  scene.lawn_color = ColorOf(root, "lawn_color", scene.lawn_color);
  if (root.Has("sky")) {
    const JsonView sky = root.Object("sky");
    scene.sky.cloud_seed = SeedOf(sky, "cloud_seed", scene.sky.cloud_seed);
    scene.sky.cloud_height_m = PositiveOf(sky, "cloud_height_m", scene.sky.cloud_height_m);
    scene.sky.cloud_scale_m = PositiveOf(sky, "cloud_scale_m", scene.sky.cloud_scale_m);
  }
  const JsonView buildings = root.Array("buildings");
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    scene.buildings.push_back(BuildingFromJson(buildings.At(i), i));
  }
  const JsonView trees = root.Array("trees");
  for (std::size_t i = 0; i < trees.size(); ++i) {
    scene.trees.push_back(TreeFromJson(trees.At(i), i));
  }
  const JsonView props = root.Array("props");
  for (std::size_t i = 0; i < props.size(); ++i) {
    scene.props.push_back(PropFromJson(props.At(i)));
  }
  if (root.Has("ground_areas")) {
    const JsonView areas = root.Array("ground_areas");
    for (std::size_t i = 0; i < areas.size(); ++i) {
      scene.ground_areas.push_back(GroundAreaFromJson(areas.At(i)));
    }
  }
  if (root.Has("ground_strips")) {
    const JsonView strips = root.Array("ground_strips");
    for (std::size_t i = 0; i < strips.size(); ++i) {
      scene.ground_strips.push_back(GroundStripFromJson(strips.At(i)));
    }
  }
  if (root.Has("routes")) {
    const JsonView routes = root.Object("routes");
    for (const auto& item : routes.value().items()) {
      const JsonView line = routes.Member(item.key());
      std::vector<Eigen::Vector2d> route = PolylineOf(line);
      if (route.size() < 2) line.Fail("a route needs at least two points");
      scene.routes[item.key()] = std::move(route);
    }
  }
  return scene;
}

void SaveSceneJson(const Scene& scene, const std::filesystem::path& path) {
  WriteJsonFileAtomically(path, SceneToJson(scene));
}

Scene LoadSceneJson(const std::filesystem::path& path) {
  return SceneFromJson(ReadJsonFile(path), path.string());
}

std::vector<std::string> BuiltInWorldNames() { return {"campus"}; }

Scene ResolveWorld(const std::string& name_or_json_path) {
  if (name_or_json_path == "campus") return BuildCampusScene(1);
  const std::filesystem::path path(name_or_json_path);
  std::error_code error;
  if (std::filesystem::is_regular_file(path, error)) return LoadSceneJson(path);
  if (path.extension() == ".json") {
    throw InputError(path.string(), 0, "", "scene file does not exist");
  }
  throw InputError("unknown world '" + name_or_json_path + "' (built-in worlds: " +
                   JoinNames(BuiltInWorldNames()) + "; or give a scene .json file)");
}

std::vector<Eigen::Vector2d> SceneRoute(const Scene& scene, const std::string& name) {
  auto it = scene.routes.find(name);
  if (it != scene.routes.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& [route_name, line] : scene.routes) names.push_back(route_name);
  throw InputError("unknown route '" + name + "' in world '" + scene.name +
                   "' (routes: " + (names.empty() ? "none" : JoinNames(names)) + ")");
}

double PolylineLength(const std::vector<Eigen::Vector2d>& polyline) {
  double length = 0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    length += (polyline[i] - polyline[i - 1]).norm();
  }
  return length;
}

double DistanceToPolyline(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& line) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  double best = (point - line.front()).norm();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d a = line[i - 1], ab = line[i] - line[i - 1];
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0 ? std::clamp((point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (point - (a + t * ab)).norm());
  }
  return best;
}

double SceneMaxHeight(const Scene& scene) {
  double height = 0;
  for (const auto& b : scene.buildings) height = std::max(height, b.height_m);
  for (const auto& t : scene.trees) {
    height = std::max({height, t.trunk_height_m, t.crown_center.z() + t.crown_radii.z()});
  }
  for (const auto& p : scene.props) height = std::max(height, p.height_m);
  return height;
}

}  // namespace viewseq

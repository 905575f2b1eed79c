// manifest.json <-> RoutePackageManifest (docs/formats.md, "Route package").
#include <cmath>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/camera_json.h"
#include "engine/io/json_util.h"
#include "engine/package/route_package.h"
#include "engine/package/sha256.h"
#include "engine/package/zip_archive.h"

namespace viewseq {
namespace {

using nlohmann::json;

// An integer field of at least `min_value` (and at most 10^9: counts and sizes of a package).
int IntAtLeast(const JsonView& view, const std::string& key, int min_value) {
  const int number = view.Int(key);
  if (number < min_value || number > 1000000000) {
    view.Fail(key, "must be an integer of at least " + std::to_string(min_value));
  }
  return number;
}

// An array of exactly `size` finite numbers.
std::vector<double> Numbers(const JsonView& view, const std::string& key, std::size_t size) {
  const JsonView array = view.Array(key);
  if (array.size() != size) view.Fail(key, "must hold " + std::to_string(size) + " numbers");
  std::vector<double> numbers;
  for (std::size_t i = 0; i < size; ++i) numbers.push_back(array.DoubleAt(i));
  return numbers;
}

std::string CheckedName(const JsonView& view, const std::string& key) {
  const std::string name = view.String(key);
  if (!IsSafeArchiveEntryName(name) || name.back() == '/') {
    view.Fail(key, "'" + name + "' is not a safe relative file name inside the package");
  }
  return name;
}

// One entry of the manifest's "locations", the index-th.
PackageLocation LocationFromJson(const JsonView& l, std::size_t index) {
  if (!l.IsObject()) l.Fail("must be an object");
  PackageLocation location;
  location.id = IntAtLeast(l, "id", 0);
  if (location.id != static_cast<int>(index)) {
    l.Fail("id", "must be " + std::to_string(index) + " (ids are 0..n-1 in route order)");
  }
  location.name = l.String("name");
  location.position_index = IntAtLeast(l, "position_index", 0);
  const JsonView pose = l.Object("world_from_cam");
  const auto t = Numbers(pose, "translation", 3);
  const auto q = Numbers(pose, "rotation_xyzw", 4);
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (std::abs(rotation.norm() - 1.0) > 1e-3) {
    pose.Fail("rotation_xyzw", "must be a unit quaternion");
  }
  location.world_from_cam = Rigid3d(rotation, Eigen::Vector3d(t[0], t[1], t[2]));
  location.heading_rad = l.Double("heading_rad");
  location.distance_along_route_m = l.Double("distance_along_route_m");
  location.at_turn = l.Bool("at_turn");
  const JsonView views = l.Array("views");
  for (std::size_t v = 0; v < views.size(); ++v) {
    const JsonView view = views.At(v);
    if (!view.value().is_string()) view.Fail("must be a file name");
    const std::string name = view.AsString();
    if (!IsSafeArchiveEntryName(name) || name.back() == '/') {
      view.Fail("'" + name + "' is not a safe relative file name inside the package");
    }
    location.view_files.push_back(name);
  }
  location.model_file = CheckedName(l, "model");
  return location;
}

// The manifest's "files": entry name -> SHA-256 of every entry but the manifest.
std::map<std::string, std::string> ChecksumsFromJson(const JsonView& files) {
  std::map<std::string, std::string> checksums;
  for (const auto& [name, value] : files.value().items()) {
    if (!IsSafeArchiveEntryName(name) || name.back() == '/') {
      files.Fail(name, "'" + name + "' is not a safe relative file name inside the package");
    }
    if (name == kRoutePackageManifestName) files.Fail(name, "the manifest cannot list itself");
    const JsonView entry = files.Object(name);
    const std::string sha = entry.String("sha256");
    if (!IsSha256Hex(sha)) entry.Fail("sha256", "must be 64 lowercase hex digits");
    checksums[name] = sha;
  }
  return checksums;
}

// The manifest's "feature_scaling": the recogniser's per-feature bounds.
PackageFeatureScaling FeatureScalingFromJson(const JsonView& scaling) {
  PackageFeatureScaling s;
  s.target_lower = scaling.Double("target_lower");
  s.target_upper = scaling.Double("target_upper");
  if (!(s.target_lower < s.target_upper)) {
    scaling.Fail("target_upper", "must exceed target_lower");
  }
  const JsonView features = scaling.Array("features");
  for (std::size_t i = 0; i < features.size(); ++i) {
    const JsonView feature = features.At(i);
    s.feature_names.push_back(feature.String("name"));
    s.lower.push_back(feature.Double("lower"));
    s.upper.push_back(feature.Double("upper"));
    if (s.upper.back() < s.lower.back()) {
      feature.Fail("upper", "must not be below lower");
    }
  }
  return s;
}

}  // namespace

json ManifestToJson(const RoutePackageManifest& m) {
  json j;
  j["format"] = m.format_name;
  j["version"] = std::to_string(m.version_major) + "." + std::to_string(m.version_minor);
  j["created_utc"] = m.created_utc;
  j["generator"] = m.generator;
  json polyline = json::array();
  for (const Eigen::Vector2d& p : m.route_polyline) polyline.push_back({p.x(), p.y()});
  j["route"] = {{"name", m.route_name}, {"polyline_xy_m", polyline}};
  if (m.placement_spacing_m) j["route"]["placement_spacing_m"] = *m.placement_spacing_m;
  json locations = json::array();
  for (const PackageLocation& l : m.locations) {
    const Eigen::Quaterniond& q = l.world_from_cam.rotation;
    const Eigen::Vector3d& t = l.world_from_cam.translation;
    locations.push_back({{"id", l.id},
                         {"name", l.name},
                         {"position_index", l.position_index},
                         {"world_from_cam",
                          {{"translation", {t.x(), t.y(), t.z()}},
                           {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}}}},
                         {"heading_rad", l.heading_rad},
                         {"distance_along_route_m", l.distance_along_route_m},
                         {"at_turn", l.at_turn},
                         {"views", l.view_files},
                         {"model", l.model_file}});
  }
  j["locations"] = locations;
  j["camera"] = CameraToJson(m.camera);
  const PackageWindowGrid& g = m.window_grid;
  j["window_grid"] = {{"image_width", g.image_width},
                      {"image_height", g.image_height},
                      {"cols", g.cols},
                      {"rows", g.rows},
                      {"window_width_px", g.window_width_px},
                      {"window_height_px", g.window_height_px}};
  json classes = json::array();
  for (ObjectClass c : m.object_classes) {
    classes.push_back({{"id", static_cast<int>(c)}, {"name", std::string(ObjectClassName(c))}});
  }
  j["object_classes"] = classes;
  json features = json::array();
  const PackageFeatureScaling& s = m.feature_scaling;
  for (std::size_t i = 0; i < s.lower.size(); ++i) {
    features.push_back({{"name", i < s.feature_names.size() ? s.feature_names[i] : ""},
                        {"lower", s.lower[i]},
                        {"upper", i < s.upper.size() ? s.upper[i] : 0.0}});
  }
  j["feature_scaling"] = {
      {"target_lower", s.target_lower}, {"target_upper", s.target_upper}, {"features", features}};
  j["object_model"] = m.object_model_file;
  j["location_feature_dim"] = m.location_feature_dim;
  j["view_method"] = m.view_method;
  j["source_map_id"] = m.source_map_id;
  j["localization"] = m.localization;
  j["evaluation"] = m.evaluation;
  if (!m.settings.is_null()) j["settings"] = m.settings;
  json files = json::object();
  for (const auto& [name, sha] : m.checksums) files[name] = {{"sha256", sha}};
  j["files"] = files;
  return j;
}

namespace {

// "version": MAJOR.MINOR of this reader's major version.
void VersionFromJson(const JsonView& f, RoutePackageManifest* m) {
  const std::string version = f.String("version");
  int major = -1, minor = -1;
  char dot = 0;
  std::istringstream in(version);
  std::string rest;
  if (!(in >> major >> dot >> minor) || dot != '.' || major < 0 || minor < 0 || (in >> rest)) {
    f.Fail("version", "'" + version + "' is not MAJOR.MINOR");
  }
  if (major != kRoutePackageVersionMajor) {
    f.Fail("version", "unsupported package format version " + version + " (this reader reads " +
                          std::to_string(kRoutePackageVersionMajor) +
                          ".x; a different major version is incompatible)");
  }
  m->version_major = major;
  m->version_minor = minor;
}

// "route": its name, polyline and (from 1.2) the placement spacing.
void RouteFromJson(const JsonView& route, RoutePackageManifest* m) {
  m->route_name = route.String("name");
  const JsonView polyline = route.Array("polyline_xy_m");
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const JsonView p = polyline.At(i);
    if (!p.IsArray() || p.size() != 2) p.Fail("must be an [x, y] pair");
    m->route_polyline.emplace_back(p.DoubleAt(0), p.DoubleAt(1));
  }
  if (route.Has("placement_spacing_m")) {
    const double spacing = route.Double("placement_spacing_m");
    if (!(spacing > 0) || !std::isfinite(spacing)) {
      route.Fail("placement_spacing_m", "must be a positive number of metres");
    }
    m->placement_spacing_m = spacing;
  }
}

PackageWindowGrid WindowGridFromJson(const JsonView& grid) {
  PackageWindowGrid g;
  g.image_width = IntAtLeast(grid, "image_width", 1);
  g.image_height = IntAtLeast(grid, "image_height", 1);
  g.cols = IntAtLeast(grid, "cols", 1);
  g.rows = IntAtLeast(grid, "rows", 1);
  g.window_width_px = IntAtLeast(grid, "window_width_px", 1);
  g.window_height_px = IntAtLeast(grid, "window_height_px", 1);
  return g;
}

std::vector<ObjectClass> ObjectClassesFromJson(const JsonView& classes) {
  std::vector<ObjectClass> out;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const JsonView c = classes.At(i);
    const int id = IntAtLeast(c, "id", 1);
    const std::string name = c.String("name");
    const auto by_name = ObjectClassFromName(name);
    if (!by_name || static_cast<int>(*by_name) != id || *by_name == ObjectClass::kVoid) {
      c.Fail("name", "'" + name + "' with id " + std::to_string(id) +
                         " is not an object class of this reader");
    }
    out.push_back(*by_name);
  }
  return out;
}

// An entry that is an object or null: "evaluation" must be present, "settings" (1.3) may be
// absent.
json ObjectOrNull(const json& j, const JsonView& f, const char* key, bool required) {
  if (!j.contains(key)) {
    if (required) f.Fail(key, "is missing");
    return nullptr;
  }
  const json& value = j[key];
  if (!value.is_null() && !value.is_object()) f.Fail(key, "must be an object or null");
  return value;
}

}  // namespace

RoutePackageManifest ManifestFromJson(const json& j, const std::string& source) {
  const JsonView f(j, source);
  if (!f.IsObject()) f.Fail("the manifest must be an object");
  RoutePackageManifest m;
  m.format_name = f.String("format");
  if (m.format_name != kRoutePackageFormatName) {
    f.Fail("format", "is '" + m.format_name + "', expected '" +
                         std::string(kRoutePackageFormatName) + "' (not a route package)");
  }
  VersionFromJson(f, &m);
  m.created_utc = f.String("created_utc");
  m.generator = f.String("generator");
  RouteFromJson(f.Object("route"), &m);
  const JsonView locations = f.Array("locations");
  if (locations.size() == 0) f.Fail("locations", "a package needs at least one location");
  for (std::size_t i = 0; i < locations.size(); ++i) {
    m.locations.push_back(LocationFromJson(locations.At(i), i));
  }
  m.camera = CameraFromJson(f.Object("camera"));
  m.window_grid = WindowGridFromJson(f.Object("window_grid"));
  m.object_classes = ObjectClassesFromJson(f.Array("object_classes"));
  m.feature_scaling = FeatureScalingFromJson(f.Object("feature_scaling"));
  m.object_model_file = CheckedName(f, "object_model");
  m.location_feature_dim = IntAtLeast(f, "location_feature_dim", 1);
  m.view_method = f.String("view_method");
  m.source_map_id = f.String("source_map_id");
  m.localization = f.Object("localization").value();
  m.evaluation = ObjectOrNull(j, f, "evaluation", true);
  m.settings = ObjectOrNull(j, f, "settings", false);
  m.checksums = ChecksumsFromJson(f.Object("files"));
  return m;
}

}  // namespace viewseq

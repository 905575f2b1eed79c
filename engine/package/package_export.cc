#include "engine/package/package_export.h"

#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/package/package_internal.h"

namespace viewseq {
namespace {

std::string ViewEntryName(const std::string& location_id, int view) {
  char name[32];
  std::snprintf(name, sizeof(name), "%02d.png", view);
  return "views/" + location_id + "/" + name;
}

bool LocationIdIsSafe(const std::string& id) {
  if (id.empty() || id == "." || id == "..") return false;
  for (char c : id) {
    if (c == '/' || c == '\\' || c == '\0') return false;
  }
  return true;
}

}  // namespace

MarkovFilterOptions FilterOptionsFromJson(const nlohmann::json& json, const std::string& source) {
  MarkovFilterOptions options;
  if (json.is_null()) return options;
  if (!json.is_object()) throw InputError(source, 0, "localization.filter", "must be an object");
  auto number = [&](const char* key, double& value) {
    if (!json.contains(key)) return;
    if (!json[key].is_number()) {
      throw InputError(source, 0, std::string("localization.filter.") + key, "must be a number");
    }
    value = json[key].get<double>();
  };
  number("p_stay", options.p_stay);
  number("p_advance", options.p_advance);
  number("likelihood_floor", options.likelihood_floor);
  number("nonzero_epsilon", options.nonzero_epsilon);
  if (json.contains("wrap_around")) {
    if (!json["wrap_around"].is_boolean()) {
      throw InputError(source, 0, "localization.filter.wrap_around", "must be true or false");
    }
    options.wrap_around = json["wrap_around"].get<bool>();
  }
  try {
    options.Check();
  } catch (const OptionsError& e) {
    throw InputError(source, 0, "localization.filter", e.what());
  }
  return options;
}

namespace {

[[noreturn]] void FailExport(const std::string& problem) {
  throw InputError("route package: " + problem);
}

// The trained parts must belong together: one model per location, views for each, one window
// grid that fits the pinhole camera.
void CheckTrainedRoute(const TrainedRoute& t) {
  if (!t.recognizer || !t.recognizer->IsTrained())
    FailExport("the object recogniser is not trained");
  if (!t.models || t.models->LocationCount() == 0)
    FailExport("the location models are not trained");
  const int n = static_cast<int>(t.locations.size());
  if (t.models->LocationCount() != n) {
    FailExport("there are " + std::to_string(t.models->LocationCount()) + " location models for " +
               std::to_string(n) + " locations");
  }
  if (static_cast<int>(t.views.size()) != n) {
    FailExport("there are views for " + std::to_string(t.views.size()) + " locations, not " +
               std::to_string(n));
  }
  const WindowGrid& grid = t.recognizer->grid();
  if (!(t.models->grid() == grid)) {
    FailExport("the location models use the window grid " + t.models->grid().ToString() +
               " but the recogniser uses " + grid.ToString());
  }
  if (!grid.Fits(cv::Size(t.camera.width(), t.camera.height()))) {
    FailExport("the window grid " + grid.ToString() + " does not fit the camera " +
               t.camera.ToString());
  }
  if (t.camera.model() != CameraModel::kPinhole) FailExport("the views' camera must be pinhole");
}

// The manifest's fields other than the locations and checksums.
RoutePackageManifest ManifestOf(const TrainedRoute& t) {
  RoutePackageManifest m;
  const WindowGrid& grid = t.recognizer->grid();
  m.generator = t.generator;
  m.route_name = t.route.name;
  m.route_polyline = t.route.vertices;
  m.placement_spacing_m = t.placement_spacing_m;
  m.camera = t.camera;
  m.window_grid = {grid.image_width, grid.image_height, grid.cols(),
                   grid.rows(),      grid.window_px,    grid.window_px};
  m.object_classes.assign(kObjectClasses.begin(), kObjectClasses.end());
  const FeatureScaling& scaling = t.recognizer->scaling();
  m.feature_scaling.feature_names = t.recognizer->features().Names();
  m.feature_scaling.lower = scaling.lower;
  m.feature_scaling.upper = scaling.upper;
  m.object_model_file = std::string(kPackageObjectModel);
  m.location_feature_dim = t.models->Dimension();
  m.view_method = t.view_method;
  m.source_map_id = t.source_map_id;
  m.evaluation = t.evaluation;
  m.settings = t.settings;
  m.localization = {{"filter", t.filter.ToJson()},
                    {"location_models", t.models->MetadataJson()},
                    {"location_models_dir", std::string(kPackageLocationModelsDir)},
                    {"recognizer", t.recognizer->MetadataJson()},
                    {"camera_height_m", t.route.camera_height_m}};
  return m;
}

// The models, saved through the modules' own Save into `folder` so that the package holds
// exactly the files their Load reads: the recogniser's two files and locations.json are added
// to `contents`; returns the location models' folder, whose model files the locations take.
std::filesystem::path PackModels(const TrainedRoute& t, const std::filesystem::path& folder,
                                 RoutePackageContents& contents) {
  const RoutePackageManifest& m = contents.manifest;
  t.recognizer->Save(folder / "objects.svm");
  contents.files[m.object_model_file] = ReadFileToString(folder / "objects.svm");
  contents.files[m.object_model_file + ".json"] = ReadFileToString(folder / "objects.svm.json");
  const std::filesystem::path models_dir = folder / "locations";
  t.models->Save(models_dir);
  contents.files[std::string(kPackageLocationModelsDir) + "/locations.json"] =
      ReadFileToString(models_dir / "locations.json");
  // Non-const access: a missing key reads as null (and fails below).
  const nlohmann::json& model_files = contents.manifest.localization["location_models"]["models"];
  if (!model_files.is_array() || model_files.size() != t.locations.size()) {
    FailExport("the location models' metadata does not list one model per location");
  }
  return models_dir;
}

// Location `l` of the manifest with its views (PNG) and model file added to `contents`.
PackageLocation PackLocation(const TrainedRoute& t, int l, const std::filesystem::path& models_dir,
                             RoutePackageContents& contents) {
  const Location& location = t.locations[l];
  if (!LocationIdIsSafe(location.id))
    FailExport("location id '" + location.id + "' is not a file name");
  PackageLocation p;
  p.id = l;
  p.name = location.id;
  p.position_index = location.position_index;
  p.world_from_cam = location.world_from_cam;
  p.heading_rad = location.heading_rad;
  p.distance_along_route_m = location.arc_length_m;
  p.at_turn = !location.id.empty() && (location.id.back() == 'a' || location.id.back() == 'b');
  if (t.views[l].empty()) FailExport("location " + location.id + " has no views");
  for (std::size_t v = 0; v < t.views[l].size(); ++v) {
    const cv::Mat& view = t.views[l][v];
    if (view.empty() || view.type() != CV_8UC3 || view.cols != t.camera.width() ||
        view.rows != t.camera.height()) {
      FailExport("view " + std::to_string(v) + " of location " + location.id +
                 " is not a colour image of the camera's size");
    }
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", view, png)) FailExport("cannot encode a view as PNG");
    const std::string name = ViewEntryName(location.id, static_cast<int>(v));
    contents.files[name] = std::string(png.begin(), png.end());
    p.view_files.push_back(name);
  }
  const std::string model_name =
      contents.manifest.localization["location_models"]["models"][l].get<std::string>();
  p.model_file = std::string(kPackageLocationModelsDir) + "/" + model_name;
  contents.files[p.model_file] = ReadFileToString(models_dir / model_name);
  return p;
}

}  // namespace

RoutePackageContents BuildRoutePackageContents(const TrainedRoute& t, const Progress& progress) {
  CheckTrainedRoute(t);
  RoutePackageContents contents;
  contents.manifest = ManifestOf(t);
  const package_internal::TemporaryFolder folder("export");
  const std::filesystem::path models_dir = PackModels(t, folder.path(), contents);
  const int n = static_cast<int>(t.locations.size());
  for (int l = 0; l < n; ++l) {
    progress.Update(static_cast<double>(l) / n, "packing views");
    contents.manifest.locations.push_back(PackLocation(t, l, models_dir, contents));
  }
  progress.Update(1.0, "packing views");
  ValidateRoutePackage(contents, "route package");
  return contents;
}

}  // namespace viewseq

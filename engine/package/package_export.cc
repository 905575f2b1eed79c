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

RoutePackageContents BuildRoutePackageContents(const TrainedRoute& t, const Progress& progress) {
  auto fail = [](const std::string& problem) { throw InputError("route package: " + problem); };
  if (!t.recognizer || !t.recognizer->IsTrained()) fail("the object recogniser is not trained");
  if (!t.models || t.models->LocationCount() == 0) fail("the location models are not trained");
  const int n = static_cast<int>(t.locations.size());
  if (t.models->LocationCount() != n) {
    fail("there are " + std::to_string(t.models->LocationCount()) + " location models for " +
         std::to_string(n) + " locations");
  }
  if (static_cast<int>(t.views.size()) != n) {
    fail("there are views for " + std::to_string(t.views.size()) + " locations, not " +
         std::to_string(n));
  }
  const WindowGrid& grid = t.recognizer->grid();
  if (!(t.models->grid() == grid)) {
    fail("the location models use the window grid " + t.models->grid().ToString() +
         " but the recogniser uses " + grid.ToString());
  }
  if (!grid.Fits(cv::Size(t.camera.width(), t.camera.height()))) {
    fail("the window grid " + grid.ToString() + " does not fit the camera " + t.camera.ToString());
  }
  if (t.camera.model() != CameraModel::kPinhole) fail("the views' camera must be pinhole");

  RoutePackageContents contents;
  RoutePackageManifest& m = contents.manifest;
  m.generator = t.generator;
  m.route_name = t.route.name;
  m.route_polyline = t.route.vertices;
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
  m.localization = {{"filter", t.filter.ToJson()},
                    {"location_models", t.models->MetadataJson()},
                    {"location_models_dir", std::string(kPackageLocationModelsDir)},
                    {"recognizer", t.recognizer->MetadataJson()},
                    {"camera_height_m", t.route.camera_height_m}};

  // Models go through the modules' own Save so that the package holds exactly the files
  // their Load reads.
  const package_internal::TemporaryFolder folder("export");
  t.recognizer->Save(folder.path() / "objects.svm");
  contents.files[m.object_model_file] = ReadFileToString(folder.path() / "objects.svm");
  contents.files[m.object_model_file + ".json"] =
      ReadFileToString(folder.path() / "objects.svm.json");
  const std::filesystem::path models_dir = folder.path() / "locations";
  t.models->Save(models_dir);
  const std::string models_prefix = std::string(kPackageLocationModelsDir) + "/";
  contents.files[models_prefix + "locations.json"] =
      ReadFileToString(models_dir / "locations.json");
  const nlohmann::json& model_files = m.localization["location_models"]["models"];
  if (!model_files.is_array() || static_cast<int>(model_files.size()) != n) {
    fail("the location models' metadata does not list one model per location");
  }

  for (int l = 0; l < n; ++l) {
    progress.Update(static_cast<double>(l) / n, "packing views");
    const Location& location = t.locations[l];
    if (!LocationIdIsSafe(location.id))
      fail("location id '" + location.id + "' is not a file name");
    PackageLocation p;
    p.id = l;
    p.name = location.id;
    p.position_index = location.position_index;
    p.world_from_cam = location.world_from_cam;
    p.heading_rad = location.heading_rad;
    p.distance_along_route_m = location.arc_length_m;
    p.at_turn = !location.id.empty() && (location.id.back() == 'a' || location.id.back() == 'b');
    if (t.views[l].empty()) fail("location " + location.id + " has no views");
    for (std::size_t v = 0; v < t.views[l].size(); ++v) {
      const cv::Mat& view = t.views[l][v];
      if (view.empty() || view.type() != CV_8UC3 || view.cols != t.camera.width() ||
          view.rows != t.camera.height()) {
        fail("view " + std::to_string(v) + " of location " + location.id +
             " is not a colour image of the camera's size");
      }
      std::vector<unsigned char> png;
      if (!cv::imencode(".png", view, png)) fail("cannot encode a view as PNG");
      const std::string name = ViewEntryName(location.id, static_cast<int>(v));
      contents.files[name] = std::string(png.begin(), png.end());
      p.view_files.push_back(name);
    }
    const std::string model_name = model_files[l].get<std::string>();
    p.model_file = models_prefix + model_name;
    contents.files[p.model_file] = ReadFileToString(models_dir / model_name);
    m.locations.push_back(std::move(p));
  }
  progress.Update(1.0, "packing views");
  ValidateRoutePackage(contents, "route package");
  return contents;
}

}  // namespace viewseq

#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/localization/location_models.h"
#include "engine/localization/markov_filter.h"
#include "engine/package/route_package.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"

namespace viewseq {

// The trained parts of one route for one view method, as the experiment, the command line or
// the studio hold them: what a route package is made from.
struct TrainedRoute {
  Route route;
  std::vector<Location> locations;
  Camera camera;  // pinhole camera of the views
  std::shared_ptr<const ObjectRecognizer> recognizer;
  std::shared_ptr<const LocationModels> models;
  MarkovFilterOptions filter;
  // views[l]: the training views of location l (CV_8UC3, camera size), in route order.
  std::vector<std::vector<cv::Mat>> views;
  std::string view_method = "proposed";
  std::optional<double> placement_spacing_m;  // the spacing the locations were placed at
  std::string source_map_id;
  nlohmann::json evaluation;          // figures of the training run, or null
  nlohmann::json settings;            // the pipeline settings tree that made it, or null
  std::string generator = "viewseq";  // "viewseq 0.1.0"
};

// Package entry names used by the exporter.
inline constexpr std::string_view kPackageObjectModel = "models/objects.svm";
inline constexpr std::string_view kPackageLocationModelsDir = "models/locations";

// Turns trained parts into package contents: views as PNG (views/<location id>/NN.png), the
// recogniser as models/objects.svm (+ .json: grid, features, scaling) and the location SVMs as
// models/locations/ (one libsvm model per location + locations.json), and the manifest. Checks
// that recogniser, models, views and camera agree (grid, location count, image sizes). Throws
// InputError naming what disagrees, CancelledError.
RoutePackageContents BuildRoutePackageContents(const TrainedRoute& trained,
                                               const Progress& progress = {});

// Parses the Markov filter options a package carries (manifest "localization.filter"), with
// the defaults for absent fields. Throws InputError naming `source` and the field.
MarkovFilterOptions FilterOptionsFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace viewseq

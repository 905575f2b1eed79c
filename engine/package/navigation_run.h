#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/io/dataset.h"
#include "engine/localization/localization_metrics.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"

namespace viewseq {

// One image of a navigation-phase sequence.
struct NavigationInput {
  std::string name;  // shown in results: the path relative to the input folder
  std::filesystem::path image_path;
  std::optional<OdometrySample> odometry;
  std::optional<int> true_location;  // package location id, when known
};

struct NavigationInputOptions {
  // Ground truth from a dataset's groundtruth.tum: a frame belongs to the location whose
  // viewpoint is nearest, if within this distance and `truth_max_heading_deg` of its heading;
  // other frames are not scored.
  double truth_radius_m = 1.5;
  double truth_max_heading_deg = 30.0;
  void Check() const;
};

// Lists the inputs of `folder` in sequence order:
// - a dataset folder (dataset.json): its frames, with their odometry, and ground truth from
//   groundtruth.tum against the package's locations;
// - a folder of sub-folders named by package location (its id "P03" or its index "3"): the
//   images of each, locations in route order, images in name order, truth from the folder;
// - otherwise the images (.png, .jpg, .jpeg, .bmp, .tif, .tiff) of the folder in name order.
// `odometry_csv` (optional) gives one odometry row per image; `truth_csv` (optional) a CSV
// `frame,location` (frame = image name or 0-based index; location = id or index). Throws
// InputError naming file, line and field, IoError.
std::vector<NavigationInput> ListNavigationInputs(const std::filesystem::path& folder,
                                                  const RoutePackageManifest& manifest,
                                                  const std::filesystem::path& odometry_csv,
                                                  const std::filesystem::path& truth_csv,
                                                  const NavigationInputOptions& options = {});

struct LocalizeOptions {
  // Equirectangular inputs with odometry are cut looking along the route at the most likely
  // location (its heading minus the odometry yaw); without odometry at the image's centre.
  bool cut_along_route = true;
  void Check() const {}
};

// The navigation phase over a sequence and its figures.
struct LocalizeResult {
  std::vector<NavigationInput> inputs;
  std::vector<NavigationStep> steps;
  int scored_inputs = 0;                       // inputs with a true location
  std::optional<LocalizationMetrics> metrics;  // over the scored inputs, when any
  double seconds = 0;                          // wall time of the steps (decoding included)
  double FramesPerSecond() const { return seconds > 0 ? steps.size() / seconds : 0; }
};

// Runs `navigator` (reset first) over `inputs` in order: decode, PrepareImage, Step. Throws
// InputError naming an image that cannot be decoded, CancelledError.
LocalizeResult LocalizeSequence(RouteNavigator& navigator,
                                const std::vector<NavigationInput>& inputs,
                                const LocalizeOptions& options, const Progress& progress = {});

// Writes the per-frame result as CSV, atomically: `frame,image,best_location,best_id,
// best_belief,true_location,belief_<id>...` (true_location -1 when unknown). Throws IoError.
void WriteLocalizeCsv(const std::filesystem::path& path, const LocalizeResult& result,
                      const RoutePackageManifest& manifest);

// A short human summary: frames, rate, and the paper's two rates when scored.
std::string DescribeLocalizeResult(const LocalizeResult& result,
                                   const RoutePackageManifest& manifest);

}  // namespace viewseq

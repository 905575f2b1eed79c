#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/route/placement.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {

// The actual view at a pose (ground truth), e.g. from the synthetic world's renderer.
struct ActualView {
  cv::Mat image;   // CV_8UC3
  cv::Mat labels;  // CV_8UC1 ObjectClass ids; may be empty
};
// Must be safe to call from several threads at once.
using ActualViewFunction = std::function<ActualView(const Rigid3d& world_from_cam, const Camera&)>;

struct RouteViewsOptions {
  bool proposed = true;
  bool scaling = true;
  // Also generate the training viewpoints of every location (train_NN_*.png).
  bool training_views = false;
  PlacementOptions placement;
  int threads = 0;  // 0 = DefaultThreadCount()

  void Check() const;
};

// Figures of one location (one row of quality.csv).
struct LocationViewResult {
  Location location;
  double distance_to_acquisition_m = 0;  // from the nearest keyframe centre
  std::optional<ViewQuality> proposed;
  std::optional<ViewQuality> scaling;
  int proposed_unfilled_pixels = 0;
  int proposed_empty_windows = 0;
  double proposed_ms = 0;
};

struct RouteViewsResult {
  std::vector<LocationViewResult> locations;
  std::vector<std::string> warnings;
};

// Generates the views of every location into the folder `out_dir` (docs/formats.md,
// "Generated views folder"): per location `<id>/proposed.png`, `<id>/scaling.png`,
// `<id>/records.json`, and with `actual` also `<id>/actual.png`, label images and the
// quality table `quality.csv` + `quality.json` (per location and summarised). Locations are
// generated in parallel. The folder is staged and moved into place at the end, so a failed or
// cancelled job leaves an existing folder as it was. Throws CancelledError, IoError.
RouteViewsResult GenerateRouteViews(const ViewSynthesizer& proposed,
                                    const ScalingSynthesizer* scaling, const Route& route,
                                    const std::vector<Location>& locations,
                                    const RouteViewsOptions& options,
                                    const std::filesystem::path& out_dir,
                                    const ActualViewFunction& actual, const Progress& progress);

// Warnings about a route against a map: vertices outside the map's point bounds (grown by
// `margin_m`), route problems from ValidateRoute.
std::vector<std::string> CheckRouteAgainstMap(const Route& route, const Map& map,
                                              double margin_m = 20.0);

}  // namespace viewseq

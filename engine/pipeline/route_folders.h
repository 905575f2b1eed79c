#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/pipeline/experiment.h"
#include "engine/route/route.h"

namespace viewseq {

// Options of GenerateRouteFolders: the map the views are generated from, the world that
// renders actual views and test inputs (when there is one), the route and the experiment
// settings (view camera, placement, test traversal, seed).
struct RouteFoldersOptions {
  std::filesystem::path map_dir;
  std::filesystem::path dataset_dir;  // optional: the map's dataset, for its label images
  std::string world;  // optional: "campus" or a scene file; empty = real data (no actual views)
  Route route;
  ExperimentOptions experiment;
  // Separates the random draws of the test traversal of several routes of one seed.
  std::uint64_t test_stream = 1;

  // Throws OptionsError for an empty map folder or bad experiment settings.
  void Check() const;
};

struct RouteFoldersResult {
  std::filesystem::path views_dir;  // <out>/views
  std::filesystem::path test_dir;   // <out>/test; empty without a world
  std::size_t locations = 0;
  std::size_t views = 0;  // images written under views/
  bool has_actual = false;
  std::vector<std::string> warnings;  // CheckRouteAgainstMap
};

// The folders EvaluateRoute and the route package read, for one route (the studio's Jobs >
// Generate views), laid out as `viewseq demo` leaves them:
//   <out>/views/proposed/<location id>/NN.png, views/scaling/<location id>/NN.png
//   and with a world: views/actual/<location id>/NN.png + NN_labels.png (which train the
//   object recogniser) and test/<location id>/NN.png (the test traversal of
//   experiment.test_condition);
//   <out>/route.json: the route they were made for, with "spacing_m" (the placement spacing).
// NN are the location's training viewpoints (experiment.placement). `out` is replaced as a
// whole (staged, then moved into place): models and reports of an earlier evaluation, which no
// longer match the views, go with it, and a failed or cancelled job leaves it as it was.
// Throws OptionsError, InputError (a route with fewer than two locations, naming the route),
// IoError, CancelledError.
RouteFoldersResult GenerateRouteFolders(const RouteFoldersOptions& options,
                                        const std::filesystem::path& out,
                                        const Progress& progress = {});

}  // namespace viewseq

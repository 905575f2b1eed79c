#include "engine/pipeline/route_folders.h"

#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/pipeline/experiment_stages.h"
#include "engine/route/placement.h"
#include "engine/synthesis/route_views.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

std::string TwoDigits(int i) {
  char b[16];
  std::snprintf(b, sizeof(b), "%02d", i);
  return b;
}

// Inside a staged folder, so a plain write is enough: nothing is visible before Commit().
void WritePng(const fs::path& path, const cv::Mat& image) {
  fs::create_directories(path.parent_path());
  if (image.empty() || !cv::imwrite(path.string(), image)) {
    throw IoError("could not write " + path.string());
  }
}

std::vector<Location> PlaceAtLeastTwoLocations(const RouteFoldersOptions& options) {
  std::vector<Location> locations;
  const std::string source = "route '" + options.route.name + "'";
  try {
    locations = PlaceLocations(options.route, options.experiment.placement);
  } catch (const InputError& e) {
    throw InputError(source, 0, "vertices", e.what());
  }
  if (locations.size() < 2) {
    throw InputError(source, 0, "vertices",
                     "the route gives " + std::to_string(locations.size()) +
                         " location(s); localization needs at least two (draw a longer route "
                         "or lower its spacing)");
  }
  return locations;
}

// The training viewpoints of every location and the (location, viewpoint) pairs to write.
struct RouteViewJobs {
  std::vector<std::pair<int, int>> jobs;  // (location, viewpoint)
  std::vector<std::vector<Rigid3d>> viewpoints;
};

RouteViewJobs PlanRouteViews(const RouteFoldersOptions& options,
                             const std::vector<Location>& locations) {
  RouteViewJobs plan;
  std::vector<std::pair<int, int>>& jobs = plan.jobs;
  std::vector<std::vector<Rigid3d>>& viewpoints = plan.viewpoints;
  viewpoints.resize(locations.size());
  for (std::size_t l = 0; l < locations.size(); ++l) {
    viewpoints[l] = TrainingViewpoints(options.route, locations[l], options.experiment.placement);
    for (std::size_t v = 0; v < viewpoints[l].size(); ++v) {
      jobs.push_back({static_cast<int>(l), static_cast<int>(v)});
    }
  }
  return plan;
}

// What the view images are made with and where they go; `renderer` is null without a world.
struct RouteViewWriter {
  const ViewSynthesizer& proposed;
  const ScalingSynthesizer& scaling;
  const Renderer* renderer;
  const Camera& camera;
  const std::vector<Location>& locations;
  const fs::path views;
  std::uint64_t seed;
};

// Writes the proposed, scaling and (with a world) actual view of every job under views/.
void WriteRouteViews(const RouteViewWriter& writer, const RouteViewJobs& plan,
                     const Progress& view_progress) {
  const std::vector<std::pair<int, int>>& jobs = plan.jobs;
  const fs::path& views = writer.views;
  const Camera& camera = writer.camera;
  const Condition acquisition = ConditionPreset("acquisition");
  std::atomic<int> done{0};
  ParallelFor(jobs.size(), [&](std::size_t j) {
    const auto [l, v] = jobs[j];
    const Rigid3d& pose = plan.viewpoints[l][v];
    const std::string name = TwoDigits(v) + ".png";
    const std::string& id = writer.locations[l].id;
    WritePng(views / "proposed" / id / name, writer.proposed.Generate(pose, camera).image);
    WritePng(views / "scaling" / id / name, writer.scaling.Generate(pose, camera).image);
    if (writer.renderer) {
      RenderOptions render;
      render.threads = 1;
      render.noise_seed = HashMix(writer.seed, j);
      const RenderResult actual = writer.renderer->Render(camera, pose, acquisition, render);
      WritePng(views / "actual" / id / name, actual.color);
      WritePng(views / "actual" / id / (TwoDigits(v) + "_labels.png"), actual.labels);
    }
    view_progress.Update(static_cast<double>(++done) / jobs.size(), "generating views");
  });
}

// Renders the evaluation traversal and writes its inputs under test/, per true location.
void WriteTestInputs(const Renderer& renderer, const RouteFoldersOptions& options,
                     const Camera& camera, const std::vector<Location>& locations,
                     const fs::path& staging) {
  ExperimentData data;
  data.camera = camera;
  RenderTestTraversal(renderer, locations, options.route.camera_height_m, options.experiment,
                      options.test_stream, data);
  std::vector<int> per_location(locations.size(), 0);
  for (std::size_t i = 0; i < data.test_inputs.size(); ++i) {
    const int l = data.test_true_location[i];
    WritePng(staging / "test" / locations[l].id / (TwoDigits(per_location[l]++) + ".png"),
             data.test_inputs[i]);
  }
}

}  // namespace

void RouteFoldersOptions::Check() const {
  CheckOption(!map_dir.empty(), "map_dir", "must name a map folder");
  experiment.Check();
}

RouteFoldersResult GenerateRouteFolders(const RouteFoldersOptions& options, const fs::path& out,
                                        const Progress& progress) {
  options.Check();
  const ExperimentOptions& xo = options.experiment;
  progress.Update(0.0, "loading the map");
  const Map map = LoadMap(options.map_dir);
  std::optional<Dataset> dataset;
  if (!options.dataset_dir.empty() && fs::exists(options.dataset_dir / "dataset.json")) {
    dataset = ReadDataset(options.dataset_dir);
  }
  RouteFoldersResult result;
  result.warnings = CheckRouteAgainstMap(options.route, map);
  const std::vector<Location> locations = PlaceAtLeastTwoLocations(options);
  result.locations = locations.size();

  const Camera camera = Camera::PinholeFromHfov(xo.view_width, xo.view_height, xo.view_hfov_deg);
  const auto images = KeyframeImagesForMap(map, dataset ? &*dataset : nullptr);
  const ViewSynthesizer proposed(map, images, ExperimentSynthesisOptions(xo, camera));
  const ScalingSynthesizer scaling(map, images, ExperimentScalingOptions(xo, camera));
  progress.Update(0.05, "loading keyframe images");
  images->LoadAll();
  std::unique_ptr<Renderer> renderer;
  if (!options.world.empty()) {
    progress.Update(0.1, "building the world");
    renderer = std::make_unique<Renderer>(ResolveWorld(options.world));
  }
  result.has_actual = renderer != nullptr;

  AtomicDirectory staged(out);
  const RouteViewJobs plan = PlanRouteViews(options, locations);
  const RouteViewWriter writer{
      proposed, scaling, renderer.get(), camera, locations, staged.staging() / "views", xo.seed};
  WriteRouteViews(writer, plan, progress.Sub(0.1, renderer ? 0.8 : 1.0));
  result.views = plan.jobs.size() * (renderer ? 3 : 2);

  if (renderer) {
    progress.Update(0.8, "rendering the test inputs");
    WriteTestInputs(*renderer, options, camera, locations, staged.staging());
  }
  // What the views were made for, so that a later edit of the route shows they are stale.
  nlohmann::json made_for = RouteToJson(options.route);
  made_for["spacing_m"] = xo.placement.spacing_m;
  WriteFileAtomically(staged.staging() / "route.json", made_for.dump(1) + "\n");
  progress.Update(1.0, "saving the views");
  staged.Commit();
  result.views_dir = out / "views";
  if (renderer) result.test_dir = out / "test";
  return result;
}

}  // namespace viewseq

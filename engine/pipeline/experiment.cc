#include "engine/pipeline/experiment.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/pipeline/experiment_stages.h"
#include "engine/recognition/training_set.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "engine/world/simulator.h"

namespace viewseq {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Records the wall time of each stage into the report.
class StageClock {
 public:
  explicit StageClock(ExperimentReport& report) : report_(report), start_(Clock::now()) {}
  void Done(const std::string& stage) {
    report_.timings.push_back({stage, SecondsSince(start_)});
    LogInfo("experiment: " + stage + " took " + std::to_string(report_.timings.back().seconds) +
            " s");
    start_ = Clock::now();
  }

 private:
  ExperimentReport& report_;
  Clock::time_point start_;
};

// The acquisition run: an equirectangular camera driven along the acquisition road.
SimulationOptions AcquisitionSimulationOptions(const ExperimentOptions& options) {
  SimulationOptions sim;
  sim.camera = Camera::Equirectangular(options.acquisition_width, options.acquisition_height);
  sim.drive.spacing_m = options.acquisition_spacing_m;
  sim.max_frames = options.acquisition_frames;
  sim.write_depth = false;
  sim.seed = options.seed;
  sim.odometry.seed = options.seed;
  return sim;
}

// The map of the acquisition run by visual odometry, saved to report.map_dir; its mapping
// report (without the per-frame records) goes into the report.
Map BuildExperimentMap(const Dataset& dataset, const ExperimentOptions& options,
                       const Progress& progress, ExperimentReport& report) {
  MappingReport mapping_report;
  Map map = BuildMapFromSequence(dataset, options.mapping, progress.Sub(0.3, 0.5), &mapping_report);
  report.extra["mapping"] = mapping_report.ToJson();
  report.extra["mapping"].erase("frame_records");
  SaveMap(map, report.map_dir);
  return map;
}

// The test route and its locations, in map coordinates (the odometry starts at the true
// start pose, so the map frame is the world frame up to drift); the route is written to the
// work folder.
void PlaceTestRoute(const Scene& scene, double camera_height_m,
                    const std::filesystem::path& work_dir, const ExperimentOptions& options,
                    ExperimentReport& report) {
  report.route.name = "test";
  report.route.vertices = SceneRoute(scene, "test");
  report.route.camera_height_m = camera_height_m;
  report.route_file = work_dir / "test_route.json";
  WriteRoute(report.route_file, report.route);
  report.locations = PlaceLocations(report.route, options.placement);
  if (report.locations.size() < 2) {
    throw InputError(report.route_file.string(), 0, "vertices",
                     "the route gives fewer than two locations");
  }
}

// Each location's distance from the nearest keyframe of the map.
void AddDistancesToAcquisition(const Map& map, const std::vector<Location>& locations,
                               ExperimentData& data) {
  for (const Location& l : locations) {
    double best = std::numeric_limits<double>::infinity();
    for (const Keyframe& k : map.keyframes) {
      best = std::min(best, (k.world_from_cam.translation.head<2>() - l.position).norm());
    }
    data.distance_to_acquisition_m.push_back(best);
  }
}

// The training viewpoints of every location and the (location, viewpoint) pairs to render.
struct ViewJobs {
  std::vector<std::vector<Rigid3d>> viewpoints;
  std::vector<std::pair<int, int>> jobs;
};

// Plans the views and sizes data.views to hold them.
ViewJobs PlanViewJobs(const ExperimentReport& report, const ExperimentOptions& options,
                      ExperimentData& data) {
  const int n = static_cast<int>(report.locations.size());
  for (auto& m : data.views) m.assign(n, {});
  ViewJobs plan;
  std::vector<std::vector<Rigid3d>>& viewpoints = plan.viewpoints;
  viewpoints.resize(n);
  for (int l = 0; l < n; ++l) {
    viewpoints[l] = TrainingViewpoints(report.route, report.locations[l], options.placement);
    for (auto& m : data.views) m[l].resize(viewpoints[l].size());
  }
  std::vector<std::pair<int, int>>& jobs = plan.jobs;
  for (int l = 0; l < n; ++l) {
    for (int v = 0; v < static_cast<int>(viewpoints[l].size()); ++v) jobs.push_back({l, v});
  }
  return plan;
}

// What makes the three kinds of view: the actual world, the proposed method and scaling.
struct ViewGenerators {
  const Renderer& renderer;
  const Condition& condition;
  const ViewSynthesizer& proposed;
  const ScalingSynthesizer& scaling;
};

// Renders the actual, proposed and scaling view of every job into data.views; returns the
// window records of the proposed views.
std::vector<std::vector<WindowRecord>> GenerateViews(const ViewGenerators& generators,
                                                     const ViewJobs& plan,
                                                     const ExperimentOptions& options,
                                                     const Camera& camera, const Progress& progress,
                                                     ExperimentData& data) {
  const std::vector<std::pair<int, int>>& jobs = plan.jobs;
  RenderOptions render;
  render.threads = 1;
  // Per proposed view and window: the fill rule and whether the window is below the horizon
  // (views are level, so the horizon is the principal row), for the synthesis diagnosis.
  std::vector<std::vector<WindowRecord>> proposed_records(jobs.size());
  std::atomic<int> done{0};
  ParallelFor(jobs.size(), [&](std::size_t j) {
    const auto [l, v] = jobs[j];
    const Rigid3d& pose = plan.viewpoints[l][v];
    RenderOptions r = render;
    r.noise_seed = HashMix(options.seed, j);
    RenderResult actual = generators.renderer.Render(camera, pose, generators.condition, r);
    data.views[0][l][v] = {actual.color, actual.labels};
    GeneratedView p = generators.proposed.Generate(pose, camera);
    data.views[1][l][v] = {p.image, p.labels};
    proposed_records[j] = std::move(p.windows);
    GeneratedView s = generators.scaling.Generate(pose, camera);
    data.views[2][l][v] = {s.image, s.labels};
    progress.Update(0.5 + 0.2 * (++done) / jobs.size(), "views");
  });
  return proposed_records;
}

}  // namespace

const char* ViewMethodName(ViewMethod method) {
  switch (method) {
    case ViewMethod::kActual:
      return "actual";
    case ViewMethod::kProposed:
      return "proposed";
    case ViewMethod::kScaling:
      return "scaling";
  }
  return "actual";
}

void ExperimentOptions::Check() const {
  CheckOption(view_width >= 32 && view_height >= 24, "view_width/view_height",
              "must be at least 32x24");
  CheckOption(view_hfov_deg > 10 && view_hfov_deg < 170, "view_hfov_deg", "must be in (10, 170)");
  CheckOption(window_px >= 4 && window_px <= std::min(view_width, view_height), "window_px",
              "must be in [4, min(view size)]");
  CheckOption(acquisition_frames >= 0, "acquisition_frames", "must not be negative");
  CheckOption(acquisition_width >= 64 && acquisition_width == 2 * acquisition_height,
              "acquisition_width", "must be at least 64 and twice acquisition_height");
  CheckOption(acquisition_spacing_m > 0.05 && acquisition_spacing_m <= 2.0, "acquisition_spacing_m",
              "must be in (0.05, 2]");
  features.Check();
  recognizer.Check();
  location.Check();
  filter.Check();
  placement.Check();
  mapping.Check();
  synthesis.Check();
  scaling.Check();
  CheckOption(!recognizer_conditions.empty(), "recognizer_conditions", "must not be empty");
  // Conditions are world presets; a misspelt name must fail here, before minutes of
  // simulation, not when the recogniser images are rendered.
  const std::vector<std::string> presets = ConditionPresetNames();
  std::string preset_list;
  for (const std::string& p : presets) preset_list += (preset_list.empty() ? "" : ", ") + p;
  auto is_preset = [&](const std::string& name) {
    return std::find(presets.begin(), presets.end(), name) != presets.end();
  };
  for (const std::string& c : recognizer_conditions) {
    CheckOption(is_preset(c), "recognizer_conditions",
                "'" + c + "' is not a condition preset (" + preset_list + ")");
    // Training the recogniser on the evaluation traversal's condition would let it see the
    // test conditions; training on the held-out condition would make the held-out figures
    // meaningless.
    CheckOption(c != test_condition, "recognizer_conditions",
                "must not contain the evaluation condition '" + test_condition + "'");
    CheckOption(c != recognizer_test_condition, "recognizer_conditions",
                "must not contain the held-out condition '" + recognizer_test_condition + "'");
  }
  CheckOption(
      is_preset(recognizer_test_condition), "recognizer_test_condition",
      "'" + recognizer_test_condition + "' is not a condition preset (" + preset_list + ")");
  CheckOption(is_preset(test_condition), "test_condition",
              "'" + test_condition + "' is not a condition preset (" + preset_list + ")");
  CheckOption(recognizer_poses == "acquisition" || recognizer_poses == "campus", "recognizer_poses",
              "must be \"acquisition\" or \"campus\"");
  CheckOption(recognizer_route_clearance_m >= 0, "recognizer_route_clearance_m",
              "must not be negative");
  CheckOption(recognizer_jitter_copies >= 0 && recognizer_jitter_copies <= 10,
              "recognizer_jitter_copies", "must be in [0, 10]");
  recognizer_jitter.Check();
  CheckOption(recognizer_images_per_condition >= 1, "recognizer_images_per_condition",
              "must be at least 1");
  CheckOption(inputs_per_location >= 1, "inputs_per_location", "must be at least 1");
  CheckOption(input_spacing_m >= 0, "input_spacing_m", "must not be negative");
  CheckOption(std::abs(test_lateral_offset_m) < 5, "test_lateral_offset_m", "must be below 5 m");
  CheckOption(test_heading_jitter_deg >= 0 && test_heading_jitter_deg < 45,
              "test_heading_jitter_deg", "must be in [0, 45)");
}

nlohmann::json ExperimentOptions::ToJson() const {
  return {{"seed", seed},
          {"quick", quick},
          {"view_width", view_width},
          {"view_height", view_height},
          {"view_hfov_deg", view_hfov_deg},
          {"window_px", window_px},
          {"acquisition_width", acquisition_width},
          {"acquisition_height", acquisition_height},
          {"acquisition_spacing_m", acquisition_spacing_m},
          {"acquisition_frames", acquisition_frames},
          {"synthesis_method", SynthesisMethodName(synthesis_method)},
          {"synthesis", SynthesisOptionsToJson(synthesis)},
          {"mapping",
           {{"min_track_length", mapping.min_track_length},
            {"features_per_bucket", mapping.tracker.features_per_bucket},
            {"max_features", mapping.tracker.max_features},
            {"min_parallax_deg", mapping.min_parallax_deg}}},
          {"flow_points", mapping.flow_points ? mapping.flow.ToJson() : nlohmann::json(false)},
          {"features", features.ToJson()},
          {"recognizer", recognizer.ToJson()},
          {"location", location.ToJson()},
          {"filter", filter.ToJson()},
          {"placement",
           {{"spacing_m", placement.spacing_m},
            {"turn_threshold_deg", placement.turn_threshold_deg},
            {"training_views", placement.training_views},
            {"training_spacing_m", placement.training_spacing_m}}},
          {"recognizer_conditions", recognizer_conditions},
          {"recognizer_test_condition", recognizer_test_condition},
          {"recognizer_images_per_condition", recognizer_images_per_condition},
          {"recognizer_poses", recognizer_poses},
          {"recognizer_route_clearance_m", recognizer_route_clearance_m},
          {"recognizer_jitter_copies", recognizer_jitter_copies},
          {"recognizer_jitter", recognizer_jitter.ToJson()},
          {"test_condition", test_condition},
          {"test_lateral_offset_m", test_lateral_offset_m},
          {"test_heading_jitter_deg", test_heading_jitter_deg},
          {"inputs_per_location", inputs_per_location},
          {"input_spacing_m", input_spacing_m},
          {"sensitivity", sensitivity}};
}

ExperimentOptions ExperimentOptions::Quick() {
  ExperimentOptions o;
  o.quick = true;
  o.view_width = 160;
  o.view_height = 120;
  o.window_px = 10;
  o.acquisition_width = 512;
  o.acquisition_height = 256;
  o.acquisition_spacing_m = 0.6;
  o.recognizer_images_per_condition = 6;
  o.recognizer.max_training_samples = 1500;
  o.recognizer.svm.log2_c = {1, 3, 5};
  o.recognizer.svm.log2_gamma = {-5, -3, -1};
  return o;
}

ExperimentReport RunExperiment(const ExperimentOptions& options,
                               const std::filesystem::path& work_dir, const Progress& progress) {
  options.Check();
  const auto start = Clock::now();
  ExperimentReport report;
  report.options = options;
  StageClock clock(report);
  std::filesystem::create_directories(work_dir);

  progress.Update(0.0, "world");
  const Scene scene = BuildCampusScene(options.seed);
  const Renderer renderer(scene);
  const Condition acquisition_condition = ConditionPreset("acquisition");
  clock.Done("world");

  // Acquisition run along the acquisition road (omnidirectional camera, wheel odometry).
  report.dataset_dir = work_dir / "dataset";
  const SimulationOptions sim = AcquisitionSimulationOptions(options);
  SimulationResult simulation =
      SimulateAcquisition(scene, SceneRoute(scene, "acquisition"), acquisition_condition, sim,
                          report.dataset_dir, progress.Sub(0.0, 0.3));
  clock.Done("acquisition");

  // Map by visual odometry (not the ground-truth poses).
  report.map_dir = work_dir / "map";
  const Dataset dataset = ReadDataset(report.dataset_dir);
  const Map map = BuildExperimentMap(dataset, options, progress, report);
  clock.Done("map");

  PlaceTestRoute(scene, sim.drive.camera_height_m, work_dir, options, report);
  clock.Done("route");

  // Views of every location: five consecutive viewpoints each, three ways.
  report.camera =
      Camera::PinholeFromHfov(options.view_width, options.view_height, options.view_hfov_deg);
  const auto images = KeyframeImagesForMap(map, &dataset);
  const SynthesisOptions synthesis = ExperimentSynthesisOptions(options, report.camera);
  const ScalingOptions scaling_options = ExperimentScalingOptions(options, report.camera);
  const ViewSynthesizer proposed(map, images, synthesis);
  const ScalingSynthesizer scaling(map, images, scaling_options);
  images->LoadAll();
  ExperimentData data;
  data.camera = report.camera;
  AddDistancesToAcquisition(map, report.locations, data);
  const ViewJobs jobs = PlanViewJobs(report, options, data);
  const ViewGenerators generators{renderer, acquisition_condition, proposed, scaling};
  const std::vector<std::vector<WindowRecord>> proposed_records =
      GenerateViews(generators, jobs, options, report.camera, progress, data);
  report.extra["synthesis_diagnosis"] = DiagnoseGeneratedViews(
      jobs.jobs, proposed_records, data, 1, report.camera, report.locations, options.window_px);
  clock.Done("views");

  // Evaluation traversal: another day, offset sideways, small heading jitter.
  RenderTestTraversal(renderer, report.locations, report.route.camera_height_m, options, 0, data);
  clock.Done("test inputs");

  // Recogniser images: pinhole views under the training conditions, away from the test
  // route; held-out images under another condition at other poses.
  RenderRecognizerImages(renderer, simulation.truth, {report.route.vertices},
                         sim.drive.camera_height_m, options, data);
  clock.Done("recogniser images");
  simulation = {};

  RunLearningAndEvaluation(data, options, report, progress.Sub(0.75, 1.0),
                           [&](const std::string& stage) { clock.Done(stage); });
  report.views_dir = work_dir / "views";
  report.total_seconds = SecondsSince(start);
  report.complete = true;
  return report;
}

}  // namespace viewseq

// Round trip of the navigation phase: train on rendered campus views with the localization
// module's own learning and evaluation, export a package, read and verify it, then localise
// the evaluation traversal from PNG files through the package: the rates and every belief
// must be those of the in-process evaluation.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/rng.h"
#include "engine/io/project_file.h"
#include "engine/package/navigation_run.h"
#include "engine/package/package_export.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/pipeline/pipeline_settings.h"
#include "engine/pipeline/project_export.h"
#include "engine/pipeline/trained_route_from_experiment.h"
#include "engine/route/placement.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

struct Trained {
  ExperimentReport report;
  Scene scene;
};

// The smallest honest equivalent of the campus demo: actual views of the test route's twelve
// locations (five each), a recogniser trained on labelled renders, three evaluation inputs
// per location from another day, offset sideways.
Trained TrainOnRenderedCampus() {
  Trained t;
  t.scene = BuildCampusScene(1);
  const Renderer renderer(t.scene);
  ExperimentOptions o;
  o.view_width = 80;
  o.view_height = 60;
  o.window_px = 10;
  o.inputs_per_location = 3;
  o.recognizer.max_training_samples = 800;
  o.recognizer.svm.log2_c = {1, 3};
  o.recognizer.svm.log2_gamma = {-3, -1};
  ExperimentReport& report = t.report;
  report.options = o;
  report.route.name = "test";
  report.route.vertices = SceneRoute(t.scene, "test");
  report.locations = PlaceLocations(report.route, o.placement);
  ExperimentData data;
  data.camera = Camera::PinholeFromHfov(o.view_width, o.view_height, 80);
  data.has_method = {true, false, false};
  const Condition day = ConditionPreset("acquisition");
  const Condition test_day = ConditionPreset("test-a");
  const int n = static_cast<int>(report.locations.size());
  data.views[0].resize(n);
  Rng rng = MakeRng(7);
  std::uniform_real_distribution<double> turn(-kPi, kPi);
  for (int l = 0; l < n; ++l) {
    const Location& location = report.locations[l];
    for (const Rigid3d& pose : TrainingViewpoints(report.route, location, o.placement)) {
      const RenderResult r = renderer.Render(data.camera, pose, day);
      data.views[0][l].push_back({r.color, r.labels});
    }
    for (int k = 0; k < o.inputs_per_location; ++k) {
      const Eigen::Vector2d forward(std::cos(location.heading_rad), std::sin(location.heading_rad));
      const Eigen::Vector2d right(forward.y(), -forward.x());
      const Eigen::Vector2d p = location.position + 0.3 * (k - 1) * forward + 0.3 * right;
      data.test_inputs.push_back(
          renderer
              .Render(data.camera,
                      WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2),
                                              location.heading_rad + DegToRad(1.5 * (k - 1))),
                      test_day)
              .color);
      data.test_true_location.push_back(l);
    }
    const Condition& condition = l % 2 ? day : ConditionPreset("test-b");
    const RenderResult r = renderer.Render(
        data.camera,
        WorldFromCamFromHeading(Eigen::Vector3d(location.position.x(), location.position.y(), 1.2),
                                turn(rng)),
        condition);
    data.recognizer_train.push_back({r.color, r.labels});
  }
  RunLearningAndEvaluation(data, o, report, Progress(), [](const std::string&) {});
  report.complete = true;
  return t;
}

// Trained once for all tests of this file.
const Trained& TrainedCampus() {
  static const Trained trained = TrainOnRenderedCampus();
  return trained;
}

TEST(RoundTrip, LocalizingThroughThePackageGivesTheInProcessRates) {
  const Trained& trained = TrainedCampus();
  const ExperimentReport& report = trained.report;
  const MethodResult& in_process = report.Method(ViewMethod::kActual);
  ASSERT_EQ(in_process.metrics.inputs, 36);

  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_roundtrip_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "test");
  const TrainedRoute route = TrainedRouteFromExperiment(report, ViewMethod::kActual, "map-test");
  const RoutePackageContents contents = BuildRoutePackageContents(route);
  const std::uint64_t size = WriteRoutePackage(contents, dir / "test.vsroute");
  EXPECT_GT(size, 1000u);

  // Verify: everything is read back and the models load.
  const RoutePackageContents package = ReadRoutePackage(dir / "test.vsroute");
  EXPECT_EQ(package.manifest.locations.size(), 12u);
  EXPECT_EQ(package.manifest.view_method, "actual");
  EXPECT_EQ(package.manifest.placement_spacing_m,
            std::optional<double>(report.options.placement.spacing_m));
  // The settings tree that made the package, read back as the experiment's.
  EXPECT_EQ(
      PipelineSettingsToJson(PipelineSettingsFromJson(package.manifest.settings, "manifest.json")),
      PipelineSettingsToJson(SettingsOfExperiment(report.options)));
  EXPECT_EQ(package.manifest.evaluation["highest_score_rate"].get<double>(),
            in_process.metrics.highest_score_rate);
  RouteNavigator navigator(package);

  // The evaluation traversal as files, one folder per location (truth from the folder).
  for (std::size_t i = 0; i < report.test_inputs.size(); ++i) {
    const std::string id = report.locations[in_process.true_location[i]].id;
    fs::create_directories(dir / "test" / id);
    ASSERT_TRUE(cv::imwrite((dir / "test" / id / (std::to_string(i % 3) + ".png")).string(),
                            report.test_inputs[i]));
  }
  const std::vector<NavigationInput> inputs =
      ListNavigationInputs(dir / "test", package.manifest, "", "");
  ASSERT_EQ(inputs.size(), report.test_inputs.size());
  const LocalizeResult result = LocalizeSequence(navigator, inputs, LocalizeOptions());
  ASSERT_TRUE(result.metrics.has_value());
  EXPECT_EQ(result.scored_inputs, 36);
  EXPECT_DOUBLE_EQ(result.metrics->recognition_rate, in_process.metrics.recognition_rate);
  EXPECT_DOUBLE_EQ(result.metrics->highest_score_rate, in_process.metrics.highest_score_rate);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    EXPECT_EQ(*inputs[i].true_location, in_process.true_location[i]);
    for (std::size_t l = 0; l < 12; ++l) {
      EXPECT_NEAR(result.steps[i].belief[l], in_process.beliefs[i][l], 1e-9) << i << " " << l;
    }
  }
  // Even this small setup (80x60 views, twelve recogniser images) localises above chance.
  EXPECT_GT(result.metrics->highest_score_rate, 100.0 / 12);
  std::printf(
      "round trip: recognition %.1f %%, highest score %.1f %% over %d inputs; package %.1f KiB; "
      "%.1f frames/s\n",
      result.metrics->recognition_rate, result.metrics->highest_score_rate, result.scored_inputs,
      static_cast<double>(size) / 1024.0, result.FramesPerSecond());

  WriteLocalizeCsv(dir / "result.csv", result, package.manifest);
  EXPECT_TRUE(fs::file_size(dir / "result.csv") > 100);

  // Issue 18, defect 7: an input of the wrong aspect is refused naming its file.
  fs::create_directories(dir / "square");
  const fs::path square = dir / "square" / "0.png";
  ASSERT_TRUE(cv::imwrite(square.string(), cv::Mat(50, 50, CV_8UC3, cv::Scalar(1, 2, 3))));
  try {
    LocalizeSequence(navigator, ListNavigationInputs(dir / "square", package.manifest, "", ""),
                     LocalizeOptions());
    ADD_FAILURE() << "a square image was localised";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), square.string()) << e.what();
    EXPECT_NE(std::string(e.what()).find("neither equirectangular"), std::string::npos);
  }

  // An equirectangular input is cut to the package camera.
  const Renderer renderer(trained.scene);
  const RenderResult omni =
      renderer.Render(Camera::Equirectangular(256, 128), report.locations[0].world_from_cam,
                      ConditionPreset("test-a"));
  const cv::Mat cut = navigator.PrepareImage(omni.color, 0.3);
  EXPECT_EQ(cut.cols, 80);
  EXPECT_EQ(cut.rows, 60);
  // VIEWSEQ_KEEP_PACKAGE=1 keeps the package and the inputs for trying the command line.
  if (!std::getenv("VIEWSEQ_KEEP_PACKAGE")) fs::remove_all(dir);
}

// A project laid out as the demo leaves it (views/<method>/<id>/NN.png, models/ beside
// views/): the export reuses its trained models and writes a package that verifies.
TEST(ProjectExport, ReusesTheProjectsTrainedModels) {
  const ExperimentReport& report = TrainedCampus().report;
  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_project_export_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const TrainedRoute route = TrainedRouteFromExperiment(report, ViewMethod::kActual, "map-test");
  route.recognizer->Save(dir / "models" / "objects.svm");
  route.models->Save(dir / "models" / "actual");
  for (std::size_t l = 0; l < route.locations.size(); ++l) {
    const fs::path folder = dir / "views" / "actual" / route.locations[l].id;
    fs::create_directories(folder);
    for (std::size_t v = 0; v < route.views[l].size(); ++v) {
      ASSERT_TRUE(
          cv::imwrite((folder / ("0" + std::to_string(v) + ".png")).string(), route.views[l][v]));
    }
  }
  Project project;
  project.name = "export test";
  project.routes.push_back(RouteToJson(report.route));
  project.views_dirs[report.route.name] = dir / "views";
  project.settings["demo"] = {{"view_width", report.options.view_width},
                              {"view_height", report.options.view_height},
                              {"view_hfov_deg", 80.0},
                              {"window_px", report.options.window_px}};
  WriteProject(project, dir / "p.vsproj");

  ProjectExportOptions options;
  options.project_file = dir / "p.vsproj";
  options.route_name = report.route.name;
  options.method = ViewMethod::kActual;
  options.out = dir / "test.vsroute";
  const ProjectExportResult result = ExportProjectRoute(options);
  EXPECT_FALSE(result.trained_now);
  EXPECT_EQ(result.locations, 12u);
  EXPECT_EQ(result.bytes, fs::file_size(options.out));
  const RoutePackageContents package = ReadRoutePackage(options.out);
  EXPECT_EQ(package.manifest.locations.size(), 12u);
  EXPECT_EQ(package.manifest.view_method, "actual");

  // An existing package is kept unless forced; an unknown route names the project file.
  EXPECT_THROW(ExportProjectRoute(options), IoError);
  options.force = true;
  EXPECT_NO_THROW(ExportProjectRoute(options));
  options.route_name = "no such route";
  try {
    ExportProjectRoute(options);
    ADD_FAILURE() << "an unknown route was exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.vsproj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such route"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ViewMethodFromName("drawn"), OptionsError);

  // Issue 18, defects 4 and 6: a mistyped or out-of-range setting and a truncated report.json
  // are refused naming the file and the field (were nlohmann's raw type_error, or a package
  // that `package verify` refuses).
  options.route_name = report.route.name;
  auto expect_refused = [&](const std::string& file, const std::string& words) {
    try {
      ExportProjectRoute(options);
      ADD_FAILURE() << "exported; expected: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
    }
  };
  for (const auto& [value, words] :
       {std::pair{nlohmann::json("wide"), std::string("settings.demo.view_hfov_deg")},
        std::pair{nlohmann::json(-5.0),
                  std::string("field 'settings.demo.view_hfov_deg': must be in (10, 170)")}}) {
    Project bad = project;
    bad.settings["demo"]["view_hfov_deg"] = value;
    WriteProject(bad, dir / "bad.vsproj");
    options.project_file = dir / "bad.vsproj";
    expect_refused("bad.vsproj", words);
  }
  options.project_file = dir / "p.vsproj";
  std::ofstream(dir / "report.json") << "{\"methods\": {\"actual\": {\"inputs\": ";
  expect_refused("report.json", "not valid JSON");
  std::ofstream(dir / "report.json") << R"({"methods": {"actual": {"inputs": "many"}}})";
  expect_refused("report.json", "methods.actual.inputs");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace viewseq

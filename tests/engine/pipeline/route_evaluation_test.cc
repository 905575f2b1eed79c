// The studio's Evaluate job on folders written to disk as Generate views leaves them: rendered
// campus views with their label images, test inputs of another day, the route file. It trains
// the real SVMs, leaves the models as one folder and the report files beside them, and a
// cancelled run leaves the previous ones.
#include "engine/pipeline/route_evaluation.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

std::string Two(std::size_t i) { return (i < 10 ? "0" : "") + std::to_string(i); }

// Small views of the campus test route's locations (actual views only, with label images, so
// the recogniser trains from them) and three inputs per location from another day, offset
// sideways. Returns the Evaluate settings over `root`.
RouteEvaluationSettings WriteRenderedRoute(const fs::path& root) {
  fs::remove_all(root);
  const Scene scene = BuildCampusScene(1);
  const Renderer renderer(scene);
  RouteEvaluationSettings settings;
  ExperimentOptions& o = settings.evaluate.experiment;
  o.view_width = 80;
  o.view_height = 60;
  o.window_px = 10;
  o.inputs_per_location = 3;
  o.recognizer.max_training_samples = 800;
  o.recognizer.svm.log2_c = {1, 3};
  o.recognizer.svm.log2_gamma = {-3, -1};
  Route route;
  route.name = "test";
  route.vertices = SceneRoute(scene, "test");
  settings.evaluate.route_file = root / "route.json";
  WriteRoute(settings.evaluate.route_file, route);
  settings.evaluate.views_dir = root / "views";
  settings.evaluate.test_dir = root / "test";
  settings.keep_dir = root;
  const Camera camera = Camera::PinholeFromHfov(o.view_width, o.view_height, o.view_hfov_deg);
  const Condition day = ConditionPreset("acquisition");
  const Condition test_day = ConditionPreset("test-a");
  for (const Location& location : PlaceLocations(route, o.placement)) {
    const fs::path views = root / "views" / "actual" / location.id;
    fs::create_directories(views);
    const std::vector<Rigid3d> poses = TrainingViewpoints(route, location, o.placement);
    for (std::size_t v = 0; v < poses.size(); ++v) {
      const RenderResult r = renderer.Render(camera, poses[v], day);
      EXPECT_TRUE(cv::imwrite((views / (Two(v) + ".png")).string(), r.color));
      EXPECT_TRUE(cv::imwrite((views / (Two(v) + "_labels.png")).string(), r.labels));
    }
    const fs::path test = root / "test" / location.id;
    fs::create_directories(test);
    const Eigen::Vector2d right(std::sin(location.heading_rad), -std::cos(location.heading_rad));
    for (int k = 0; k < o.inputs_per_location; ++k) {
      const Eigen::Vector2d p = location.position + 0.3 * right;
      const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2),
                                                   location.heading_rad + DegToRad(1.5 * (k - 1)));
      EXPECT_TRUE(cv::imwrite((test / (Two(k) + ".png")).string(),
                              renderer.Render(camera, pose, test_day).color));
    }
  }
  return settings;
}

fs::path Root(const std::string& name) {
  return fs::temp_directory_path() /
         ("viewseq_route_evaluation_" + name + "_" + std::to_string(::getpid()));
}

TEST(RouteEvaluation, LeavesTheModelsAsOneFolderAndTheReportBesideThem) {
  const fs::path root = Root("keep");
  const RouteEvaluationSettings settings = WriteRenderedRoute(root);
  // A models/ folder of an earlier run, with a method this run does not have.
  fs::create_directories(root / "models" / "scaling");
  WriteFileAtomically(root / "models" / "scaling" / "locations.json", "{}");

  const ExperimentReport report = EvaluateRouteAndKeep(settings, Progress());
  ASSERT_TRUE(report.complete);
  const MethodResult& actual = report.Method(ViewMethod::kActual);
  EXPECT_EQ(actual.metrics.inputs, 36);
  // Even these 80x60 views localise well above chance (1 in 12).
  EXPECT_GT(actual.metrics.highest_score_rate, 25.0);
  EXPECT_TRUE(fs::exists(root / "models" / "objects.svm"));
  EXPECT_TRUE(fs::exists(root / "models" / "objects.svm.json"));
  EXPECT_TRUE(fs::exists(root / "models" / "actual" / "locations.json"));
  EXPECT_FALSE(fs::exists(root / "models" / "scaling")) << "the old models/ was not replaced";
  for (const char* name : {"report.json", "report.md", "table1.txt"}) {
    EXPECT_TRUE(fs::exists(root / name)) << name;
  }
  const nlohmann::json written = ReadJsonFile(root / "report.json");
  EXPECT_EQ(written, report.ToJson());
  EXPECT_EQ(ReadFileToString(root / "table1.txt"), report.TableText());
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos)
        << entry.path();
  }

  // Without a folder to keep them in, nothing is written.
  RouteEvaluationSettings in_memory = settings;
  in_memory.keep_dir.clear();
  fs::remove_all(root / "models");
  const ExperimentReport again = EvaluateRouteAndKeep(in_memory, Progress());
  EXPECT_EQ(again.Method(ViewMethod::kActual).metrics.highest_score_rate,
            actual.metrics.highest_score_rate);
  EXPECT_FALSE(fs::exists(root / "models"));
  fs::remove_all(root);
}

TEST(RouteEvaluation, CancelledWhileSavingLeavesThePreviousRun) {
  const fs::path root = Root("cancel");
  const RouteEvaluationSettings settings = WriteRenderedRoute(root);
  EvaluateRouteAndKeep(settings, Progress());
  const std::string model_before = ReadFileToString(root / "models" / "objects.svm.json");
  const std::string report_before = ReadFileToString(root / "report.json");
  WriteFileAtomically(root / "models" / "marker", "earlier run");

  CancellationToken token;
  bool saw_saving = false;
  const Progress cancel_when_saving(
      [&](double, const std::string& stage) {
        if (stage == "saving the models") {
          saw_saving = true;
          token.Cancel();
        }
      },
      token);
  EXPECT_THROW(EvaluateRouteAndKeep(settings, cancel_when_saving), CancelledError);
  EXPECT_TRUE(saw_saving);
  EXPECT_EQ(ReadFileToString(root / "models" / "objects.svm.json"), model_before);
  EXPECT_EQ(ReadFileToString(root / "models" / "marker"), "earlier run");
  EXPECT_EQ(ReadFileToString(root / "report.json"), report_before);
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos)
        << entry.path();
  }

  // A route folder without views is refused naming the folder, and nothing changes.
  RouteEvaluationSettings bad = settings;
  bad.evaluate.views_dir = root / "no views";
  EXPECT_THROW(EvaluateRouteAndKeep(bad, Progress()), InputError);
  EXPECT_EQ(ReadFileToString(root / "models" / "marker"), "earlier run");
  fs::remove_all(root);
}

}  // namespace
}  // namespace viewseq

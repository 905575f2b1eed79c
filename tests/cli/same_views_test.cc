// One settings tree, the same views everywhere (issue 14): a route's views generated through
// the experiment's code (ExperimentOptionsFor -> ExperimentSynthesisOptions, as RunExperiment
// builds its synthesizers), through `viewseq generate --settings` and through the studio's
// Jobs > Generate views (GenerateViewsOptionsForProject -> GenerateRouteFolders) are the same
// PNG bytes.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/json_util.h"
#include "engine/mapping/map_io.h"
#include "engine/pipeline/experiment_stages.h"
#include "engine/pipeline/generate_views.h"
#include "engine/pipeline/pipeline_settings.h"
#include "engine/pipeline/route_folders.h"
#include "engine/route/placement.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "tests/cli/cli_support.h"

namespace viewseq::cli_test {
namespace {

// A small campus map written to `dir`: equirectangular keyframes every 2 m along the first
// 16 m of the acquisition road, points from their depth images on a sparse grid.
void WriteCampusMap(const fs::path& dir) {
  const Scene scene = BuildCampusScene(1);
  const Renderer renderer(scene);
  const Condition condition = ConditionPreset("acquisition");
  const Camera camera = Camera::Equirectangular(256, 128);
  RenderOptions render;
  render.sensor_noise = false;
  const std::vector<Eigen::Vector2d> road = SceneRoute(scene, "acquisition");
  const Eigen::Vector2d along = (road[1] - road[0]).normalized();
  const double heading = std::atan2(along.y(), along.x());
  Map map;
  map.id = "0123456789abcdef";
  map.bucket_size_m = 2.0;
  fs::create_directories(dir / "images");
  for (int i = 0; i < 9; ++i) {
    const Eigen::Vector2d p = road[0] + 2.0 * i * along;
    Keyframe k;
    k.id = i;
    k.timestamp = i;
    k.camera = camera;
    k.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2), heading);
    const RenderResult r = renderer.Render(camera, k.world_from_cam, condition, render);
    for (int v = 4; v < camera.height(); v += 8) {
      for (int u = 4; u < camera.width(); u += 8) {
        const float depth = r.depth.at<float>(v, u);
        if (!std::isfinite(depth) || depth > 80) continue;
        MapPoint point;
        point.point_in_world = k.world_from_cam * (depth * camera.Unproject(Eigen::Vector2d(u, v)));
        map.points.push_back(point);
      }
    }
    k.image_path = dir / "images" / (std::to_string(i) + ".png");
    ASSERT_TRUE(cv::imwrite(k.image_path.string(), r.color));
    map.keyframes.push_back(k);
  }
  SaveMap(map, dir / "map");
}

std::string Png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(".png", image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

class SameViews : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("viewseq_same_views_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    WriteCampusMap(root_);
    const Scene scene = BuildCampusScene(1);
    const std::vector<Eigen::Vector2d> road = SceneRoute(scene, "acquisition");
    const Eigen::Vector2d along = (road[1] - road[0]).normalized();
    const Eigen::Vector2d side(-along.y(), along.x());
    // 2 m beside the road, 10 m long: locations at 0, 5 and 10 m.
    route_.name = "beside";
    route_.vertices = {road[0] + 2.0 * along + 2.0 * side, road[0] + 12.0 * along + 2.0 * side};
    WriteRoute(root_ / "route.json", route_);
    // Settings that differ from every default the views depend on.
    tree_ = {{"views", {{"width", 96}, {"height", 72}, {"hfov_deg", 70.0}, {"window_px", 12}}},
             {"synthesis", {{"sky_visibility_candidates", 32}, {"window_depth", "mean"}}},
             {"scaling", {{"nominal_depth_m", 15.0}}},
             {"placement", {{"spacing_m", 5.0}, {"training_views", 3}}}};
    WriteJsonFileAtomically(root_ / "settings.json", tree_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  fs::path root_;
  Route route_;
  nlohmann::json tree_;
};

TEST_F(SameViews, ExperimentCommandLineAndStudioGiveTheSameBytes) {
  // The experiment's code path.
  const ExperimentOptions xo = ExperimentOptionsFor(ReadPipelineSettings(root_ / "settings.json"));
  const Camera camera = Camera::PinholeFromHfov(xo.view_width, xo.view_height, xo.view_hfov_deg);
  const Map map = LoadMap(root_ / "map");
  const auto images = KeyframeImagesForMap(map, nullptr);
  const ViewSynthesizer proposed(map, images, ExperimentSynthesisOptions(xo, camera));
  const ScalingSynthesizer scaling(map, images, ExperimentScalingOptions(xo, camera));
  const std::vector<Location> locations = PlaceLocations(route_, xo.placement);
  ASSERT_EQ(locations.size(), 3u);

  // The command line.
  const RunResult run =
      RunViewseq({"generate", "--settings", (root_ / "settings.json").string(), "--map",
                  (root_ / "map").string(), "--route", (root_ / "route.json").string(), "--out",
                  (root_ / "generated").string(), "--training"},
                 root_);
  ASSERT_EQ(run.exit_code, 0) << run.err;

  // The studio's job, from a project whose settings hold the tree.
  const nlohmann::json project_settings = {{"pipeline", tree_}};
  const RouteFoldersOptions studio = GenerateViewsOptionsForProject(
      project_settings, "p.vsproj", root_ / "map", "", "", route_, 5.0, 1);
  GenerateRouteFolders(studio, root_ / "studio");

  int compared = 0;
  for (const Location& location : locations) {
    const std::vector<Rigid3d> poses = TrainingViewpoints(route_, location, xo.placement);
    ASSERT_EQ(poses.size(), 3u);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const std::string nn = "0" + std::to_string(k) + ".png";
      const std::string train = "train_" + std::to_string(k) + "_";
      const GeneratedView p = proposed.Generate(poses[k], camera);
      ASSERT_EQ(p.image.cols, 96);
      ASSERT_EQ(p.image.rows, 72);
      const std::string experiment_p = Png(p.image);
      const std::string experiment_s = Png(scaling.Generate(poses[k], camera).image);
      const fs::path generated = root_ / "generated" / location.id;
      const fs::path views = root_ / "studio" / "views";
      EXPECT_EQ(ReadAll(generated / (train + "proposed.png")), experiment_p)
          << location.id << " " << k;
      EXPECT_EQ(ReadAll(views / "proposed" / location.id / nn), experiment_p)
          << location.id << " " << k;
      EXPECT_EQ(ReadAll(generated / (train + "scaling.png")), experiment_s)
          << location.id << " " << k;
      EXPECT_EQ(ReadAll(views / "scaling" / location.id / nn), experiment_s)
          << location.id << " " << k;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9);

  // The settings decide the views: without them the command line's views are others (the
  // default camera is 320x240), so the comparison above is not between two defaults.
  const RunResult defaults =
      RunViewseq({"generate", "--map", (root_ / "map").string(), "--route",
                  (root_ / "route.json").string(), "--out", (root_ / "default").string()},
                 root_);
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const cv::Mat view = cv::imread((root_ / "default" / locations[0].id / "proposed.png").string());
  EXPECT_EQ(view.cols, 320) << "a default view: " << (root_ / "default");
}

}  // namespace
}  // namespace viewseq::cli_test

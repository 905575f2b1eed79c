// The Build map job: the method chosen by the dataset, the camera height taken from the
// settings tree, the map folder written only when complete, and a posed map of real images.
#include "engine/pipeline/build_map.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/strecha_io.h"
#include "engine/mapping/map_io.h"
#include "tests/engine/mapping/simulated_run.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempFolder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("viewseq_build_map_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// A short odometry run written into `folder`, small enough for a quick map: 12 frames of
// 256x128.
Dataset SmallRun(const fs::path& folder) {
  testing::SimulatedRunOptions options;
  options.camera = Camera::Equirectangular(256, 128);
  options.frames = 12;
  options.depth = false;
  return testing::WriteSimulatedRun(folder / "dataset", options);
}

TEST(BuildMap, ChoosesTheMethodByTheDataset) {
  Dataset sequence;
  sequence.frames.resize(3);
  EXPECT_EQ(MapMethodFor(sequence), MapMethod::kVisualOdometry);  // one camera, no odometry
  Dataset posed = sequence;
  posed.per_frame_cameras.assign(3, Camera::PinholeFromHfov(64, 48, 60));
  EXPECT_EQ(MapMethodFor(posed), MapMethod::kPosed);
  posed.frames[0].odometry = OdometrySample{0, 0, 0, 0};
  posed.frames[1].odometry = OdometrySample{1, 0.3, 0, 0};
  posed.frames[2].odometry = OdometrySample{2, 0.6, 0, 0};
  EXPECT_EQ(MapMethodFor(posed), MapMethod::kVisualOdometry);  // odometry wins
}

// The studio fixed the camera at 1.2 m; the job takes it from the tree's mapping section, and
// with odometry every keyframe stands at that height.
TEST(BuildMap, TheCameraHeightComesFromTheSettings) {
  const fs::path dir = TempFolder("height");
  PipelineSettings tree;
  tree.mapping.flow_points = false;
  tree.mapping.camera_height_m = 1.55;
  const BuildMapSettings settings = BuildMapSettingsFor(tree, dir / "map");
  EXPECT_EQ(settings.method, MapMethod::kAuto);
  EXPECT_DOUBLE_EQ(settings.mapping.camera_height_m, 1.55);
  const Dataset run = SmallRun(dir);
  ASSERT_TRUE(run.HasOdometry());
  const BuildMapResult result = BuildMap(run, settings, Progress());
  EXPECT_EQ(result.method, MapMethod::kVisualOdometry);
  EXPECT_EQ(result.out, dir / "map");
  ASSERT_EQ(result.map.keyframes.size(), 12u);
  for (const Keyframe& k : result.map.keyframes) {
    EXPECT_NEAR(k.world_from_cam.translation.z(), 1.55, 1e-9) << k.id;
  }
  EXPECT_GT(result.report.points, 50);
  // The folder holds the same map.
  const Map saved = LoadMap(dir / "map");
  ASSERT_EQ(saved.keyframes.size(), 12u);
  EXPECT_NEAR(saved.keyframes.back().world_from_cam.translation.z(), 1.55, 1e-9);
  EXPECT_EQ(saved.points.size(), result.map.points.size());
  fs::remove_all(dir);
}

// A cancelled build leaves the previous map folder as it was and nothing beside it; bad
// settings are refused before any work.
TEST(BuildMap, CancelledOrRefusedBuildLeavesThePreviousMap) {
  const fs::path dir = TempFolder("cancel");
  PipelineSettings tree;
  tree.mapping.flow_points = false;
  BuildMapSettings settings = BuildMapSettingsFor(tree, dir / "map");
  settings.mapping.max_frames = 4;
  const Dataset run = SmallRun(dir);
  BuildMap(run, settings, Progress());
  const std::string before = ReadFileToString(dir / "map" / "map.json");

  settings.mapping.max_frames = 0;
  CancellationToken token;
  int reports = 0;
  const Progress cancelling(
      [&](double, const std::string&) {
        if (++reports == 3) token.Cancel();
      },
      token);
  EXPECT_THROW(BuildMap(run, settings, cancelling), CancelledError);
  EXPECT_GE(reports, 3);
  EXPECT_EQ(ReadFileToString(dir / "map" / "map.json"), before);
  EXPECT_EQ(LoadMap(dir / "map").keyframes.size(), 4u);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_TRUE(e.path().filename() == "map" || e.path().filename() == "dataset")
        << "left beside the map: " << e.path();
  }

  settings.mapping.camera_height_m = -1;
  EXPECT_THROW(BuildMap(run, settings, Progress()), OptionsError);
  EXPECT_EQ(ReadFileToString(dir / "map" / "map.json"), before);
  fs::remove_all(dir);
}

// Real photographs with known cameras and no odometry: the posed map, the keyframes at the
// given poses.
TEST(BuildMap, PosedImagesGiveAPosedMap) {
  const fs::path scene = fs::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha" / "fountain-P11";
  if (!fs::exists(scene)) GTEST_SKIP() << "no " << scene;
  Dataset dataset = ReadStrechaScene(scene);
  dataset.frames.resize(3);
  dataset.per_frame_cameras.resize(3);
  ASSERT_EQ(MapMethodFor(dataset), MapMethod::kPosed);
  BuildMapSettings settings;
  settings.posed.max_features = 1500;
  settings.posed.pair_window = 1;
  settings.posed.flow_points = false;
  const BuildMapResult result = BuildMap(dataset, settings, Progress());
  EXPECT_EQ(result.method, MapMethod::kPosed);
  EXPECT_TRUE(result.out.empty());
  ASSERT_EQ(result.map.keyframes.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Rigid3d& truth = *dataset.frames[i].world_from_cam_truth;
    EXPECT_LT((result.map.keyframes[i].world_from_cam.translation - truth.translation).norm(),
              1e-9);
  }
  EXPECT_GT(result.report.points, 300);
  ASSERT_TRUE(result.report.reprojection_median_px.has_value());
  EXPECT_LT(*result.report.reprojection_median_px, 1.0);
}

}  // namespace
}  // namespace viewseq

#include "engine/world/simulator.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/io/dataset_io.h"

namespace viewseq {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("viewseq_sim_" + std::to_string(::getpid()) + "_" + name);
}

SimulationOptions SmallOptions() {
  SimulationOptions options;
  options.camera = Camera::Equirectangular(64, 32);
  options.max_frames = 6;
  options.world_name = "campus";
  return options;
}

TEST(Simulator, WritesADatasetThatReadsBack) {
  const Scene scene = BuildCampusScene(1);
  const auto out = TempDir("ok");
  const SimulationResult result = SimulateAcquisition(
      scene, SceneRoute(scene, "acquisition"), ConditionPreset("acquisition"), SmallOptions(), out);
  EXPECT_EQ(result.frame_count, 6);
  EXPECT_NEAR(result.length_m, 1.5, 1e-9);
  const Dataset dataset = ReadDataset(out);
  ASSERT_EQ(dataset.frames.size(), 6u);
  EXPECT_TRUE(dataset.synthetic);
  EXPECT_EQ(dataset.world, "campus");
  EXPECT_EQ(dataset.condition, "acquisition");
  EXPECT_EQ(dataset.camera, Camera::Equirectangular(64, 32));
  EXPECT_TRUE(dataset.HasGroundTruth());
  EXPECT_TRUE(dataset.HasOdometry());
  EXPECT_TRUE(dataset.frames[5].label_path.has_value());
  EXPECT_TRUE(dataset.frames[5].depth_path.has_value());
  EXPECT_NEAR(dataset.frames[5].world_from_cam_truth->translation.x(), -50 + 1.5, 1e-6);
  EXPECT_NEAR(dataset.frames[5].world_from_cam_truth->translation.z(), 1.2, 1e-9);
  EXPECT_NEAR(dataset.TrajectoryLength(), 1.5, 1e-6);
  std::filesystem::remove_all(out);
}

TEST(Simulator, CancelledRunLeavesThePreviousOutput) {
  const Scene scene = BuildCampusScene(1);
  const auto out = TempDir("cancel");
  std::filesystem::create_directories(out);
  { std::ofstream(out / "keep.txt") << "old"; }
  CancellationToken token;
  int updates = 0;
  const Progress progress(
      [&](double, const std::string&) {
        if (++updates == 3) token.Cancel();
      },
      token);
  EXPECT_THROW(SimulateAcquisition(scene, SceneRoute(scene, "test"), ConditionPreset("test-a"),
                                   SmallOptions(), out, progress),
               CancelledError);
  EXPECT_TRUE(std::filesystem::exists(out / "keep.txt"));
  EXPECT_FALSE(std::filesystem::exists(out / "dataset.json"));
  int siblings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out.parent_path())) {
    siblings += entry.path().filename().string().rfind(out.filename().string() + ".", 0) == 0;
  }
  EXPECT_EQ(siblings, 0);  // no staging folder left behind
  std::filesystem::remove_all(out);
}

TEST(Simulator, BadOptionsThrowBeforeWriting) {
  const Scene scene = BuildCampusScene(1);
  SimulationOptions options = SmallOptions();
  options.drive.spacing_m = -1;
  const auto out = TempDir("bad");
  EXPECT_THROW(SimulateAcquisition(scene, SceneRoute(scene, "test"), ConditionPreset("test-b"),
                                   options, out),
               OptionsError);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace viewseq

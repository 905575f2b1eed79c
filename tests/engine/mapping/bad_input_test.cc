#include <filesystem>
#include <fstream>
#include <limits>

#include "simulated_run.h"
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/mapping/map_io.h"
#include "engine/mapping/visual_odometry.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("viewseq_mapping_bad_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

testing::SimulatedRunOptions SmallRun(int frames) {
  testing::SimulatedRunOptions options;
  options.camera = Camera::Equirectangular(256, 128);
  options.frames = frames;
  options.depth = false;
  return options;
}

void ExpectAllPosesFinite(const Map& map) {
  for (const Keyframe& k : map.keyframes) EXPECT_TRUE(k.world_from_cam.IsFinite()) << k.id;
  for (const MapPoint& p : map.points) EXPECT_TRUE(p.point_in_world.allFinite());
}

TEST(MappingBadInput, MissingImageNamesTheFile) {
  Dataset dataset = testing::WriteSimulatedRun(TempDir("missing") / "d", SmallRun(4));
  dataset.frames[2].image_path = dataset.root / "images" / "does-not-exist.png";
  try {
    BuildMapFromSequence(dataset, MappingOptions{}, Progress(), nullptr);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does-not-exist.png"), std::string::npos) << e.what();
  }
}

TEST(MappingBadInput, OdometryCountDiffersFromImages) {
  Dataset dataset = testing::WriteSimulatedRun(TempDir("count") / "d", SmallRun(4));
  dataset.frames[3].odometry.reset();
  try {
    BuildMapFromSequence(dataset, MappingOptions{}, Progress(), nullptr);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("odometry.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 odometry rows for 4 images"), std::string::npos)
        << e.what();
  }
}

TEST(MappingBadInput, StandingStillIsAnError) {
  testing::SimulatedRunOptions options = SmallRun(4);
  options.spacing_m = 0;
  options.turn_deg_per_frame = 0;
  const Dataset dataset = testing::WriteSimulatedRun(TempDir("still") / "d", options);
  EXPECT_THROW(BuildMapFromSequence(dataset, MappingOptions{}, Progress(), nullptr),
               ComputationError);
}

TEST(MappingBadInput, TooFewFramesAndBadOptions) {
  const Dataset dataset = testing::WriteSimulatedRun(TempDir("few") / "d", SmallRun(2));
  MappingOptions one;
  one.max_frames = 1;
  EXPECT_THROW(BuildMapFromSequence(dataset, one, Progress(), nullptr), ComputationError);
  MappingOptions bad;
  bad.min_track_length = 1;
  EXPECT_THROW(BuildMapFromSequence(dataset, bad, Progress(), nullptr), OptionsError);
}

TEST(MappingBadInput, TexturelessFrameFallsBackToOdometry) {
  Dataset dataset = testing::WriteSimulatedRun(TempDir("flat") / "d", SmallRun(6));
  const fs::path flat = dataset.root / "flat.png";
  cv::imwrite(flat.string(), cv::Mat(128, 256, CV_8UC3, cv::Scalar(128, 128, 128)));
  dataset.frames[3].image_path = flat;
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, MappingOptions{}, Progress(), &report);
  ExpectAllPosesFinite(map);
  ASSERT_EQ(report.frame_records.size(), 6u);
  EXPECT_EQ(report.frame_records[3].source, PoseSource::kOdometry);
  EXPECT_NE(report.frame_records[3].reason.find("too few inliers"), std::string::npos);
  bool warned = false;
  for (const std::string& w : report.warnings) warned |= w.find("textureless") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(MappingBadInput, PureRotationWithoutOdometryKeepsThePosition) {
  testing::SimulatedRunOptions options = SmallRun(5);
  options.spacing_m = 0;
  options.turn_deg_per_frame = 3;
  options.turn_from_frame = 0;
  options.odometry = false;
  const Dataset dataset = testing::WriteSimulatedRun(TempDir("rotation") / "d", options);
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, MappingOptions{}, Progress(), &report);
  ExpectAllPosesFinite(map);
  EXPECT_FALSE(report.metric_scale);
  EXPECT_EQ(report.scale_source, "unit");
  int pure_rotation = 0;
  for (const FramePoseRecord& r : report.frame_records) {
    pure_rotation += r.reason.find("pure rotation") != std::string::npos;
  }
  EXPECT_GE(pure_rotation, 2);
}

TEST(MappingBadInput, NonFiniteMapIsNotSavedAndLeavesNoFolder) {
  Map map;
  Keyframe k;
  k.world_from_cam.translation.x() = std::numeric_limits<double>::quiet_NaN();
  map.keyframes.push_back(k);
  const fs::path dir = TempDir("nan") / "map";
  EXPECT_THROW(SaveMap(map, dir), ComputationError);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(MappingBadInput, LoadMapNamesTheBrokenField) {
  const fs::path dir = TempDir("broken") / "map";
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "map.json");
    out << R"({"format": "viewseq-map", "version": 1, "bucket_size_m": -1})";
  }
  try {
    LoadMap(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bucket_size_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadMap(TempDir("empty")), InputError);
}

}  // namespace
}  // namespace viewseq

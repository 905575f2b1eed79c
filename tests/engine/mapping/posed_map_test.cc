#include "engine/mapping/posed_map.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/io/strecha_io.h"

namespace viewseq {
namespace {

const std::filesystem::path kStrecha = std::filesystem::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha";

// Real photographs with ground-truth cameras: the SIFT + bearing-vector RANSAC front end on
// neighbouring pairs, and a posed map of the scene.
TEST(PosedMap, FountainPairsAndMap) {
  const std::filesystem::path scene = kStrecha / "fountain-P11";
  if (!std::filesystem::exists(scene)) GTEST_SKIP() << "no " << scene;
  Dataset dataset = ReadStrechaScene(scene);
  dataset.frames.resize(6);
  dataset.per_frame_cameras.resize(6);
  PosedMapOptions options;
  options.pair_window = 2;
  options.max_features = 3000;
  MappingReport report;
  const Map map = BuildPosedMap(dataset, options, Progress(), &report);
  ASSERT_TRUE(report.pair_rotation_error_median_deg.has_value());
  std::printf("pairs %d: rotation %.3f deg, direction %.3f deg; points %d, reprojection %.3f px\n",
              report.pairs_evaluated, *report.pair_rotation_error_median_deg,
              report.pair_translation_direction_error_median_deg.value_or(-1), report.points,
              report.reprojection_median_px.value_or(-1));
  EXPECT_EQ(report.pairs_evaluated, 5);
  EXPECT_LT(*report.pair_rotation_error_median_deg, 0.1);
  EXPECT_LT(*report.pair_translation_direction_error_median_deg, 0.1);
  ASSERT_TRUE(report.reprojection_median_px.has_value());
  EXPECT_LT(*report.reprojection_median_px, 1.0);
  EXPECT_GT(report.points, 1000);
  EXPECT_EQ(map.keyframes.size(), 6u);
  // Flow points between neighbouring images densify the map (on by default).
  ASSERT_TRUE(report.flow_points.is_object());
  EXPECT_EQ(report.flow_points["pairs"].get<int>(), 5);
  EXPECT_GT(report.flow_points["points_added"].get<int>(), 10000);
  EXPECT_EQ(map.points.size(), static_cast<std::size_t>(report.points));
  options.flow_points = false;
  MappingReport without;
  const Map sparse = BuildPosedMap(dataset, options, Progress(), &without);
  EXPECT_TRUE(without.flow_points.is_null());
  EXPECT_EQ(sparse.points.size() + report.flow_points["points_added"].get<std::size_t>(),
            map.points.size());
}

// The two scenes where the eight-point front end missed issue 4's targets (0.5 deg rotation,
// 2 deg translation direction): the wide baselines of castle-P19, the depth jumps of entry-P10.
TEST(PosedMap, EntryAndCastleNeighbouringPairs) {
  for (const char* name : {"entry-P10", "castle-P19"}) {
    const std::filesystem::path scene = kStrecha / name;
    if (!std::filesystem::exists(scene)) GTEST_SKIP() << "no " << scene;
    PosedMapOptions options;
    options.pair_window = 1;
    MappingReport report;
    BuildPosedMap(ReadStrechaScene(scene), options, Progress(), &report);
    ASSERT_TRUE(report.pair_rotation_error_median_deg.has_value()) << name;
    std::printf("%s: %d pairs, rotation %.3f deg, direction %.3f deg\n", name,
                report.pairs_evaluated, *report.pair_rotation_error_median_deg,
                report.pair_translation_direction_error_median_deg.value_or(-1));
    EXPECT_LT(*report.pair_rotation_error_median_deg, 0.2) << name;
    EXPECT_LT(*report.pair_translation_direction_error_median_deg, 0.5) << name;
  }
}

TEST(PosedMap, FramesWithoutPosesAreRefused) {
  const std::filesystem::path scene = kStrecha / "fountain-P11";
  if (!std::filesystem::exists(scene)) GTEST_SKIP() << "no " << scene;
  Dataset dataset = ReadStrechaScene(scene);
  dataset.frames[1].world_from_cam_truth.reset();
  EXPECT_THROW(BuildPosedMap(dataset, PosedMapOptions{}, Progress(), nullptr), InputError);
}

}  // namespace
}  // namespace viewseq

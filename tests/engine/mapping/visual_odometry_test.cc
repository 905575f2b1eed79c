#include "engine/mapping/visual_odometry.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "simulated_run.h"
#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_mapping_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// One rendered run shared by the tests of this file (rendering is the slow part).
const Dataset& SharedRun() {
  static const Dataset dataset = [] {
    testing::SimulatedRunOptions options;
    options.frames = 24;
    return testing::WriteSimulatedRun(TempDir("vo") / "dataset", options);
  }();
  return dataset;
}

// Maps `dataset` with the default options; checks that every frame got a finite keyframe and
// that the report has the visual and the odometry figures.
MappingReport MapWithDefaults(const Dataset& dataset) {
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, MappingOptions(), Progress(), &report);
  EXPECT_EQ(map.keyframes.size(), dataset.frames.size());
  for (const Keyframe& k : map.keyframes) EXPECT_TRUE(k.world_from_cam.IsFinite());
  EXPECT_TRUE(report.visual.has_value());
  EXPECT_TRUE(report.odometry.has_value());
  return report;
}

TEST(VisualOdometry, ShortSimulatedRunMeetsTrajectoryBound) {
  const MappingReport report = MapWithDefaults(SharedRun());
  ASSERT_TRUE(report.visual && report.odometry);
  std::printf(
      "ATE %.4f m (%.3f %%), odometry %.4f m; rotation rmse %.3f deg; points %d; "
      "visual frames %d/%d; point error median %.2f %%\n",
      report.visual->ate_rmse_m, report.visual->ate_percent_of_length, report.odometry->ate_rmse_m,
      report.visual->rotation_rmse_deg, report.points, report.frames_visual, report.frames,
      report.point_error_median_percent.value_or(-1));
  // 512x256 images over 7 m; the 1024x512 campus figures are in tests/bench/mapping_bench.cc.
  EXPECT_LT(report.visual->ate_percent_of_length, 1.0);
  EXPECT_LT(report.visual->rotation_rmse_deg, 0.6);
  EXPECT_GE(report.frames_visual, report.frames * 3 / 4);
}

// The same tracker and pose estimation on a pinhole sequence (a forward-looking 90 degree
// camera), which sees far less of the scene per frame than a panorama.
TEST(VisualOdometry, PinholeSequenceMeetsTrajectoryBound) {
  testing::SimulatedRunOptions run;
  run.camera = Camera::PinholeFromHfov(320, 240, 90);
  run.frames = 24;
  run.depth = false;
  const MappingReport report =
      MapWithDefaults(testing::WriteSimulatedRun(TempDir("vo_pinhole") / "dataset", run));
  ASSERT_TRUE(report.visual && report.odometry);
  std::printf(
      "pinhole: ATE %.4f m (%.3f %%), odometry %.4f m; rotation rmse %.3f deg (odometry "
      "%.3f); points %d; visual frames %d/%d\n",
      report.visual->ate_rmse_m, report.visual->ate_percent_of_length, report.odometry->ate_rmse_m,
      report.visual->rotation_rmse_deg, report.odometry->rotation_rmse_deg, report.points,
      report.frames_visual, report.frames);
  EXPECT_LT(report.visual->ate_percent_of_length, 1.0);
  EXPECT_LT(report.visual->rotation_rmse_deg, report.odometry->rotation_rmse_deg);
  EXPECT_GE(report.frames_visual, report.frames * 3 / 4);
  EXPECT_GT(report.points, 100);
}

TEST(VisualOdometry, PlanarMotionKeepsTheCameraOnItsHeightWithoutTilt) {
  const Dataset& dataset = SharedRun();
  MappingOptions options;
  MappingReport planar_report, free_report;
  const Map planar = BuildMapFromSequence(dataset, options, Progress(), &planar_report);
  options.planar_motion = false;
  const Map free = BuildMapFromSequence(dataset, options, Progress(), &free_report);
  double free_height_error = 0, free_tilt_deg = 0;
  for (std::size_t i = 0; i < planar.keyframes.size(); ++i) {
    const Rigid3d& p = planar.keyframes[i].world_from_cam;
    // Height exact, camera x axis horizontal (no roll) and z axis horizontal (no pitch).
    EXPECT_NEAR(p.translation.z(), options.camera_height_m, 1e-9);
    EXPECT_NEAR((p.rotation * Eigen::Vector3d::UnitX()).z(), 0.0, 1e-9);
    EXPECT_NEAR((p.rotation * Eigen::Vector3d::UnitZ()).z(), 0.0, 1e-9);
    const Rigid3d& f = free.keyframes[i].world_from_cam;
    free_height_error =
        std::max(free_height_error, std::abs(f.translation.z() - options.camera_height_m));
    free_tilt_deg = std::max(
        free_tilt_deg, RadToDeg(std::asin(std::abs((f.rotation * Eigen::Vector3d::UnitZ()).z()))));
  }
  std::printf("6-DOF poses: height error up to %.3f m, pitch up to %.3f deg\n", free_height_error,
              free_tilt_deg);
  ASSERT_TRUE(planar_report.visual && free_report.visual);
  // The constraint holds the true attitude, so it must not make the trajectory worse.
  EXPECT_LT(planar_report.visual->ate_percent_of_length, 1.0);
  EXPECT_LE(planar_report.visual->rotation_rmse_deg, free_report.visual->rotation_rmse_deg + 0.05);
  EXPECT_GT(planar_report.points, 400);
  EXPECT_EQ(planar.provenance["options"]["planar_motion"], true);
  EXPECT_EQ(free.provenance["options"]["planar_motion"], false);
}

TEST(VisualOdometry, TriangulatedPointsLieOnTheTrueSurfaces) {
  const Dataset& dataset = SharedRun();
  MappingOptions options;
  options.flow_points = false;  // the tracked points (flow points: flow_points_test.cc)
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, options, Progress(), &report);
  ASSERT_TRUE(report.point_error_median_percent.has_value());
  EXPECT_GT(report.points, 700);  // 921 measured with the 9 px tracker
  EXPECT_GT(report.points_evaluated, report.points * 9 / 10);
  // At 512x256 one pixel is 0.7 degrees; the 2 % target is measured at 1024x512 (bench).
  // Measured 2.12 % with the 9 px tracker.
  EXPECT_LT(*report.point_error_median_percent, 3.5);
}

// Blue-sky-coloured tracked points above the camera are dropped and counted; with the rule off
// the same run keeps them, and nothing else changes.
TEST(VisualOdometry, SkyColouredPointsAboveTheCameraAreDropped) {
  const Dataset& dataset = SharedRun();
  MappingOptions options;
  options.flow_points = false;
  MappingReport with_rule, without_rule;
  const Map kept = BuildMapFromSequence(dataset, options, Progress(), &with_rule);
  options.sky_coloured_min_rise_m = 0;
  const Map all = BuildMapFromSequence(dataset, options, Progress(), &without_rule);
  EXPECT_EQ(without_rule.sky_coloured_points_dropped, 0);
  EXPECT_GT(with_rule.sky_coloured_points_dropped, 0);
  EXPECT_EQ(all.points.size(), kept.points.size() + with_rule.sky_coloured_points_dropped);
  auto sky_coloured_and_high = [&](const MapPoint& p) {
    return p.b > p.r + 30 && p.b > p.g + 10 &&
           p.point_in_world.z() > MappingOptions().camera_height_m + 1.8 + 0.5;
  };
  EXPECT_EQ(std::count_if(kept.points.begin(), kept.points.end(), sky_coloured_and_high), 0);
  EXPECT_GE(std::count_if(all.points.begin(), all.points.end(), sky_coloured_and_high), 1);
  // The trajectory does not depend on the points.
  ASSERT_EQ(kept.keyframes.size(), all.keyframes.size());
  EXPECT_EQ(kept.keyframes.back().world_from_cam.translation,
            all.keyframes.back().world_from_cam.translation);
}

}  // namespace
}  // namespace viewseq

// Mapping without odometry when the camera does not translate (issue 19): a robot waiting at
// the start, or turning on the spot, must not get invented motion; and a user-given scale.
#include <cmath>
#include <filesystem>
#include <string>

#include "simulated_run.h"
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/mapping/visual_odometry.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_still_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A short pinhole run without odometry: `spacing_m` per frame, `turn_deg` per frame from
// the second frame on.
Dataset RenderRun(const std::string& name, double spacing_m, double turn_deg, int frames = 10) {
  testing::SimulatedRunOptions run;
  run.camera = Camera::PinholeFromHfov(320, 240, 90);
  run.frames = frames;
  run.spacing_m = spacing_m;
  run.turn_deg_per_frame = turn_deg;
  run.turn_from_frame = 1;
  run.odometry = false;
  run.depth = false;
  return testing::WriteSimulatedRun(TempDir(name) / "dataset", run);
}

double PathLength(const Map& map) {
  double length = 0;
  for (std::size_t i = 1; i < map.keyframes.size(); ++i) {
    length += (map.keyframes[i].world_from_cam.translation -
               map.keyframes[i - 1].world_from_cam.translation)
                  .norm();
  }
  return length;
}

bool HasWarning(const MappingReport& report, const std::string& text) {
  for (const std::string& w : report.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(StillCamera, AStandingCameraWithoutOdometryKeepsItsPositionAndIsWarnedOnce) {
  const Dataset dataset = RenderRun("standing", 0.0, 0.0);
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, MappingOptions(), Progress(), &report);
  ASSERT_EQ(map.keyframes.size(), 10u);
  std::printf("standing: path %.6f (units), warnings:\n", PathLength(map));
  for (const std::string& w : report.warnings) std::printf("  %s\n", w.c_str());
  EXPECT_LT(PathLength(map), 1e-9);  // no invented motion (without the check: 19.2 units)
  EXPECT_TRUE(HasWarning(report, "frames 0-9: no translation seen"));
  int stretches = 0;
  for (const std::string& w : report.warnings)
    stretches += w.find("no translation seen") != std::string::npos;
  EXPECT_EQ(stretches, 1);
  for (const FramePoseRecord& r : report.frame_records) {
    if (r.frame_index > 0) {
      EXPECT_NE(r.reason.find("no translation seen"), std::string::npos);
    }
  }
}

TEST(StillCamera, ACameraTurningOnTheSpotGetsItsRotationAndNoTranslation) {
  const Dataset dataset = RenderRun("turning", 0.0, 1.5);
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, MappingOptions(), Progress(), &report);
  ASSERT_EQ(map.keyframes.size(), 10u);
  EXPECT_LT(PathLength(map), 1e-9);
  // The rotation relative to the first frame follows the true 1.5 degrees per frame.
  const Rigid3d& first = map.keyframes.front().world_from_cam;
  const Rigid3d& last = map.keyframes.back().world_from_cam;
  const Rigid3d& true_first = *dataset.frames.front().world_from_cam_truth;
  const Rigid3d& true_last = *dataset.frames.back().world_from_cam_truth;
  const double estimated = RadToDeg(RotationAngleBetween(first.rotation, last.rotation));
  const double truth = RadToDeg(RotationAngleBetween(true_first.rotation, true_last.rotation));
  std::printf("turning: rotation %.3f deg (true %.3f)\n", estimated, truth);
  EXPECT_NEAR(estimated, truth, 0.3);
  EXPECT_TRUE(HasWarning(report, "no translation seen"));
}

TEST(StillCamera, AMovingCameraIsNotTakenForAStandingOneAndTheUserScaleIsApplied) {
  const Dataset dataset = RenderRun("moving", 0.3, 0.0);
  MappingOptions options;
  options.scale_from.frame_a = 0;
  options.scale_from.frame_b = 9;
  options.scale_from.metres = 2.7;
  MappingReport report;
  const Map map = BuildMapFromSequence(dataset, options, Progress(), &report);
  EXPECT_FALSE(HasWarning(report, "no translation seen"));
  EXPECT_EQ(report.scale_source, "user");
  EXPECT_TRUE(report.metric_scale);
  const double span =
      (map.keyframes[9].world_from_cam.translation - map.keyframes[0].world_from_cam.translation)
          .norm();
  EXPECT_NEAR(span, 2.7, 1e-9);
  // The intermediate camera is where the truth puts it, within 5 % of the span.
  const double middle =
      (map.keyframes[5].world_from_cam.translation - map.keyframes[0].world_from_cam.translation)
          .norm();
  std::printf("moving: frame 5 at %.3f m from frame 0 (true 1.5)\n", middle);
  EXPECT_NEAR(middle, 1.5, 0.135);
  EXPECT_EQ(map.provenance["options"]["scale_from"]["metres"], 2.7);

  // Frames the camera did not move between cannot give a scale; a frame outside the run or
  // odometry to scale by are refused.
  const Dataset standing = RenderRun("standing_scaled", 0.0, 0.0, 4);
  options.scale_from.frame_b = 3;
  EXPECT_THROW(BuildMapFromSequence(standing, options, Progress(), nullptr), ComputationError);
  options.scale_from.frame_b = 30;
  EXPECT_THROW(BuildMapFromSequence(standing, options, Progress(), nullptr), OptionsError);
}

}  // namespace
}  // namespace viewseq

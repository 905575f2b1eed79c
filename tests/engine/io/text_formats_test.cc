// TUM trajectories and odometry CSV: round trips and refusals.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "engine/io/odometry_io.h"
#include "engine/io/trajectory_io.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

void ExpectRefused(const std::string& text, int line, const std::string& field,
                   const std::string& words, bool odometry) {
  const InputError error = CatchInputError([&] {
    if (odometry) {
      ParseOdometryCsv(text, "odometry.csv");
    } else {
      ParseTumTrajectory(text, "trajectory.tum");
    }
  });
  EXPECT_EQ(error.file(), odometry ? "odometry.csv" : "trajectory.tum");
  EXPECT_EQ(error.line(), line) << error.what();
  EXPECT_EQ(error.field(), field) << error.what();
  EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
}

TEST(TumTrajectory, RoundTrip) {
  TestFolder folder;
  Trajectory trajectory;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    trajectory.push_back({1.5 + 0.1 * i, Rigid3d(q, Eigen::Vector3d(i * 0.3, -i, 1e-3 * i))});
  }
  WriteTumTrajectory(folder / "t.tum", trajectory);
  const Trajectory back = ReadTumTrajectory(folder / "t.tum");
  ASSERT_EQ(back.size(), trajectory.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp, trajectory[i].timestamp, 1e-6);
    EXPECT_LT(
        (back[i].world_from_cam.translation - trajectory[i].world_from_cam.translation).norm(),
        1e-12);
    EXPECT_LT(
        back[i].world_from_cam.rotation.angularDistance(trajectory[i].world_from_cam.rotation),
        1e-12);
  }
  EXPECT_NEAR(TrajectoryLength(back), 19 * std::sqrt(0.09 + 1 + 1e-6), 1e-9);
}

TEST(TumTrajectory, ReadsCommentsBlanksAndTabs) {
  const Trajectory t =
      ParseTumTrajectory("# header\n\n1.0\t1 2 3 0 0 0 2\r\n2 0 0 0 0 0 0 1\n", "x");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[0].world_from_cam.rotation.w(), 1.0, 1e-12);  // normalised
  EXPECT_EQ(t[0].world_from_cam.translation, Eigen::Vector3d(1, 2, 3));
}

TEST(TumTrajectory, RefusesMalformedInput) {
  ExpectRefused("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", 2, "qw", "expected 8 values", false);
  ExpectRefused("1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n", 2, "ty", "is not a number", false);
  ExpectRefused("# c\n1 0 0 nan 0 0 0 1\n", 2, "tz", "not a finite number", false);
  ExpectRefused("1 0 0 0 0 0 0 0\n", 1, "qw", "zero norm", false);
  ExpectRefused("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", 2, "timestamp", "must not decrease", false);
  ExpectRefused("1 0 0 0 0 0 0 1 5\n", 1, "qw", "found 9", false);
}

TEST(OdometryCsv, RoundTrip) {
  TestFolder folder;
  std::vector<OdometrySample> samples;
  for (int i = 0; i < 10; ++i) samples.push_back({0.2 * i, 3.0 * i, -0.5 * i, 0.01 * i - 3.1});
  WriteOdometryCsv(folder / "odometry.csv", samples);
  const std::string text = ReadFileToString(folder / "odometry.csv");
  EXPECT_EQ(text.substr(0, 18), "timestamp,x,y,yaw\n");
  const auto back = ReadOdometryCsv(folder / "odometry.csv");
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp, samples[i].timestamp, 1e-6);
    EXPECT_EQ(back[i].x, samples[i].x);
    EXPECT_EQ(back[i].y, samples[i].y);
    EXPECT_EQ(back[i].yaw, samples[i].yaw);
  }
  EXPECT_NEAR(OdometryPathLength(back), 9 * std::hypot(3.0, 0.5), 1e-9);
}

TEST(OdometryCsv, RefusesMalformedInput) {
  ExpectRefused("", 1, "header", "missing header", true);
  ExpectRefused("t,x,y,yaw\n0,0,0,0\n", 1, "header", "expected 'timestamp,x,y,yaw'", true);
  ExpectRefused("timestamp,x,y,yaw\n0,0,0,0\n1,2,3\n", 3, "yaw", "found 3", true);
  ExpectRefused("timestamp,x,y,yaw\n0,0,abc,0\n", 2, "y", "is not a number", true);
  ExpectRefused("timestamp,x,y,yaw\n0,inf,0,0\n", 2, "x", "not a finite number", true);
  ExpectRefused("timestamp,x,y,yaw\n0,0,0,0\n\n1,0,0,0\n", 3, "timestamp", "blank line", true);
  ExpectRefused("timestamp,x,y,yaw\n1,0,0,0\n0,0,0,0\n", 3, "timestamp", "must not decrease", true);
}

}  // namespace
}  // namespace viewseq

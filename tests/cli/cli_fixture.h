#pragma once

#include <gtest/gtest.h>

#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"
#include "engine/route/route.h"
#include "tests/cli/cli_support.h"

namespace viewseq::cli_test {

// A folder with a three-frame dataset of tiny panoramas (ds/), a map of two of its frames
// (map/) and a 20 m route (route.json), written with the engine, removed afterwards.
class CliFixture : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("viewseq_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // A three-frame dataset of tiny panoramas.
    DatasetWriterOptions options;
    options.camera = Camera::Equirectangular(32, 16);
    DatasetWriter writer(dataset(), options);
    for (int i = 0; i < 3; ++i) {
      DatasetWriterFrame frame;
      frame.timestamp = i;
      frame.image = cv::Mat(16, 32, CV_8UC3, cv::Scalar(40 * i, 80, 120));
      writer.AddFrame(frame);
    }
    writer.Finish();
    // A map of two of its frames.
    Map map;
    map.id = "0123456789abcdef";
    map.dataset_root = dataset();
    for (int i = 0; i < 2; ++i) {
      Keyframe k;
      k.id = i;
      k.timestamp = i;
      k.world_from_cam.translation = Eigen::Vector3d(i, 0, 1.2);
      k.image_path = dataset() / "images" / DatasetImageName(i);
      k.camera = options.camera;
      map.keyframes.push_back(k);
    }
    for (int i = 0; i < 10; ++i) {
      MapPoint p;
      p.point_in_world = Eigen::Vector3d(5 + i, i % 3, 1);
      map.points.push_back(p);
    }
    SaveMap(map, map_dir());
    Route route;
    route.name = "test";
    route.vertices = {Eigen::Vector2d(0, 0), Eigen::Vector2d(20, 0)};
    WriteRoute(route_file(), route);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  fs::path dataset() const { return root_ / "ds"; }
  fs::path map_dir() const { return root_ / "map"; }
  fs::path route_file() const { return root_ / "route.json"; }
  RunResult Run(const std::vector<std::string>& args) { return RunViewseq(args, root_); }

  // Runs `args`, expects exit code `code` with `message` on stderr and `kept` unchanged.
  void ExpectExit(int code, const std::vector<std::string>& args, const fs::path& kept,
                  const std::string& message) {
    const std::string before = Snapshot(kept);
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(Snapshot(kept), before) << kept;
  }
  // Runs `args`, expects exit code 1 (refused input) with `message`, `kept` unchanged.
  void ExpectRefused(const std::vector<std::string>& args, const fs::path& kept,
                     const std::string& message) {
    ExpectExit(1, args, kept, message);
  }

  fs::path root_;
};

}  // namespace viewseq::cli_test

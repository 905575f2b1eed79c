// `viewseq import` as a user runs it: the dataset written, the exit codes of refusals (1 bad
// input, 2 bad usage) and nothing written on a refusal.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "tests/cli/cli_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliImport = CliFixture;

TEST_F(CliImport, AFolderOfPanoramasWithOdometryBecomesADataset) {
  const fs::path pano = root_ / "pano";
  fs::create_directories(pano);
  for (int i = 0; i < 4; ++i) {
    cv::imwrite((pano / ("p" + std::to_string(i) + ".jpg")).string(),
                cv::Mat(16, 32, CV_8UC3, cv::Scalar(10 * i, 50, 90)));
  }
  WriteFileAtomically(root_ / "odo.csv", std::string("timestamp,x,y,yaw\n10,0,0,0\n13,3,0,0\n"));
  const fs::path out = root_ / "imported";
  const RunResult r = Run({"import", "images", pano.string(), "--out", out.string(), "--odometry",
                           (root_ / "odo.csv").string(), "--start-time", "10", "--distance", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("import images: 2 of 4 frames"), std::string::npos) << r.out;
  const Dataset dataset = ReadDataset(out);
  ASSERT_EQ(dataset.frames.size(), 2u);
  EXPECT_NEAR(dataset.frames[1].odometry->x, 2.0, 1e-9);

  // Refusals: the source as output (1), a log of other times (1), a usage error (2).
  ExpectRefused({"import", "images", pano.string(), "--out", pano.string()}, pano,
                "--out is the input SOURCE");
  WriteFileAtomically(root_ / "late.csv", std::string("timestamp,x,y,yaw\n100,0,0,0\n"));
  ExpectRefused({"import", "images", pano.string(), "--out", (root_ / "x").string(), "--odometry",
                 (root_ / "late.csv").string()},
                root_ / "late.csv", "does not overlap the frames'");
  EXPECT_FALSE(fs::exists(root_ / "x"));
  ExpectExit(2, {"import", "tum", pano.string(), "--out", (root_ / "x").string()}, pano,
             "--camera");
  ExpectExit(2, {"import", "photos", pano.string(), "--out", (root_ / "x").string()}, pano,
             "is not colmap, euroc, tum, images or video");
  ExpectExit(2,
             {"import", "images", pano.string(), "--out", (root_ / "x").string(), "--every", "-1"},
             pano, "--every -1: must not be negative");
}

}  // namespace
}  // namespace viewseq::cli_test

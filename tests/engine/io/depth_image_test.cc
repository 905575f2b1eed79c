// Depth images: written compressed and lossless, read back bit for bit by cv::imread.
#include "engine/io/depth_image.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

// A depth image like the renderer's: a ground plane below the horizon (distance grows towards
// it), a wall on one side, sky (+inf) above, and a little noise in the low bits.
cv::Mat RenderedLikeDepth(int width, int height) {
  cv::Mat depth(height, width, CV_32FC1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-1e-4f, 1e-4f);
  for (int v = 0; v < height; ++v) {
    const double elevation = M_PI / 2 - (v + 0.5) * M_PI / height;
    for (int u = 0; u < width; ++u) {
      float d = std::numeric_limits<float>::infinity();
      if (u < width / 4) {
        d = static_cast<float>(6.0 / std::cos(elevation)) + noise(rng);  // the wall
      } else if (elevation < -0.01) {
        d = static_cast<float>(1.2 / std::sin(-elevation)) + noise(rng);  // the ground
      }
      depth.at<float>(v, u) = d;
    }
  }
  return depth;
}

TEST(DepthImage, ReadsBackBitForBitAndIsSmallerThanRaw) {
  TestFolder folder;
  const cv::Mat depth = RenderedLikeDepth(256, 128);
  const auto file = folder / "000000.tiff";
  WriteDepthImage(file, depth);
  const cv::Mat read = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(read.type(), CV_32FC1);
  ASSERT_EQ(read.size(), depth.size());
  EXPECT_EQ(std::memcmp(read.data, depth.data, depth.total() * sizeof(float)), 0);
  EXPECT_TRUE(std::isinf(read.at<float>(0, 200)));
  const auto raw_bytes = depth.total() * sizeof(float);
  const auto file_bytes = std::filesystem::file_size(file);
  EXPECT_LT(file_bytes, raw_bytes * 3 / 4) << file_bytes << " bytes for " << raw_bytes << " raw";
}

TEST(DepthImage, RefusesOtherImagesAndUnwritablePaths) {
  TestFolder folder;
  const cv::Mat bytes(4, 4, CV_8UC1, cv::Scalar(1));
  const InputError e = CatchInputError([&] { WriteDepthImage(folder / "a.tiff", bytes); });
  EXPECT_NE(std::string(e.what()).find("a.tiff"), std::string::npos) << e.what();
  const cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(WriteDepthImage(folder / "missing" / "a.tiff", depth), IoError);
}

}  // namespace
}  // namespace viewseq

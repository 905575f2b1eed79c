#include "engine/synthesis/keyframe_images.h"

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/core/parallel.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

// `count` distinct 64x32 colour images written as PNG files into a fresh folder.
struct ImageFiles {
  explicit ImageFiles(int count) {
    dir = fs::temp_directory_path() / ("viewseq_keyframe_images_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (int i = 0; i < count; ++i) {
      cv::Mat image(32, 64, CV_8UC3, cv::Scalar(i, 2 * i, 255 - i));
      image.at<cv::Vec3b>(i % 32, i) = cv::Vec3b(7, 7, 7);
      images.push_back(image);
      paths.push_back(dir / ("k" + std::to_string(i) + ".png"));
      cv::imwrite(paths.back().string(), image);
    }
  }
  ~ImageFiles() { fs::remove_all(dir); }
  fs::path dir;
  std::vector<cv::Mat> images;
  std::vector<fs::path> paths;
};

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

constexpr std::size_t kImageBytes = 64 * 32 * 3;

TEST(KeyframeImages, TheBudgetBoundsTheDecodedImagesAndDroppedOnesAreReadAgain) {
  const ImageFiles files(10);
  const KeyframeImages images(files.paths, {}, 3 * kImageBytes);
  const cv::Mat first = images.Image(0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(Same(images.Image(i), files.images[static_cast<std::size_t>(i)])) << i;
    EXPECT_LE(images.HeldBytes(), 3 * kImageBytes);
  }
  EXPECT_EQ(images.HeldBytes(), 3 * kImageBytes);
  // Image 0 was dropped long ago: the header handed out still holds its pixels, and asking
  // again reads the file again.
  EXPECT_TRUE(Same(first, files.images[0]));
  EXPECT_TRUE(Same(images.Image(0), files.images[0]));
  // The least recently used goes first: 9 and 8 are held, 0 was just read; reading 7 drops 8.
  (void)images.Image(9);
  (void)images.Image(7);
  EXPECT_EQ(images.HeldBytes(), 3 * kImageBytes);
  fs::remove(files.paths[9]);
  EXPECT_NO_THROW((void)images.Image(9));  // still held: no file read
  fs::remove(files.paths[8]);
  EXPECT_THROW((void)images.Image(8), IoError);  // dropped: read again, and the file is gone
}

TEST(KeyframeImages, WithoutABudgetEveryImageStays) {
  const ImageFiles files(6);
  const KeyframeImages images(files.paths, {}, 0);
  images.LoadAll();
  EXPECT_EQ(images.HeldBytes(), 6 * kImageBytes);
  for (const fs::path& p : files.paths) fs::remove(p);
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(Same(images.Image(i), files.images[static_cast<std::size_t>(i)]));
  }
}

TEST(KeyframeImages, ManyThreadsReadTheRightImagesThroughASmallBudget) {
  const ImageFiles files(12);
  const KeyframeImages images(files.paths, {}, 2 * kImageBytes);
  std::atomic<int> wrong{0};
  ParallelFor(2000, [&](std::size_t n) {
    const int i = static_cast<int>((n * 7) % 12);
    if (!Same(images.Image(i), files.images[static_cast<std::size_t>(i)])) ++wrong;
  });
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_LE(images.HeldBytes(), 2 * kImageBytes);
}

}  // namespace
}  // namespace viewseq

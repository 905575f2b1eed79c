#pragma once

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/rng.h"
#include "engine/recognition/training_set.h"

namespace viewseq::test {

// Writes two photographs whose windows are clearly separable (sky above, trees, road below)
// into `folder` (replaced), with their window-label file; returns the label file's path.
inline std::filesystem::path WriteLabelledPhotographs(const std::filesystem::path& folder) {
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  WindowLabelFile file;
  file.grid = WindowGrid(120, 80, 20);
  Rng rng = MakeRng(7);
  std::uniform_int_distribution<int> noise(-12, 12);
  for (int k = 0; k < 2; ++k) {
    cv::Mat image(80, 120, CV_8UC3);
    for (int y = 0; y < 80; ++y) {
      for (int x = 0; x < 120; ++x) {
        cv::Vec3b c = y < 20 ? cv::Vec3b(230, 180, 120)
                             : (y < 60 ? cv::Vec3b(40, 150, 50) : cv::Vec3b(120, 120, 120));
        for (int ch = 0; ch < 3; ++ch) c[ch] = cv::saturate_cast<uchar>(c[ch] + noise(rng));
        image.at<cv::Vec3b>(y, x) = c;
      }
    }
    std::vector<ObjectClass> labels;
    for (int w = 0; w < file.grid.count(); ++w) {
      const int row = file.grid.RowOf(w);
      labels.push_back(row == 0 ? ObjectClass::kSky
                                : (row < 3 ? ObjectClass::kTree : ObjectClass::kUniform));
    }
    const std::string name = "img" + std::to_string(k) + ".png";
    if (!cv::imwrite((folder / name).string(), image)) {
      throw std::runtime_error("could not write " + (folder / name).string());
    }
    file.images[name] = labels;
  }
  file.Write(folder / "labels.json");
  return folder / "labels.json";
}

}  // namespace viewseq::test

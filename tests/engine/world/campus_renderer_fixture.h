#pragma once

// The campus renderer of seed 1 and a hash of an image's bytes, shared by the renderer's
// tests.

#include <cstdint>

#include <opencv2/core.hpp>

#include "engine/core/rng.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq::test {

inline const Renderer& CampusRenderer() {
  static const Renderer renderer(BuildCampusScene(1));
  return renderer;
}

inline std::uint64_t HashImage(const cv::Mat& image) {
  std::uint64_t hash = 0;
  for (int y = 0; y < image.rows; ++y) {
    const auto* row = image.ptr<std::uint8_t>(y);
    for (std::size_t i = 0; i < image.cols * image.elemSize(); ++i) hash = HashMix(hash, row[i]);
  }
  return hash;
}

}  // namespace viewseq::test

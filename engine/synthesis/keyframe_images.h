#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/io/dataset.h"
#include "engine/mapping/map.h"

namespace viewseq {

// The source images of a synthesizer: one colour image (and optionally one label image) per
// map keyframe. Images read from files are decoded on first use and kept while the decoded
// images stay within a memory budget; beyond it the least recently used are dropped (and read
// again when needed), so a map of many keyframes does not hold them all. Safe to use from
// many threads.
class KeyframeImages {
 public:
  // Decoded images kept at most (colour and labels), by default.
  static constexpr std::size_t kDefaultBudgetBytes = std::size_t{2} << 30;

  // Images are read from the keyframes' image_path on first use; label images from
  // `label_paths` (same order as the keyframes; empty for none). `budget_bytes` 0: no bound.
  KeyframeImages(std::vector<std::filesystem::path> image_paths,
                 std::vector<std::filesystem::path> label_paths = {},
                 std::size_t budget_bytes = kDefaultBudgetBytes);
  // Images given in memory (tests, the studio), all kept. Labels may be empty.
  KeyframeImages(std::vector<cv::Mat> images, std::vector<cv::Mat> labels = {});
  ~KeyframeImages();
  KeyframeImages(const KeyframeImages&) = delete;
  KeyframeImages& operator=(const KeyframeImages&) = delete;

  std::size_t size() const;
  bool has_labels() const;
  // The colour image of keyframe i (CV_8UC3; the returned header keeps its pixels alive when
  // the cache drops them). Throws IoError naming the file when it cannot be read.
  cv::Mat Image(int i) const;
  // The label image of keyframe i, or an empty Mat.
  cv::Mat Labels(int i) const;
  // Loads every image now (in parallel) so that later calls never touch the disk, as far as
  // the budget holds them.
  void LoadAll() const;
  // Bytes of the decoded images held now.
  std::size_t HeldBytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Source images of a map: the keyframes' image paths, and label images from `dataset` (the
// frames whose index equals a keyframe id) when every keyframe has one. Images load lazily.
std::shared_ptr<KeyframeImages> KeyframeImagesForMap(const Map& map, const Dataset* dataset);

}  // namespace viewseq

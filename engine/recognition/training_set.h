#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/object_class.h"
#include "engine/recognition/window_features.h"
#include "engine/recognition/window_grid.h"

namespace viewseq {

// One labelled window: its class and its (unscaled) feature vector.
struct WindowSample {
  ObjectClass label = ObjectClass::kVoid;
  std::vector<double> features;
  std::string source;  // image it came from, for reports
  int window = 0;      // window index in that image
};

// Windows for training or evaluating an object recogniser. Every sample was cut with
// `grid` and described with `features`.
struct WindowTrainingSet {
  WindowGrid grid;
  FeatureOptions features;
  std::vector<WindowSample> samples;

  // Samples per class, indexed by ObjectClass id (0 = void, always 0).
  std::array<int, kObjectClassCount + 1> ClassCounts() const;
  // Appends every sample of `other`; throws InputError when grids or features differ.
  void Append(const WindowTrainingSet& other);
};

// The majority class of each window of `labels` (CV_8UC1 ObjectClass ids) when it covers at
// least `min_fraction` of the window, else kVoid (the window is skipped for training).
// Void pixels count towards the window's area but never win.
std::vector<ObjectClass> MajorityWindowLabels(const cv::Mat& labels, const WindowGrid& grid,
                                              double min_fraction = 0.6);

// Adds the windows of a colour image with its label image (the renderer's labels/). Windows
// without a >= min_fraction majority are skipped. Returns the number added. Throws InputError
// naming `source` when sizes differ from the set's grid.
int AddLabelledImage(WindowTrainingSet& set, const cv::Mat& image_bgr, const cv::Mat& labels,
                     const std::string& source, double min_fraction = 0.6);

// A window-label file: per-window classes of real images, written by the studio's labelling
// tool next to the images (docs/formats.md, "Window-label file"). Image names are relative
// to the file's folder; window classes are ObjectClass ids, 0 = not labelled.
struct WindowLabelFile {
  WindowGrid grid;
  std::map<std::string, std::vector<ObjectClass>> images;  // image name -> count() labels

  // Throws InputError naming the file and field on any malformed content.
  static WindowLabelFile Read(const std::filesystem::path& path);
  // Writes atomically (temporary file + rename). Throws IoError.
  void Write(const std::filesystem::path& path) const;
};

// Adds every labelled window of every image of a window-label file (images are read from
// the file's folder). Throws InputError for a missing image, an image whose size does not
// match the file's grid, or a grid that differs from the set's. Returns the number added.
int AddWindowLabelFile(WindowTrainingSet& set, const std::filesystem::path& label_file);

}  // namespace viewseq

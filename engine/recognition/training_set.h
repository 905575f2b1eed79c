#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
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
  // Where the image came from (e.g. the index of its lighting condition); samples of one
  // group are held out together in the recogniser's cross-validation.
  int group = 0;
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

// A random photometric change of a whole image, for training-set augmentation: the
// recogniser should not learn the colour of one day's light. Per image: exposure gain,
// per-channel white balance and saturation (0 = grey, 1 = unchanged), applied as
// out = gain * balance_c * (luma + saturation * (in_c - luma)), clipped to [0, 255].
struct PhotometricJitter {
  double exposure_min = 0.75, exposure_max = 1.3;
  double white_balance = 0.12;  // each channel's gain in [1 - x, 1 + x]
  double saturation_min = 0.0, saturation_max = 1.2;
  // Optical, not photometric: a Gaussian blur of sigma uniform in [0, blur_sigma_max_px]
  // pixels, the softness of views resampled from keyframes (0: none, and no draw).
  double blur_sigma_max_px = 0.0;

  void Check() const;
  nlohmann::json ToJson() const;
};

// Applies one draw of `jitter` (seeded by `seed`) to a CV_8UC3 image.
cv::Mat JitterImage(const cv::Mat& image_bgr, const PhotometricJitter& jitter,
                    unsigned long long seed);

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

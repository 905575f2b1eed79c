#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/recognition/window_grid.h"

namespace viewseq {

// Which image features describe a window. The paper uses the mean r, g, b and the edge
// density; the others are optional additions whose effect the experiment measures
// (docs/modules/recognition.md gives the figures).
struct FeatureOptions {
  bool rgb_mean = true;            // mean r, g, b in [0, 1] (paper)
  bool edge_density = true;        // fraction of Canny edge pixels (paper)
  bool color_spread = true;        // standard deviation of r, g, b
  bool hue_saturation = true;      // mean saturation and circular mean of hue (cos, sin)
  bool gradient_histogram = true;  // magnitude-weighted histogram of gradient orientation
  int gradient_bins = 4;           // bins over [0, pi) for the histogram
  bool vertical_position = true;   // window centre row / image height
  double canny_low = 60;           // Canny thresholds for the edge density
  double canny_high = 150;

  // Number of values per window.
  int Dimension() const;
  // Names of the values in order ("r", "g", "b", "edge", ...), for reports.
  std::vector<std::string> Names() const;
  void Check() const;
  nlohmann::json ToJson() const;
  static FeatureOptions FromJson(const nlohmann::json& json, const std::string& file);
  // The paper's set only (rgb_mean and edge_density).
  static FeatureOptions PaperOnly();

  bool operator==(const FeatureOptions& other) const = default;
};

// Feature vectors of every window of `image_bgr` (CV_8UC3) cut by `grid`, one row per window
// in window order. Throws InputError when the image size does not match the grid.
std::vector<std::vector<double>> ComputeWindowFeatures(const cv::Mat& image_bgr,
                                                       const WindowGrid& grid,
                                                       const FeatureOptions& options);

// Min-max scaling of each feature to [-1, 1] (as libsvm's svm-scale does), fitted on the
// training set and stored with the model so that prediction scales identically.
struct FeatureScaling {
  std::vector<double> lower;
  std::vector<double> upper;

  // Fits the ranges of `rows` (all of the same dimension). Throws ComputationError if empty.
  static FeatureScaling Fit(const std::vector<std::vector<double>>& rows);
  // Scales one vector; values outside the fitted range extrapolate linearly. Constant
  // features map to 0. Throws InputError when the dimension differs.
  std::vector<double> Apply(const std::vector<double>& row) const;
  int Dimension() const { return static_cast<int>(lower.size()); }
  nlohmann::json ToJson() const;
  static FeatureScaling FromJson(const nlohmann::json& json, const std::string& file);
};

}  // namespace viewseq

#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace viewseq {

// The regular grid of square windows laid over an image, as the paper's first stage sees
// it. Windows tile the image from its top-left corner; a remainder narrower than one window
// on the right or bottom is not covered. Window index = row * cols() + col. Route packages
// store the grid so that a robot cuts its images the same way.
struct WindowGrid {
  int image_width = 0;
  int image_height = 0;
  int window_px = 0;

  WindowGrid() = default;
  WindowGrid(int width, int height, int window)
      : image_width(width), image_height(height), window_px(window) {}

  int cols() const { return window_px > 0 ? image_width / window_px : 0; }
  int rows() const { return window_px > 0 ? image_height / window_px : 0; }
  int count() const { return cols() * rows(); }
  // Pixel rectangle of window `index` (0 <= index < count()).
  cv::Rect WindowRect(int index) const;
  int RowOf(int index) const { return index / cols(); }
  int ColOf(int index) const { return index % cols(); }
  // True when an image of this size is cut by this grid.
  bool Fits(const cv::Size& size) const {
    return size.width == image_width && size.height == image_height;
  }

  // Throws OptionsError unless the grid holds at least one window.
  void Check() const;
  std::string ToString() const;  // "640x480/32"
  nlohmann::json ToJson() const;
  // Throws InputError naming `file` and the field when the JSON is not a valid grid.
  static WindowGrid FromJson(const nlohmann::json& json, const std::string& file);

  bool operator==(const WindowGrid& other) const = default;
};

}  // namespace viewseq

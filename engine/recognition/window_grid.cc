#include "engine/recognition/window_grid.h"

#include <cstdint>
#include <limits>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/geometry/camera.h"

namespace viewseq {

cv::Rect WindowGrid::WindowRect(int index) const {
  return cv::Rect(ColOf(index) * window_px, RowOf(index) * window_px, window_px, window_px);
}

void WindowGrid::Check() const {
  CheckOption(window_px > 0, "window_px", "must be positive");
  CheckOption(image_width >= window_px && image_height >= window_px, "window_px",
              "must not exceed the image size " + std::to_string(image_width) + "x" +
                  std::to_string(image_height));
}

std::string WindowGrid::ToString() const {
  return std::to_string(image_width) + "x" + std::to_string(image_height) + "/" +
         std::to_string(window_px);
}

nlohmann::json WindowGrid::ToJson() const {
  return {{"image_width", image_width},
          {"image_height", image_height},
          {"window_px", window_px},
          {"cols", cols()},
          {"rows", rows()}};
}

WindowGrid WindowGrid::FromJson(const nlohmann::json& json, const std::string& file) {
  // Each a positive int: a negative width and height made a grid of positive count, and
  // count() of a large grid overflowed int.
  auto get = [&](const char* key) {
    if (!json.is_object() || !json.contains(key) || !json[key].is_number_integer()) {
      throw InputError(file, 0, std::string("grid.") + key, "missing or not an integer");
    }
    const nlohmann::json& value = json[key];
    constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
    const bool positive_int =
        value.is_number_unsigned()
            ? value.get<std::uint64_t>() >= 1 &&
                  value.get<std::uint64_t>() <= std::uint64_t(kIntMax)
            : value.get<std::int64_t>() >= 1 && value.get<std::int64_t>() <= kIntMax;
    if (!positive_int) {
      throw InputError(file, 0, std::string("grid.") + key, "must be a positive integer");
    }
    return value.get<int>();
  };
  // One at a time, so that the first bad field in the file's order is the one named.
  const int width = get("image_width");
  const int height = get("image_height");
  const int window_px = get("window_px");
  WindowGrid grid(width, height, window_px);
  if (static_cast<std::int64_t>(grid.image_width) * grid.image_height > kMaxImagePixels) {
    throw InputError(file, 0, "grid",
                     "image " + std::to_string(grid.image_width) + "x" +
                         std::to_string(grid.image_height) + " has more than " +
                         std::to_string(kMaxImagePixels) + " pixels");
  }
  if (grid.count() <= 0) {
    throw InputError(file, 0, "grid", "holds no window (" + grid.ToString() + ")");
  }
  return grid;
}

}  // namespace viewseq

#include "engine/recognition/training_set.h"

#include <algorithm>
#include <array>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/rng.h"
#include "engine/io/atomic_file.h"
#include "engine/recognition/file_util.h"

namespace viewseq {

std::array<int, kObjectClassCount + 1> WindowTrainingSet::ClassCounts() const {
  std::array<int, kObjectClassCount + 1> counts{};
  for (const WindowSample& s : samples) {
    const int id = static_cast<int>(s.label);
    if (id >= 1 && id <= kObjectClassCount) ++counts[id];
  }
  return counts;
}

void WindowTrainingSet::Append(const WindowTrainingSet& other) {
  if (!(other.grid == grid) || !(other.features == features)) {
    throw InputError("cannot merge window sets with different grids or features (" +
                     grid.ToString() + " vs " + other.grid.ToString() + ")");
  }
  samples.insert(samples.end(), other.samples.begin(), other.samples.end());
}

void PhotometricJitter::Check() const {
  CheckOption(exposure_min > 0 && exposure_min <= exposure_max, "exposure_min/exposure_max",
              "must satisfy 0 < min <= max");
  CheckOption(white_balance >= 0 && white_balance < 1, "white_balance", "must be in [0, 1)");
  CheckOption(saturation_min >= 0 && saturation_min <= saturation_max,
              "saturation_min/saturation_max", "must satisfy 0 <= min <= max");
  CheckOption(blur_sigma_max_px >= 0 && blur_sigma_max_px <= 10, "blur_sigma_max_px",
              "must be in [0, 10]");
}

nlohmann::json PhotometricJitter::ToJson() const {
  return {{"exposure", {exposure_min, exposure_max}},
          {"white_balance", white_balance},
          {"saturation", {saturation_min, saturation_max}},
          {"blur_sigma_max_px", blur_sigma_max_px}};
}

cv::Mat JitterImage(const cv::Mat& image_bgr, const PhotometricJitter& jitter,
                    unsigned long long seed) {
  jitter.Check();
  if (image_bgr.type() != CV_8UC3) throw InputError("jitter needs an 8-bit colour image");
  Rng rng = MakeRng(seed, 0x717);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const double gain = uniform(jitter.exposure_min, jitter.exposure_max);
  std::array<double, 3> balance{};
  for (double& b : balance) b = gain * uniform(1 - jitter.white_balance, 1 + jitter.white_balance);
  const double saturation = uniform(jitter.saturation_min, jitter.saturation_max);
  cv::Mat out(image_bgr.size(), CV_8UC3);
  for (int y = 0; y < image_bgr.rows; ++y) {
    const cv::Vec3b* in = image_bgr.ptr<cv::Vec3b>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image_bgr.cols; ++x) {
      const double luma = 0.114 * in[x][0] + 0.587 * in[x][1] + 0.299 * in[x][2];
      for (int c = 0; c < 3; ++c) {
        const double v = balance[c] * (luma + saturation * (in[x][c] - luma));
        o[x][c] = cv::saturate_cast<std::uint8_t>(v);
      }
    }
  }
  if (jitter.blur_sigma_max_px > 0) {
    const double sigma = uniform(0.0, jitter.blur_sigma_max_px);
    if (sigma > 0.05) cv::GaussianBlur(out, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  }
  return out;
}

std::vector<ObjectClass> MajorityWindowLabels(const cv::Mat& labels, const WindowGrid& grid,
                                              double min_fraction) {
  if (labels.type() != CV_8UC1) throw InputError("label image must be 8-bit single channel");
  if (!grid.Fits(labels.size())) {
    throw InputError("label image of " + std::to_string(labels.cols) + "x" +
                     std::to_string(labels.rows) + " does not match the window grid " +
                     grid.ToString());
  }
  std::vector<ObjectClass> out(grid.count(), ObjectClass::kVoid);
  for (int w = 0; w < grid.count(); ++w) {
    const cv::Rect rect = grid.WindowRect(w);
    std::array<int, 256> hist{};
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      const std::uint8_t* row = labels.ptr<std::uint8_t>(y);
      for (int x = rect.x; x < rect.x + rect.width; ++x) ++hist[row[x]];
    }
    int best = 0, best_count = 0;
    for (int id = 1; id <= kObjectClassCount; ++id) {
      if (hist[id] > best_count) {
        best = id;
        best_count = hist[id];
      }
    }
    if (best > 0 && best_count >= min_fraction * rect.area()) {
      out[w] = static_cast<ObjectClass>(best);
    }
  }
  return out;
}

int AddLabelledImage(WindowTrainingSet& set, const cv::Mat& image_bgr, const cv::Mat& labels,
                     const std::string& source, double min_fraction) {
  if (!set.grid.Fits(image_bgr.size()) || !set.grid.Fits(labels.size())) {
    throw InputError(source, 0, "",
                     "image or label size does not match the window grid " + set.grid.ToString());
  }
  const std::vector<ObjectClass> classes = MajorityWindowLabels(labels, set.grid, min_fraction);
  const std::vector<std::vector<double>> features =
      ComputeWindowFeatures(image_bgr, set.grid, set.features);
  int added = 0;
  for (int w = 0; w < set.grid.count(); ++w) {
    if (classes[w] == ObjectClass::kVoid) continue;
    set.samples.push_back({classes[w], features[w], source, w});
    ++added;
  }
  return added;
}

WindowLabelFile WindowLabelFile::Read(const std::filesystem::path& path) {
  const nlohmann::json json = recognition_internal::ReadJson(path);
  const std::string file = path.string();
  if (!json.is_object()) throw InputError(file, 0, "", "must be a JSON object");
  if (!json.contains("format") || json["format"] != "viewseq-window-labels") {
    throw InputError(file, 0, "format", "must be \"viewseq-window-labels\"");
  }
  if (!json.contains("version") || !json["version"].is_number_integer() ||
      json["version"].get<int>() != 1) {
    throw InputError(file, 0, "version", "must be 1");
  }
  WindowLabelFile out;
  if (!json.contains("grid")) throw InputError(file, 0, "grid", "missing");
  out.grid = WindowGrid::FromJson(json["grid"], file);
  if (!json.contains("images") || !json["images"].is_array()) {
    throw InputError(file, 0, "images", "missing or not an array");
  }
  const nlohmann::json& images = json["images"];
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string field = "images[" + std::to_string(i) + "]";
    const nlohmann::json& entry = images[i];
    if (!entry.is_object() || !entry.contains("image") || !entry["image"].is_string()) {
      throw InputError(file, 0, field + ".image", "missing or not a string");
    }
    if (!entry.contains("windows") || !entry["windows"].is_array()) {
      throw InputError(file, 0, field + ".windows", "missing or not an array");
    }
    const nlohmann::json& windows = entry["windows"];
    if (static_cast<int>(windows.size()) != out.grid.count()) {
      throw InputError(file, 0, field + ".windows",
                       "has " + std::to_string(windows.size()) + " entries, the grid " +
                           out.grid.ToString() + " has " + std::to_string(out.grid.count()));
    }
    std::vector<ObjectClass> classes;
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const nlohmann::json& v = windows[w];
      std::optional<ObjectClass> c;
      if (v.is_number_integer() && v.get<int>() >= 0 && v.get<int>() <= kObjectClassCount) {
        c = static_cast<ObjectClass>(v.get<int>());
      } else if (v.is_string()) {
        c = ObjectClassFromName(v.get<std::string>());
      }
      if (!c) {
        throw InputError(file, 0, field + ".windows[" + std::to_string(w) + "]",
                         "not a class id 0..5 or class name");
      }
      classes.push_back(*c);
    }
    const std::string name = entry["image"].get<std::string>();
    if (out.images.count(name)) throw InputError(file, 0, field + ".image", "repeats " + name);
    out.images[name] = std::move(classes);
  }
  return out;
}

void WindowLabelFile::Write(const std::filesystem::path& path) const {
  nlohmann::json images = nlohmann::json::array();
  for (const auto& [name, classes] : this->images) {
    nlohmann::json windows = nlohmann::json::array();
    for (ObjectClass c : classes) windows.push_back(static_cast<int>(c));
    images.push_back({{"image", name}, {"windows", windows}});
  }
  nlohmann::json json = {{"format", "viewseq-window-labels"},
                         {"version", 1},
                         {"grid", grid.ToJson()},
                         {"images", images}};
  WriteFileAtomically(path, json.dump(1) + "\n");
}

int AddWindowLabelFile(WindowTrainingSet& set, const std::filesystem::path& label_file) {
  const WindowLabelFile labels = WindowLabelFile::Read(label_file);
  if (!(labels.grid == set.grid)) {
    throw InputError(
        label_file.string(), 0, "grid",
        "is " + labels.grid.ToString() + " but the training set uses " + set.grid.ToString());
  }
  const std::filesystem::path folder = label_file.parent_path();
  int added = 0;
  for (const auto& [name, classes] : labels.images) {
    const std::filesystem::path image_path = folder / name;
    cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      throw InputError(label_file.string(), 0, "images[" + name + "]",
                       "image " + image_path.string() + " is missing or unreadable");
    }
    if (!set.grid.Fits(image.size())) {
      throw InputError(label_file.string(), 0, "images[" + name + "]",
                       "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                           ", the grid expects " + set.grid.ToString());
    }
    const auto features = ComputeWindowFeatures(image, set.grid, set.features);
    for (int w = 0; w < set.grid.count(); ++w) {
      if (classes[w] == ObjectClass::kVoid) continue;
      set.samples.push_back({classes[w], features[w], name, w});
      ++added;
    }
  }
  return added;
}

}  // namespace viewseq

#include "engine/recognition/window_features.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"

namespace viewseq {

int FeatureOptions::Dimension() const { return static_cast<int>(Names().size()); }

std::vector<std::string> FeatureOptions::Names() const {
  std::vector<std::string> names;
  if (rgb_mean) names.insert(names.end(), {"r", "g", "b"});
  if (edge_density) names.push_back("edge");
  if (color_spread) names.insert(names.end(), {"r_std", "g_std", "b_std"});
  if (hue_saturation) names.insert(names.end(), {"saturation", "hue_cos", "hue_sin"});
  if (gradient_histogram) {
    for (int i = 0; i < gradient_bins; ++i) names.push_back("grad_" + std::to_string(i));
  }
  if (vertical_position) names.push_back("row");
  return names;
}

void FeatureOptions::Check() const {
  CheckOption(Dimension() > 0, "features", "must enable at least one feature");
  CheckOption(!gradient_histogram || (gradient_bins >= 2 && gradient_bins <= 16), "gradient_bins",
              "must be in [2, 16]");
  CheckOption(canny_low > 0 && canny_high >= canny_low, "canny_low/canny_high",
              "must satisfy 0 < low <= high");
}

nlohmann::json FeatureOptions::ToJson() const {
  return {{"rgb_mean", rgb_mean},
          {"edge_density", edge_density},
          {"color_spread", color_spread},
          {"hue_saturation", hue_saturation},
          {"gradient_histogram", gradient_histogram},
          {"gradient_bins", gradient_bins},
          {"vertical_position", vertical_position},
          {"canny_low", canny_low},
          {"canny_high", canny_high},
          {"names", Names()}};
}

FeatureOptions FeatureOptions::FromJson(const nlohmann::json& json, const std::string& file) {
  FeatureOptions o;
  auto flag = [&](const char* key, bool& out) {
    if (!json.contains(key) || !json[key].is_boolean()) {
      throw InputError(file, 0, std::string("features.") + key, "missing or not a boolean");
    }
    out = json[key].get<bool>();
  };
  auto number = [&](const char* key, double& out) {
    if (!json.contains(key) || !json[key].is_number()) {
      throw InputError(file, 0, std::string("features.") + key, "missing or not a number");
    }
    out = json[key].get<double>();
  };
  if (!json.is_object()) throw InputError(file, 0, "features", "must be an object");
  flag("rgb_mean", o.rgb_mean);
  flag("edge_density", o.edge_density);
  flag("color_spread", o.color_spread);
  flag("hue_saturation", o.hue_saturation);
  flag("gradient_histogram", o.gradient_histogram);
  flag("vertical_position", o.vertical_position);
  double bins = 0;
  number("gradient_bins", bins);
  // Range-checked before the conversion: a double outside int's range makes it undefined.
  if (!(bins >= 0 && bins <= 1024) || bins != std::floor(bins)) {
    throw InputError(file, 0, "features.gradient_bins", "must be a whole number of bins");
  }
  o.gradient_bins = static_cast<int>(bins);
  number("canny_low", o.canny_low);
  number("canny_high", o.canny_high);
  try {
    o.Check();
  } catch (const OptionsError& e) {
    throw InputError(file, 0, "features", e.what());
  }
  return o;
}

FeatureOptions FeatureOptions::PaperOnly() {
  FeatureOptions o;
  o.color_spread = false;
  o.hue_saturation = false;
  o.gradient_histogram = false;
  o.vertical_position = false;
  return o;
}

namespace {

// The whole-image filters the enabled features read (empty when not needed).
struct FeatureImages {
  cv::Mat gray, edges, hsv, gx, gy, magnitude, angle;
};

FeatureImages FilterImage(const cv::Mat& image_bgr, const FeatureOptions& options) {
  FeatureImages images;
  cv::Mat& gray = images.gray;
  if (options.edge_density || options.gradient_histogram) {
    cv::cvtColor(image_bgr, gray, cv::COLOR_BGR2GRAY);
  }
  if (options.edge_density) cv::Canny(gray, images.edges, options.canny_low, options.canny_high);
  if (options.hue_saturation) cv::cvtColor(image_bgr, images.hsv, cv::COLOR_BGR2HSV_FULL);
  if (options.gradient_histogram) {
    cv::Sobel(gray, images.gx, CV_32F, 1, 0, 3);
    cv::Sobel(gray, images.gy, CV_32F, 0, 1, 3);
    // angle in radians [0, 2 pi)
    cv::cartToPolar(images.gx, images.gy, images.magnitude, images.angle);
  }
  return images;
}

void AppendHueSaturation(const cv::Mat& hsv, const cv::Rect& rect, std::vector<double>& f) {
  // Hue is circular: average it as a saturation-weighted unit vector, so that grey
  // pixels (undefined hue) do not pull it.
  double sat_sum = 0, hc = 0, hs = 0;
  const cv::Mat h = hsv(rect);
  for (int y = 0; y < h.rows; ++y) {
    const cv::Vec3b* row = h.ptr<cv::Vec3b>(y);
    for (int x = 0; x < h.cols; ++x) {
      const double s = row[x][1] / 255.0;
      const double a = row[x][0] * (2.0 * CV_PI / 256.0);
      sat_sum += s;
      hc += s * std::cos(a);
      hs += s * std::sin(a);
    }
  }
  const double n = rect.area();
  f.push_back(sat_sum / n);
  f.push_back(hc / n);
  f.push_back(hs / n);
}

void AppendGradientHistogram(const FeatureImages& images, const cv::Rect& rect, int bins,
                             std::vector<double>& f) {
  // Orientation modulo pi, weighted by magnitude, normalised by the window's area so that
  // flat windows (sky, road) give small values rather than a noisy uniform histogram.
  std::vector<double> hist(bins, 0.0);
  const cv::Mat m = images.magnitude(rect), a = images.angle(rect);
  for (int y = 0; y < m.rows; ++y) {
    const float* mr = m.ptr<float>(y);
    const float* ar = a.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) {
      double t = std::fmod(static_cast<double>(ar[x]), CV_PI);
      int bin = static_cast<int>(t / CV_PI * bins);
      bin = std::clamp(bin, 0, bins - 1);
      hist[bin] += mr[x];
    }
  }
  for (double v : hist) f.push_back(v / (rect.area() * 255.0));
}

// The feature vector of one window, in the order of FeatureOptions::Names.
void AppendWindowFeatures(const cv::Mat& image_bgr, const FeatureImages& images,
                          const cv::Rect& rect, const WindowGrid& grid,
                          const FeatureOptions& options, std::vector<double>& f) {
  const cv::Mat window = image_bgr(rect);
  cv::Scalar mean, stddev;
  cv::meanStdDev(window, mean, stddev);
  if (options.rgb_mean) {
    f.push_back(mean[2] / 255.0);
    f.push_back(mean[1] / 255.0);
    f.push_back(mean[0] / 255.0);
  }
  if (options.edge_density) {
    f.push_back(static_cast<double>(cv::countNonZero(images.edges(rect))) / rect.area());
  }
  if (options.color_spread) {
    f.push_back(stddev[2] / 255.0);
    f.push_back(stddev[1] / 255.0);
    f.push_back(stddev[0] / 255.0);
  }
  if (options.hue_saturation) AppendHueSaturation(images.hsv, rect, f);
  if (options.gradient_histogram) AppendGradientHistogram(images, rect, options.gradient_bins, f);
  if (options.vertical_position) {
    f.push_back((rect.y + 0.5 * rect.height) / grid.image_height);
  }
}

}  // namespace

std::vector<std::vector<double>> ComputeWindowFeatures(const cv::Mat& image_bgr,
                                                       const WindowGrid& grid,
                                                       const FeatureOptions& options) {
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3) {
    throw InputError("image must be a non-empty 8-bit colour image");
  }
  if (!grid.Fits(image_bgr.size())) {
    throw InputError("image of " + std::to_string(image_bgr.cols) + "x" +
                     std::to_string(image_bgr.rows) + " does not match the window grid " +
                     grid.ToString());
  }
  const FeatureImages images = FilterImage(image_bgr, options);
  const int dim = options.Dimension();
  std::vector<std::vector<double>> rows(grid.count());
  for (int w = 0; w < grid.count(); ++w) {
    const cv::Rect rect = grid.WindowRect(w);
    std::vector<double>& f = rows[w];
    f.reserve(dim);
    AppendWindowFeatures(image_bgr, images, rect, grid, options, f);
  }
  return rows;
}

FeatureScaling FeatureScaling::Fit(const std::vector<std::vector<double>>& rows) {
  if (rows.empty() || rows.front().empty()) {
    throw ComputationError("feature scaling needs at least one non-empty vector");
  }
  FeatureScaling s;
  s.lower = rows.front();
  s.upper = rows.front();
  for (const auto& r : rows) {
    if (r.size() != s.lower.size()) throw ComputationError("feature vectors differ in size");
    for (std::size_t i = 0; i < r.size(); ++i) {
      s.lower[i] = std::min(s.lower[i], r[i]);
      s.upper[i] = std::max(s.upper[i], r[i]);
    }
  }
  return s;
}

std::vector<double> FeatureScaling::Apply(const std::vector<double>& row) const {
  if (row.size() != lower.size()) {
    throw InputError("feature vector has " + std::to_string(row.size()) +
                     " values, the scaling expects " + std::to_string(lower.size()));
  }
  std::vector<double> out(row.size());
  for (std::size_t i = 0; i < row.size(); ++i) {
    const double range = upper[i] - lower[i];
    out[i] = range > 1e-12 ? -1.0 + 2.0 * (row[i] - lower[i]) / range : 0.0;
  }
  return out;
}

nlohmann::json FeatureScaling::ToJson() const {
  return {{"lower", lower}, {"upper", upper}, {"target_lower", -1.0}, {"target_upper", 1.0}};
}

FeatureScaling FeatureScaling::FromJson(const nlohmann::json& json, const std::string& file) {
  FeatureScaling s;
  for (const char* key : {"lower", "upper"}) {
    if (!json.is_object() || !json.contains(key) || !json[key].is_array()) {
      throw InputError(file, 0, std::string("scaling.") + key, "missing or not an array");
    }
    std::vector<double>& out = std::string(key) == "lower" ? s.lower : s.upper;
    for (std::size_t i = 0; i < json[key].size(); ++i) {
      if (!json[key][i].is_number()) {
        throw InputError(file, 0, std::string("scaling.") + key + "[" + std::to_string(i) + "]",
                         "not a number");
      }
      out.push_back(json[key][i].get<double>());
    }
  }
  if (s.lower.size() != s.upper.size() || s.lower.empty()) {
    throw InputError(file, 0, "scaling", "lower and upper must be non-empty and equally long");
  }
  return s;
}

}  // namespace viewseq

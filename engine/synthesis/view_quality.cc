#include "engine/synthesis/view_quality.h"

#include <array>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/object_class.h"

namespace viewseq {
namespace {

void CheckSame(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.empty() || b.empty() || a.size() != b.size() || a.type() != b.type()) {
    throw InputError(std::string(what) +
                     ": the two images must be non-empty with equal size and "
                     "type");
  }
}

cv::Mat GrayFloat(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  cv::Mat result;
  gray.convertTo(result, CV_32F);
  return result;
}

}  // namespace

double Psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  CheckSame(a, b, "PSNR");
  if (a.depth() != CV_8U) throw InputError("PSNR: images must be 8-bit");
  if (!mask.empty() && (mask.size() != a.size() || mask.type() != CV_8UC1)) {
    throw InputError("PSNR: the mask must be CV_8UC1 of the images' size");
  }
  double sum = 0;
  long long count = 0;
  const int channels = a.channels();
  for (int y = 0; y < a.rows; ++y) {
    const std::uint8_t* pa = a.ptr<std::uint8_t>(y);
    const std::uint8_t* pb = b.ptr<std::uint8_t>(y);
    const std::uint8_t* pm = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < a.cols; ++x) {
      if (pm && !pm[x]) continue;
      for (int c = 0; c < channels; ++c) {
        const double d = double(pa[x * channels + c]) - pb[x * channels + c];
        sum += d * d;
      }
      count += channels;
    }
  }
  if (count == 0) return 0.0;
  const double mse = sum / count;
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double Ssim(const cv::Mat& a, const cv::Mat& b) {
  CheckSame(a, b, "SSIM");
  const cv::Mat x = GrayFloat(a), y = GrayFloat(b);
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  const cv::Size window(11, 11);
  const double sigma = 1.5;
  cv::Mat mu_x, mu_y, xx, yy, xy;
  cv::GaussianBlur(x, mu_x, window, sigma);
  cv::GaussianBlur(y, mu_y, window, sigma);
  cv::GaussianBlur(x.mul(x), xx, window, sigma);
  cv::GaussianBlur(y.mul(y), yy, window, sigma);
  cv::GaussianBlur(x.mul(y), xy, window, sigma);
  const cv::Mat mu_x2 = mu_x.mul(mu_x), mu_y2 = mu_y.mul(mu_y), mu_xy = mu_x.mul(mu_y);
  const cv::Mat sigma_x2 = xx - mu_x2, sigma_y2 = yy - mu_y2, sigma_xy = xy - mu_xy;
  cv::Mat numerator = (2 * mu_xy + c1).mul(2 * sigma_xy + c2);
  cv::Mat denominator = (mu_x2 + mu_y2 + c1).mul(sigma_x2 + sigma_y2 + c2);
  cv::Mat map;
  cv::divide(numerator, denominator, map);
  return cv::mean(map)[0];
}

std::vector<int> WindowMajorityLabels(const cv::Mat& labels, int window_px) {
  if (labels.empty() || labels.type() != CV_8UC1) {
    throw InputError("window labels: the label image must be CV_8UC1");
  }
  if (window_px < 1) throw InputError("window labels: window size must be positive");
  std::vector<int> result;
  for (int y0 = 0; y0 < labels.rows; y0 += window_px) {
    for (int x0 = 0; x0 < labels.cols; x0 += window_px) {
      std::array<int, 256> histogram{};
      for (int y = y0; y < std::min(labels.rows, y0 + window_px); ++y) {
        const std::uint8_t* row = labels.ptr<std::uint8_t>(y);
        for (int x = x0; x < std::min(labels.cols, x0 + window_px); ++x) ++histogram[row[x]];
      }
      int best = static_cast<int>(ObjectClass::kVoid), best_count = 0;
      for (int c = 1; c < 256; ++c) {
        if (histogram[c] > best_count) {
          best_count = histogram[c];
          best = c;
        }
      }
      result.push_back(best);
    }
  }
  return result;
}

double WindowLabelAgreement(const cv::Mat& labels_a, const cv::Mat& labels_b, int window_px) {
  CheckSame(labels_a, labels_b, "label agreement");
  const std::vector<int> a = WindowMajorityLabels(labels_a, window_px);
  const std::vector<int> b = WindowMajorityLabels(labels_b, window_px);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  return a.empty() ? 0.0 : double(same) / a.size();
}

ViewQuality CompareViews(const cv::Mat& generated, const cv::Mat& actual,
                         const cv::Mat& generated_labels, const cv::Mat& actual_labels,
                         int window_px, int unfilled_pixels) {
  ViewQuality quality;
  quality.psnr_db = Psnr(generated, actual);
  quality.ssim = Ssim(generated, actual);
  if (!generated_labels.empty() && !actual_labels.empty()) {
    quality.label_agreement = WindowLabelAgreement(generated_labels, actual_labels, window_px);
  }
  quality.filled_fraction =
      1.0 - double(unfilled_pixels) / std::max(1, generated.rows * generated.cols);
  return quality;
}

nlohmann::json ViewQualityToJson(const ViewQuality& quality) {
  nlohmann::json json = {{"psnr_db", std::isfinite(quality.psnr_db) ? quality.psnr_db : 99.0},
                         {"ssim", quality.ssim},
                         {"filled_fraction", quality.filled_fraction}};
  json["label_agreement"] =
      quality.label_agreement >= 0 ? nlohmann::json(quality.label_agreement) : nlohmann::json();
  return json;
}

}  // namespace viewseq

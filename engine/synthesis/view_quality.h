#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace viewseq {

// Peak signal-to-noise ratio in dB of two images of equal size and type (8-bit, 1 or 3
// channels), over the pixels where `mask` (CV_8UC1, optional) is non-zero. Identical images
// give +inf. Throws InputError when sizes or types differ.
double Psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask = cv::Mat());

// Mean structural similarity (Wang et al. 2004: Gaussian window sigma 1.5, 11x11, K1 0.01,
// K2 0.03) of the grey-level images, in [-1, 1]. Colour images are converted to grey first.
double Ssim(const cv::Mat& a, const cv::Mat& b);

// The majority label (ObjectClass id, kVoid ignored unless the window is all void) of each
// window of `window_px` pixels, row-major over the window grid.
std::vector<int> WindowMajorityLabels(const cv::Mat& labels, int window_px);

// Fraction of windows whose majority labels agree between two label images (CV_8UC1,
// ObjectClass ids) of equal size. Throws InputError when sizes or types differ.
double WindowLabelAgreement(const cv::Mat& labels_a, const cv::Mat& labels_b, int window_px);

// All three figures of a generated view against the actual one.
struct ViewQuality {
  double psnr_db = 0;
  double ssim = 0;
  double label_agreement = -1;  // -1 when either label image is missing
  double filled_fraction = 1;   // share of pixels the method filled
};
ViewQuality CompareViews(const cv::Mat& generated, const cv::Mat& actual,
                         const cv::Mat& generated_labels, const cv::Mat& actual_labels,
                         int window_px, int unfilled_pixels = 0);
nlohmann::json ViewQualityToJson(const ViewQuality& quality);

}  // namespace viewseq

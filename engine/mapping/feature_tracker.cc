#include "engine/mapping/feature_tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"

namespace viewseq {

void TrackerOptions::Check() const {
  CheckOption(bucket_cols >= 1 && bucket_rows >= 1, "bucket_cols/bucket_rows",
              "must be at least 1");
  CheckOption(features_per_bucket >= 1, "features_per_bucket", "must be at least 1");
  CheckOption(max_features >= 8, "max_features", "must be at least 8");
  CheckOption(harris_k > 0 && harris_k < 0.25, "harris_k", "must be in (0, 0.25)");
  CheckOption(quality_level > 0 && quality_level < 1, "quality_level", "must be in (0, 1)");
  CheckOption(min_distance_px >= 1, "min_distance_px", "must be at least 1");
  CheckOption(block_size >= 3 && block_size % 2 == 1, "block_size", "must be odd and >= 3");
  CheckOption(lk_window_px >= 5 && lk_window_px % 2 == 1, "lk_window_px", "must be odd and >= 5");
  CheckOption(lk_levels >= 0 && lk_levels <= 6, "lk_levels", "must be in [0, 6]");
  CheckOption(forward_backward_px > 0, "forward_backward_px", "must be positive");
  CheckOption(pole_mask_deg >= 0 && pole_mask_deg < 80, "pole_mask_deg", "must be in [0, 80)");
  CheckOption(seam_pad_px >= 0, "seam_pad_px", "must not be negative");
}

FeatureTracker::FeatureTracker(const Camera& camera, const TrackerOptions& options)
    : camera_(camera), options_(options) {
  options_.Check();
  if (camera_.width() <= 0 || camera_.height() <= 0) {
    throw InputError("feature tracker: the camera has no image size");
  }
  // Detection mask: the poles of an equirectangular image carry the vehicle and the sky
  // straight up, and are stretched so much that corners there track badly.
  mask_ = cv::Mat(camera_.height(), camera_.width(), CV_8UC1, cv::Scalar(255));
  if (camera_.model() == CameraModel::kEquirectangular && options_.pole_mask_deg > 0) {
    const int rows = static_cast<int>(
        std::lround(options_.pole_mask_deg / 180.0 * static_cast<double>(camera_.height())));
    if (rows > 0) {
      mask_.rowRange(0, rows).setTo(0);
      mask_.rowRange(camera_.height() - rows, camera_.height()).setTo(0);
    }
  }
}

cv::Mat FeatureTracker::PadForTracking(const cv::Mat& gray) const {
  if (camera_.model() != CameraModel::kEquirectangular || options_.seam_pad_px == 0) return gray;
  // Columns wrapped around from the other side: a feature near the seam keeps its
  // neighbourhood, and one that crosses it is tracked into the padding and wrapped back.
  cv::Mat padded;
  const int pad = std::min(options_.seam_pad_px, gray.cols);
  cv::copyMakeBorder(gray, padded, 0, 0, pad, pad, cv::BORDER_WRAP);
  return padded;
}

namespace {

// Checks that the frame fits the camera and returns it as 8-bit grey (the image itself when it
// already has one channel).
cv::Mat ToGray(const cv::Mat& image, const Camera& camera) {
  if (image.empty() || image.cols != camera.width() || image.rows != camera.height()) {
    throw InputError("feature tracker: image of " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + " for a camera of " +
                     std::to_string(camera.width()) + "x" + std::to_string(camera.height()));
  }
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 1) {
    gray = image;
  } else {
    throw InputError("feature tracker: image must have 1 or 3 channels");
  }
  if (gray.depth() != CV_8U) throw InputError("feature tracker: image must be 8-bit");
  return gray;
}

// The previous features tracked into this frame and, from where they landed, back again.
struct ForthAndBack {
  std::vector<cv::Point2f> previous_points, tracked, back;
  std::vector<unsigned char> status, back_status;
};

ForthAndBack TrackForthAndBack(const std::vector<TrackedFeature>& features,
                               const std::vector<cv::Mat>& previous_pyramid,
                               const std::vector<cv::Mat>& pyramid, int pad, const cv::Size& window,
                               int levels) {
  ForthAndBack flow;
  flow.previous_points.reserve(features.size());
  for (const TrackedFeature& f : features) {
    flow.previous_points.emplace_back(static_cast<float>(f.pixel.x() + pad),
                                      static_cast<float>(f.pixel.y()));
  }
  std::vector<float> error;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(previous_pyramid, pyramid, flow.previous_points, flow.tracked,
                           flow.status, error, window, levels, criteria);
  flow.back = flow.previous_points;
  cv::calcOpticalFlowPyrLK(pyramid, previous_pyramid, flow.tracked, flow.back, flow.back_status,
                           error, window, levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  return flow;
}

// Where a tracked point lands in the image: the seam padding taken off and, on a panorama,
// wrapped back across the left/right seam. False when it left the image or fell on the mask.
bool LandInImage(const cv::Point2f& tracked, int pad, bool equirect, const Camera& camera,
                 const cv::Mat& mask, Eigen::Vector2d* pixel) {
  double u = tracked.x - pad;
  const double v = tracked.y;
  if (equirect) {
    const double w = camera.width();
    u = std::fmod(u + 0.5, w);
    if (u < 0) u += w;
    u -= 0.5;
  }
  if (!std::isfinite(u) || !std::isfinite(v)) return false;
  if (u < 0 || v < 0 || u > camera.width() - 1 || v > camera.height() - 1) return false;
  const int iu = std::clamp(static_cast<int>(std::lround(u)), 0, camera.width() - 1);
  const int iv = std::clamp(static_cast<int>(std::lround(v)), 0, camera.height() - 1);
  if (!mask.at<unsigned char>(iv, iu)) return false;
  *pixel = Eigen::Vector2d(u, v);
  return true;
}

// Keeps the tracks that pass the forward-backward check and land in the image, appending them
// to `next` with their previous index in `next_continued`; counts the forward-backward losses.
void KeepGoodTracks(const std::vector<TrackedFeature>& features, const ForthAndBack& flow,
                    const TrackerOptions& options, int pad, bool equirect, const Camera& camera,
                    const cv::Mat& mask, std::vector<TrackedFeature>* next,
                    std::vector<int>* next_continued, int* rejected_fb) {
  const double fb2 = options.forward_backward_px * options.forward_backward_px;
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (!flow.status[i]) continue;
    if (!flow.back_status[i]) {
      ++*rejected_fb;
      continue;
    }
    const double dx = flow.back[i].x - flow.previous_points[i].x;
    const double dy = flow.back[i].y - flow.previous_points[i].y;
    if (dx * dx + dy * dy > fb2) {
      ++*rejected_fb;
      continue;
    }
    Eigen::Vector2d pixel;
    if (!LandInImage(flow.tracked[i], pad, equirect, camera, mask, &pixel)) continue;
    TrackedFeature f = features[i];
    f.pixel = pixel;
    ++f.length;
    next->push_back(f);
    next_continued->push_back(static_cast<int>(i));
  }
}

}  // namespace

const std::vector<TrackedFeature>& FeatureTracker::Track(const cv::Mat& image,
                                                         std::vector<int>* continued) {
  const cv::Mat gray = ToGray(image, camera_);

  const bool equirect = camera_.model() == CameraModel::kEquirectangular;
  const int pad = equirect ? std::min(options_.seam_pad_px, gray.cols) : 0;
  const cv::Mat padded = PadForTracking(gray);
  const cv::Size window(options_.lk_window_px, options_.lk_window_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(padded, pyramid, window, options_.lk_levels, true);

  std::vector<TrackedFeature> next;
  std::vector<int> next_continued;
  last_rejected_fb_ = 0;
  if (!features_.empty() && !previous_pyramid_.empty()) {
    const ForthAndBack flow =
        TrackForthAndBack(features_, previous_pyramid_, pyramid, pad, window, options_.lk_levels);
    KeepGoodTracks(features_, flow, options_, pad, equirect, camera_, mask_, &next, &next_continued,
                   &last_rejected_fb_);
  }
  features_ = std::move(next);
  const std::size_t kept = features_.size();
  Detect(gray);
  next_continued.resize(features_.size(), -1);
  (void)kept;
  if (continued) *continued = std::move(next_continued);
  previous_pyramid_ = std::move(pyramid);
  ++frame_;
  return features_;
}

void FeatureTracker::Detect(const cv::Mat& gray) {
  const int w = camera_.width();
  const int h = camera_.height();
  const int cols = options_.bucket_cols;
  const int rows = options_.bucket_rows;
  std::vector<int> counts(static_cast<std::size_t>(cols * rows), 0);
  cv::Mat mask = mask_.clone();
  const int radius = std::max(1, static_cast<int>(std::lround(options_.min_distance_px)));
  for (const TrackedFeature& f : features_) {
    const int cx = std::clamp(static_cast<int>(f.pixel.x() * cols / w), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(f.pixel.y() * rows / h), 0, rows - 1);
    ++counts[static_cast<std::size_t>(cy * cols + cx)];
    cv::circle(mask,
               cv::Point(static_cast<int>(std::lround(f.pixel.x())),
                         static_cast<int>(std::lround(f.pixel.y()))),
               radius, cv::Scalar(0), -1);
  }
  // Refill only cells that have lost a quarter of their features: detection is the costly
  // part, and tracks that continue are the ones that get triangulated.
  const int refill_below = std::max(1, options_.features_per_bucket * 3 / 4);
  const int border = camera_.model() == CameraModel::kPinhole ? options_.lk_window_px / 2 : 0;
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < cols; ++cx) {
      if (static_cast<int>(features_.size()) >= options_.max_features) return;
      const int have = counts[static_cast<std::size_t>(cy * cols + cx)];
      if (have >= refill_below) continue;
      int x0 = cx * w / cols, x1 = (cx + 1) * w / cols;
      int y0 = cy * h / rows, y1 = (cy + 1) * h / rows;
      x0 = std::max(x0, border);
      y0 = std::max(y0, border);
      x1 = std::min(x1, w - border);
      y1 = std::min(y1, h - border);
      if (x1 - x0 < options_.block_size + 2 || y1 - y0 < options_.block_size + 2) continue;
      const cv::Rect cell(x0, y0, x1 - x0, y1 - y0);
      const cv::Mat cell_mask = mask(cell);
      if (cv::countNonZero(cell_mask) == 0) continue;
      std::vector<cv::Point2f> corners;
      const int want = std::min(options_.features_per_bucket - have,
                                options_.max_features - static_cast<int>(features_.size()));
      if (want <= 0) continue;
      cv::goodFeaturesToTrack(gray(cell), corners, want, options_.quality_level,
                              options_.min_distance_px, cell_mask, options_.block_size, true,
                              options_.harris_k);
      // Sub-pixel refinement needs room for its 3x3 search window (OpenCV asserts on cells
      // smaller than 2 * 3 + 5 pixels, as in thumbnail-sized panoramas).
      constexpr int kMinRefineCell = 2 * 3 + 5;
      if (!corners.empty() && cell.width >= kMinRefineCell && cell.height >= kMinRefineCell) {
        cv::cornerSubPix(
            gray(cell), corners, cv::Size(3, 3), cv::Size(-1, -1),
            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.03));
      }
      for (const cv::Point2f& c : corners) {
        TrackedFeature f;
        f.id = next_id_++;
        f.pixel = Eigen::Vector2d(c.x + x0, c.y + y0);
        f.first_frame = frame_;
        f.length = 1;
        features_.push_back(f);
      }
    }
  }
}

}  // namespace viewseq

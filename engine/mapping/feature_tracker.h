#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"

namespace viewseq {

// Options of the feature tracker: Harris corners detected per grid cell (buckets) so that they
// spread over the image, pyramidal Lucas-Kanade between consecutive frames, a forward-backward
// check, and re-detection in cells that have lost their features.
struct TrackerOptions {
  int bucket_cols = 16;  // detection grid over the image
  int bucket_rows = 8;
  int features_per_bucket = 24;  // corners kept per cell after detection
  int max_features = 4000;       // total tracked features kept at most
  double harris_k = 0.04;        // Harris detector free parameter
  double quality_level = 0.005;  // relative to the strongest corner of the cell
  double min_distance_px = 6;    // between corners
  int block_size = 5;            // Harris window
  // Lucas-Kanade window edge. Small: a window that straddles a depth edge, or a ground patch
  // whose perspective changes from frame to frame, drifts and the track then describes a
  // point that does not exist (campus route, true poses: median point error 1.7 % with 9 px,
  // 2.6 % with 15, 6.5 % with 31).
  int lk_window_px = 9;
  int lk_levels = 3;                 // pyramid levels above the base
  double forward_backward_px = 0.5;  // max distance after tracking forth and back
  // Equirectangular only: rows within this latitude of a pole are masked (the vehicle, the
  // sky straight up, and the strong stretching there).
  double pole_mask_deg = 45;
  // Equirectangular only: columns wrapped onto each side so tracks cross the left/right seam.
  int seam_pad_px = 48;

  void Check() const;
};

// One tracked feature in the current frame.
struct TrackedFeature {
  std::int64_t id = 0;    // unique over the sequence
  Eigen::Vector2d pixel;  // in the current frame (wrapped into the image)
  int first_frame = 0;    // frame (call count) where the track started
  int length = 1;         // frames observed consecutively, including the current one
};

// Tracks corners through an image sequence, one frame per call. Not thread-safe; one
// instance per sequence.
class FeatureTracker {
 public:
  FeatureTracker(const Camera& camera, const TrackerOptions& options);

  // Tracks the features of the previous frame into `image` (CV_8UC3 BGR or CV_8UC1 of the
  // camera's size), drops lost ones, detects new corners where cells are short of features,
  // and returns the features of this frame. `continued` receives, for each returned feature,
  // its index in the previous call's result, or -1 for a new detection. Throws InputError
  // when the image size differs from the camera's.
  const std::vector<TrackedFeature>& Track(const cv::Mat& image, std::vector<int>* continued);

  const std::vector<TrackedFeature>& features() const { return features_; }
  int frame_count() const { return frame_; }
  // Features lost in the last call by the forward-backward check (for the report).
  int last_rejected_forward_backward() const { return last_rejected_fb_; }

 private:
  cv::Mat PadForTracking(const cv::Mat& gray) const;
  void Detect(const cv::Mat& gray);

  Camera camera_;
  TrackerOptions options_;
  cv::Mat mask_;
  cv::Mat previous_padded_;
  std::vector<cv::Mat> previous_pyramid_;
  std::vector<TrackedFeature> features_;
  std::int64_t next_id_ = 0;
  int frame_ = 0;
  int last_rejected_fb_ = 0;
};

}  // namespace viewseq

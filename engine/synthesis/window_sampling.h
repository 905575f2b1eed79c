#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq::synthesis_detail {

// Used by the synthesizers of this module (not part of the public API).

// True when a keyframe camera is sampled by the homography alone (pinhole, no distortion):
// the virtual view is the keyframe itself.
bool IsPlainPinhole(const Camera& camera);

// A virtual pinhole view of `source` looking along `direction_in_source` (any length): for a
// plain pinhole source the source itself (identity, K); otherwise a camera rotated towards
// the direction with the source's angular resolution (equirectangular: width / 2 pi pixels
// per radian; distorted pinhole: its own K and no rotation).
void VirtualViewOf(const Camera& source, const Eigen::Vector3d& direction_in_source,
                   Eigen::Matrix3d* source_from_virtual, Eigen::Matrix3d* virtual_K);

// Sampling positions (source pixels) of every pixel of record.rect, row-major; NaN where the
// source cannot see the ray. Plain pinhole sources: the homography per pixel. Other sources:
// exact positions on a grid of `grid_px` inside the window, bilinear in between (the
// equirectangular longitude is unwrapped across the seam, so u may lie outside [0, width)).
void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            std::vector<Eigen::Vector2f>* positions);

// Warps one window: samples `source_image` (CV_8UC3, bilinear) and, when both are non-empty,
// `source_labels` (CV_8UC1, nearest) at `positions` into `image` / `labels` (full view
// size). Pixels outside the source get `unfilled_gray` (labels kVoid). Returns their count.
int SampleWindow(const cv::Rect& rect, const std::vector<Eigen::Vector2f>& positions,
                 const Camera& source, const cv::Mat& source_image, const cv::Mat& source_labels,
                 int unfilled_gray, cv::Mat* image, cv::Mat* labels);

// The windows of a view: rectangles of `window_px` tiling the image row-major.
std::vector<cv::Rect> WindowGrid(int width, int height, int window_px);

}  // namespace viewseq::synthesis_detail

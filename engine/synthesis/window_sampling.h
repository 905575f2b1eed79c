#pragma once

#include <cstdint>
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

// Buffers of ComputeSamplePositions, reused from window to window.
struct WindowScratch {
  std::vector<Eigen::Vector2f> positions;  // the result
  std::vector<Eigen::Vector2d> grid;
  std::vector<char> valid;
  std::vector<int> nx, ny;
};

// Sampling positions (source pixels) of every pixel of record.rect, row-major; NaN where the
// source cannot see the ray. Plain pinhole sources: the homography per pixel. Other sources:
// exact positions on a grid of `grid_px` inside the window, bilinear in between (float; the
// equirectangular longitude is unwrapped across the seam, so u may lie outside [0, width)).
// A grid cell whose nodes are not all valid, or (kPlaneOnGround) not all mapped by the same
// homography, is computed exactly per pixel. The result is in scratch->positions.
void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            WindowScratch* scratch);
// The same into a vector of its own (records, tests).
void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            std::vector<Eigen::Vector2f>* positions);

// Warps the windows of one view at the positions ComputeSamplePositions gives (the same code
// makes them): samples the source image (CV_8UC3) bilinearly with cv::remap from a
// fixed-point map (1/32 px, as cv::convertMaps makes it; equirectangular sources wrap around
// in u) and, when both are non-empty, the source labels (CV_8UC1) at the nearest pixel (from
// half a pixel on the higher one) into `image` / `labels` (full view size). Pixels outside
// the source (no position, v outside [-0.5, h - 0.5], for other sources also u outside
// [-0.5, w - 0.5]) get `unfilled_gray` (labels kVoid).
//
// Windows next to each other in a row with the same source image are sampled by one
// cv::remap call: the colour image of a window is complete only after Flush() (or a window
// that does not continue the run); labels are written at once. One warper per view and
// thread; buffers are reused, so a view allocates only while they grow.
class ViewWarper {
 public:
  ViewWarper(int unfilled_gray, cv::Mat* image, cv::Mat* labels);
  // Maps one window; returns the number of its pixels outside the source.
  int Warp(const WindowRecord& record, const Camera& source, int grid_px,
           const cv::Mat& source_image, const cv::Mat& source_labels);
  // Samples the pending run of windows.
  void Flush();
  // The pixels of record.rect (row-major) that Warp leaves unfilled: (*outside)[i] = 1 where
  // the source does not see pixel i. Returns their number. Flushes the pending run first.
  int OutsidePixels(const WindowRecord& record, const Camera& source, int grid_px,
                    const cv::Mat& source_image, std::vector<char>* outside);
  // Samples as Warp does, but only the pixels of record.rect whose entry of `wanted`
  // (row-major over the window) is set and that the source sees (second sources): writes them
  // at once, clears their entries and returns their number; other pixels stay as they are.
  // Flushes the pending run first.
  int WarpMasked(const WindowRecord& record, const Camera& source, int grid_px,
                 const cv::Mat& source_image, const cv::Mat& source_labels,
                 std::vector<char>* wanted);

 private:
  // Buffers for a band of `width` x `height` entries.
  void StartBand(int width, int height, bool with_labels);
  // Maps one window into the band buffers from entry `offset` of their first row; returns the
  // number of its pixels outside the source.
  int MapWindow(const WindowRecord& record, const Camera& source, int grid_px,
                const cv::Mat& source_image, bool with_labels, int offset);

  int unfilled_gray_;
  cv::Mat* image_;
  cv::Mat* labels_;
  WindowScratch scratch_;
  // The pending run: its rectangle in the view, source, and the map of its band (rows of
  // band_width_ entries from run_.x).
  cv::Rect run_;
  cv::Mat run_source_;
  bool run_equirect_ = false;
  int run_outside_ = 0;
  int band_width_ = 0;
  std::vector<std::int32_t> xy_;  // x | y << 16 (CV_16SC2)
  std::vector<std::uint16_t> fraction_;
  std::vector<std::uint8_t> outside_;
  std::vector<Eigen::Vector2f> label_uv_;
  cv::Mat window_image_;  // WarpMasked's samples
};

// The windows of a view: rectangles of `window_px` tiling the image row-major.
std::vector<cv::Rect> WindowGrid(int width, int height, int window_px);

}  // namespace viewseq::synthesis_detail

#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"

namespace viewseq {

// Maps for cv::remap that sample a source camera's image for every pixel of a destination
// camera sharing the same centre: destination pixel -> bearing in the destination camera ->
// rotated into the source camera by `src_from_dst` -> source pixel. Pixels whose ray the
// source cannot see (behind a pinhole source) get -1 coordinates (left as border).
// For an equirectangular source, the x map is unwrapped across the seam by adding one
// column of wrap-around padding (see RemapThroughCameras), so bilinear sampling is seamless.
struct RemapMaps {
  cv::Mat map_x;                    // CV_32FC1, destination size
  cv::Mat map_y;                    // CV_32FC1
  bool wraps_horizontally = false;  // source is equirectangular: sample a padded copy
};

// Computes the maps (the expensive part; reuse them for every image of the same geometry).
RemapMaps ComputeRemapMaps(const Camera& src_camera, const Camera& dst_camera,
                           const Eigen::Matrix3d& src_from_dst);

// Warps `src` (any cv::remap type, size of src_camera) with precomputed maps, bilinear,
// and returns an image of the destination camera's size. `border` fills pixels the source
// does not see. `interpolation` is cv::INTER_LINEAR (default) or cv::INTER_NEAREST (labels).
cv::Mat ApplyRemapMaps(const cv::Mat& src, const RemapMaps& maps,
                       const cv::Scalar& border = cv::Scalar::all(0),
                       int interpolation = 1 /* cv::INTER_LINEAR */);

// One-shot: ComputeRemapMaps + ApplyRemapMaps. Throws InputError when `src` does not have the
// source camera's size.
cv::Mat RemapThroughCameras(const cv::Mat& src, const Camera& src_camera, const Camera& dst_camera,
                            const Eigen::Matrix3d& src_from_dst,
                            const cv::Scalar& border = cv::Scalar::all(0),
                            int interpolation = 1 /* cv::INTER_LINEAR */);

// A perspective (pinhole) view of an equirectangular image: `pinhole` is the virtual camera,
// `equirect_from_virtual` its orientation in the equirectangular camera frame (e.g. from
// VirtualViewRotation). Handles the seam and the poles.
cv::Mat ExtractPerspective(const cv::Mat& equirect_image, const Camera& equirect_camera,
                           const Camera& pinhole, const Eigen::Matrix3d& equirect_from_virtual);

// The rotation cam_equirect_from_virtual of a virtual camera turned by `yaw_rad` about the
// equirectangular camera's y axis (positive towards +x, i.e. to the right in the image) and
// then pitched by `pitch_rad` (positive up).
Eigen::Matrix3d VirtualViewRotation(double yaw_rad, double pitch_rad = 0.0);

}  // namespace viewseq

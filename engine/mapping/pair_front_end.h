#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/mapping/relative_pose.h"

namespace viewseq {

// SIFT features of one image and the unit bearing of each keypoint in the camera frame.
struct ImageFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  std::vector<Eigen::Vector3d> bearings;
};

// Keypoint `index_a` of one image matched to keypoint `index_b` of another.
struct FeatureMatch {
  int index_a = 0;
  int index_b = 0;
};

// Options of the two-view front end on photographs: mutual nearest-neighbour matching with a
// ratio test, five-point RANSAC on bearing vectors, then a robust minimisation of the Sampson
// error on the inliers. The defaults were chosen on the four Strecha scenes together
// (docs/modules/mapping.md).
struct PairFrontEndOptions {
  double ratio_test = 0.7;           // Lowe's ratio on the two nearest neighbours
  bool mutual = true;                // keep a match only when each keypoint is the other's nearest
  double ransac_threshold_px = 0.5;  // inlier threshold, converted to an angle by the camera
  int ransac_iterations = 2000;
  int min_inliers = 30;          // fewer: no pose
  double refine_scale_px = 0.3;  // scale of the Cauchy loss of the final refinement
  int refine_iterations = 30;    // Levenberg-Marquardt steps at most
  std::uint64_t seed = 12345;    // RANSAC is deterministic for a given seed

  void Check() const;
};

// Angle in degrees that one pixel spans at the image centre.
double DegreesPerPixel(const Camera& camera);

// SIFT on a grayscale image (`max_features` strongest at most), each keypoint unprojected
// through `camera`.
ImageFeatures DetectSiftFeatures(const cv::Mat& gray, const Camera& camera, int max_features);

// Exact (brute-force L2) nearest-neighbour matches from `a` to `b` that pass the ratio test and,
// with `mutual`, whose keypoint in `b` has the one in `a` as its nearest neighbour too.
std::vector<FeatureMatch> MatchFeatures(const ImageFeatures& a, const ImageFeatures& b,
                                        double ratio_test, bool mutual);

// The relative pose of image b from image a (`cam2_from_cam1` maps points of a's frame to b's,
// unit translation) from the matches; `camera` sets the pixel-to-angle scale of the thresholds.
// The result's inliers index `matches`. Returns nullopt with fewer than `min_inliers` inliers.
// Throws OptionsError on bad options.
std::optional<RelativePoseResult> EstimatePairPose(const ImageFeatures& a, const ImageFeatures& b,
                                                   const std::vector<FeatureMatch>& matches,
                                                   const Camera& camera,
                                                   const PairFrontEndOptions& options);

}  // namespace viewseq

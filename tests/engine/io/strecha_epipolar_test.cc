// Real data: the ground-truth cameras of a Strecha scene, read through the dataset reader, must
// explain feature matches between neighbouring photographs to well under a pixel.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset_io.h"

namespace viewseq {
namespace {

// Fundamental matrix x2^T F x1 = 0 from the poses and intrinsics.
Eigen::Matrix3d FundamentalFromPoses(const Camera& camera1, const Rigid3d& world_from_cam1,
                                     const Camera& camera2, const Rigid3d& world_from_cam2) {
  const Rigid3d cam2_from_cam1 = world_from_cam2.Inverse() * world_from_cam1;
  const Eigen::Matrix3d essential =
      Skew(cam2_from_cam1.translation) * cam2_from_cam1.RotationMatrix();
  return camera2.K().inverse().transpose() * essential * camera1.K().inverse();
}

// Symmetric point-to-epipolar-line distance in pixels.
double EpipolarDistance(const Eigen::Matrix3d& F, const Eigen::Vector2d& x1,
                        const Eigen::Vector2d& x2) {
  const Eigen::Vector3d line2 = F * x1.homogeneous();
  const Eigen::Vector3d line1 = F.transpose() * x2.homogeneous();
  const double residual = x2.homogeneous().dot(line2);
  return 0.5 * (std::abs(residual) / line2.head<2>().norm() +
                std::abs(residual) / line1.head<2>().norm());
}

struct PairResult {
  int matches = 0;
  double median_px = 0;
  double median_swapped_px = 0;  // with R read the wrong way round (a negative control)
};

PairResult MatchPair(const Dataset& dataset, int i, int j, const cv::Ptr<cv::SIFT>& sift) {
  std::vector<cv::KeyPoint> keypoints[2];
  cv::Mat descriptors[2];
  const int frames[2] = {i, j};
  for (int k = 0; k < 2; ++k) {
    const cv::Mat image =
        cv::imread(dataset.frames[frames[k]].image_path.string(), cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(image.empty());
    sift->detectAndCompute(image, cv::noArray(), keypoints[k], descriptors[k]);
  }
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(descriptors[0], descriptors[1], knn, 2);
  const Rigid3d& pose1 = *dataset.frames[i].world_from_cam_truth;
  const Rigid3d& pose2 = *dataset.frames[j].world_from_cam_truth;
  const Eigen::Matrix3d F =
      FundamentalFromPoses(dataset.CameraOf(i), pose1, dataset.CameraOf(j), pose2);
  const Rigid3d swapped1(pose1.rotation.conjugate(), pose1.translation);
  const Rigid3d swapped2(pose2.rotation.conjugate(), pose2.translation);
  const Eigen::Matrix3d F_swapped =
      FundamentalFromPoses(dataset.CameraOf(i), swapped1, dataset.CameraOf(j), swapped2);
  std::vector<double> distances, swapped;
  for (const auto& pair : knn) {
    // Lowe's ratio test only: the ground truth plays no part in choosing the matches.
    if (pair.size() < 2 || pair[0].distance > 0.75f * pair[1].distance) continue;
    const cv::Point2f a = keypoints[0][pair[0].queryIdx].pt, b = keypoints[1][pair[0].trainIdx].pt;
    const Eigen::Vector2d x1(a.x, a.y), x2(b.x, b.y);
    distances.push_back(EpipolarDistance(F, x1, x2));
    swapped.push_back(EpipolarDistance(F_swapped, x1, x2));
  }
  PairResult result;
  result.matches = static_cast<int>(distances.size());
  if (distances.empty()) return result;
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  std::nth_element(swapped.begin(), swapped.begin() + swapped.size() / 2, swapped.end());
  result.median_px = distances[distances.size() / 2];
  result.median_swapped_px = swapped[swapped.size() / 2];
  return result;
}

TEST(StrechaRealData, FountainMatchesLieOnGroundTruthEpipolarLines) {
  const Dataset dataset =
      ReadDataset(std::filesystem::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha/fountain-P11");
  ASSERT_EQ(dataset.frames.size(), 11u);
  ASSERT_TRUE(dataset.HasGroundTruth());
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create(2000);
  // Three neighbouring pairs spread over the arc keep the test short.
  for (int i : {0, 5, 9}) {
    const PairResult result = MatchPair(dataset, i, i + 1, sift);
    RecordProperty("pair_" + std::to_string(i) + "_median_px", std::to_string(result.median_px));
    std::printf(
        "fountain-P11 %d-%d: %d matches, median epipolar distance %.3f px "
        "(R transposed: %.1f px)\n",
        i, i + 1, result.matches, result.median_px, result.median_swapped_px);
    EXPECT_GT(result.matches, 200);
    EXPECT_LT(result.median_px, 1.0);
    EXPECT_GT(result.median_swapped_px, 5.0);
  }
}

}  // namespace
}  // namespace viewseq

#include "engine/geometry/image_warp.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/geometry/homography.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

// A smooth colour field over the sphere of directions, so that bilinear sampling of an image of
// it reproduces it closely everywhere (also across the seam and at the poles).
cv::Vec3f FieldColor(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = direction.normalized();
  return cv::Vec3f(static_cast<float>(128 + 100 * d.x()), static_cast<float>(128 + 100 * d.y()),
                   static_cast<float>(128 + 100 * d.z()));
}

cv::Mat RenderField(const Camera& camera) {
  cv::Mat image(camera.height(), camera.width(), CV_32FC3);
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      image.at<cv::Vec3f>(y, x) = FieldColor(camera.Unproject(Eigen::Vector2d(x, y)));
    }
  }
  return image;
}

// Largest difference between a warped image of the field and the field seen by the virtual
// camera with orientation src_from_dst.
double MaxFieldError(const cv::Mat& warped, const Camera& dst,
                     const Eigen::Matrix3d& src_from_dst) {
  double worst = 0;
  for (int y = 0; y < dst.height(); ++y) {
    for (int x = 0; x < dst.width(); ++x) {
      const cv::Vec3f expected = FieldColor(src_from_dst * dst.Unproject(Eigen::Vector2d(x, y)));
      const cv::Vec3f got = warped.at<cv::Vec3f>(y, x);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(expected[c] - got[c])));
    }
  }
  return worst;
}

TEST(ImageWarp, PerspectiveFromEquirectMatchesTheScene) {
  const Camera equirect = Camera::Equirectangular(720, 360);
  const cv::Mat panorama = RenderField(equirect);
  const Camera pinhole = Camera::PinholeFromHfov(160, 120, 90);
  // One pixel of the panorama is 0.5 degree; the field changes by 100 * 0.0087 = 0.87 levels per
  // pixel, and bilinear interpolation of a smooth field errs by a small fraction of that.
  for (double yaw_deg : {0.0, 45.0, 90.0, -135.0}) {
    for (double pitch_deg : {0.0, 30.0, -60.0}) {
      const Eigen::Matrix3d rotation = VirtualViewRotation(DegToRad(yaw_deg), DegToRad(pitch_deg));
      const cv::Mat view = ExtractPerspective(panorama, equirect, pinhole, rotation);
      ASSERT_EQ(view.size(), cv::Size(160, 120));
      EXPECT_LT(MaxFieldError(view, pinhole, rotation), 0.1) << yaw_deg << " " << pitch_deg;
    }
  }
}

TEST(ImageWarp, SeamAndPolesAreSeamless) {
  const Camera equirect = Camera::Equirectangular(720, 360);
  const cv::Mat panorama = RenderField(equirect);
  const Camera pinhole = Camera::PinholeFromHfov(200, 200, 100);
  // Looking backwards: the view straddles the seam at longitude +-180 degrees.
  const Eigen::Matrix3d back = VirtualViewRotation(kPi);
  EXPECT_LT(MaxFieldError(ExtractPerspective(panorama, equirect, pinhole, back), pinhole, back),
            0.1);
  // Straight up and straight down: the views contain the poles.
  for (double pitch : {kPi / 2, -kPi / 2}) {
    const Eigen::Matrix3d rotation = VirtualViewRotation(0.3, pitch);
    const cv::Mat view = ExtractPerspective(panorama, equirect, pinhole, rotation);
    // Near a pole one panorama pixel spans a tiny angle in longitude, so the error stays small;
    // the pole rows themselves are interpolated with the row across the pole.
    EXPECT_LT(MaxFieldError(view, pinhole, rotation), 0.5) << pitch;
  }
}

TEST(ImageWarp, VirtualViewRotationConventions) {
  // Yaw +90 degrees looks along the equirect camera's +x; pitch +90 looks up (-y).
  EXPECT_LT(
      (VirtualViewRotation(kPi / 2) * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(),
      1e-12);
  EXPECT_LT((VirtualViewRotation(0, kPi / 2) * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitY())
                .norm(),
            1e-12);
}

TEST(ImageWarp, PinholeToPinholeMatchesTheRotationHomography) {
  const Camera src = Camera::PinholeFromHfov(320, 240, 80);
  const Camera dst = Camera::PinholeFromHfov(200, 150, 50);
  const Eigen::Matrix3d src_from_dst =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1, 0.1).normalized()).matrix();
  const RemapMaps maps = ComputeRemapMaps(src, dst, src_from_dst);
  EXPECT_FALSE(maps.wraps_horizontally);
  const Eigen::Matrix3d H = RotationHomography(dst.K(), src.K(), src_from_dst);
  for (int y = 0; y < dst.height(); y += 7) {
    for (int x = 0; x < dst.width(); x += 7) {
      const Eigen::Vector2d expected = *ApplyHomography(H, Eigen::Vector2d(x, y));
      EXPECT_NEAR(maps.map_x.at<float>(y, x), expected.x(), 1e-3);
      EXPECT_NEAR(maps.map_y.at<float>(y, x), expected.y(), 1e-3);
    }
  }
  // Warping an 8-bit image works and pixels the source cannot see get the border value.
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));
  const Eigen::Matrix3d away = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()).matrix();
  const cv::Mat unseen = RemapThroughCameras(image, src, dst, away, cv::Scalar(1, 2, 3));
  EXPECT_EQ(unseen.at<cv::Vec3b>(75, 100), cv::Vec3b(1, 2, 3));
  const cv::Mat seen = RemapThroughCameras(image, src, dst, src_from_dst);
  EXPECT_EQ(seen.at<cv::Vec3b>(75, 100), cv::Vec3b(10, 20, 30));
  EXPECT_THROW(RemapThroughCameras(cv::Mat(10, 10, CV_8UC3), src, dst, src_from_dst), InputError);
}

}  // namespace
}  // namespace viewseq

#include "engine/geometry/homography.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/core/rng.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

Rigid3d RandomPose(Rng& rng, double max_angle_rad, double max_translation) {
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
  const Eigen::AngleAxisd rotation(max_angle_rad * uniform(rng), axis.normalized());
  return Rigid3d(Eigen::Quaterniond(rotation),
                 max_translation * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
}

// Points on the plane n^T X = d in camera 1, projected into both cameras, are related by H.
TEST(Homography, PlaneInducedTransferEqualsPlanePointTransfer) {
  Rng rng = MakeRng(DefaultSeed(), 11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Camera camera1 = Camera::Pinhole(640, 480, 520, 515, 322, 241);
  const Camera camera2 = Camera::Pinhole(800, 600, 610, 600, 398, 305);
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3d cam2_from_cam1 = RandomPose(rng, 0.3, 2.0);
    Eigen::Vector3d normal(0.3 * uniform(rng), 0.3 * uniform(rng), 1.0);
    normal.normalize();
    const double distance = 5.0 + 3.0 * uniform(rng);
    const Eigen::Matrix3d H =
        PlaneInducedHomography(camera1.K(), camera2.K(), cam2_from_cam1, normal, distance);
    for (int i = 0; i < 40; ++i) {
      const Eigen::Vector2d pixel1(320 + 300 * uniform(rng), 240 + 220 * uniform(rng));
      const Eigen::Vector3d ray = camera1.Unproject(pixel1);
      const Eigen::Vector3d point_in_cam1 = ray * (distance / normal.dot(ray));
      ASSERT_NEAR(normal.dot(point_in_cam1), distance, 1e-9);
      const auto expected = camera2.Project(cam2_from_cam1 * point_in_cam1);
      if (!expected) continue;
      const auto transferred = ApplyHomography(H, pixel1, true);
      ASSERT_TRUE(transferred.has_value());
      EXPECT_LT((*transferred - *expected).norm(), 1e-8);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Homography, RotationHomographyTransfersAnyDepth) {
  Rng rng = MakeRng(DefaultSeed(), 12);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Camera camera1 = Camera::PinholeFromHfov(640, 480, 70);
  const Camera camera2 = Camera::PinholeFromHfov(320, 240, 50);
  const Rigid3d rotation_only(RandomPose(rng, 0.2, 0).rotation, Eigen::Vector3d::Zero());
  const Eigen::Matrix3d H =
      RotationHomography(camera1.K(), camera2.K(), rotation_only.RotationMatrix());
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d pixel1(320 + 300 * uniform(rng), 240 + 220 * uniform(rng));
    const double depth = 0.5 + 100 * std::abs(uniform(rng));
    const auto expected = camera2.Project(rotation_only * (depth * camera1.Unproject(pixel1)));
    if (!expected) continue;
    EXPECT_LT((*ApplyHomography(H, pixel1) - *expected).norm(), 1e-8);
  }
  // A plane infinitely far away gives the rotation homography.
  const Rigid3d moving(rotation_only.rotation, Eigen::Vector3d(0.5, 0.1, 0.2));
  const Eigen::Matrix3d far =
      PlaneInducedHomography(camera1.K(), camera2.K(), moving, Eigen::Vector3d::UnitZ(), 1e9);
  EXPECT_LT((NormalizeHomography(far) - NormalizeHomography(H)).norm(), 1e-6);
}

TEST(Homography, PointsAtInfinityAreRefused) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  H(2, 0) = 1.0;  // w = x + 1
  EXPECT_FALSE(ApplyHomography(H, Eigen::Vector2d(-1, 5)).has_value());
  EXPECT_FALSE(ApplyHomography(H, Eigen::Vector2d(-2, 5), true).has_value());
  EXPECT_TRUE(ApplyHomography(H, Eigen::Vector2d(-2, 5), false).has_value());
}

}  // namespace
}  // namespace viewseq

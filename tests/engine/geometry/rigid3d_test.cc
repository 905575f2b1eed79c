#include "engine/geometry/rigid3d.h"

#include <gtest/gtest.h>

namespace viewseq {
namespace {

TEST(Rigid3d, AQuaternionWithHugeCoefficientsKeepsItsDirection) {
  // Issue 18, defect 6: a pose quaternion of "1e200 1e200 0 0" overflowed the norm and
  // silently became another rotation. Its direction is a half turn about (x + y) / sqrt 2.
  const Rigid3d huge(Eigen::Quaterniond(0, 1e200, 1e200, 0), Eigen::Vector3d(1, 2, 3));
  const Eigen::Quaterniond expected(0, std::sqrt(0.5), std::sqrt(0.5), 0);
  EXPECT_TRUE(huge.IsFinite());
  EXPECT_NEAR(std::abs(huge.rotation.dot(expected)), 1.0, 1e-12);
  EXPECT_TRUE((huge * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));
  // Tiny coefficients (underflow of the squared norm) likewise.
  const Rigid3d tiny(Eigen::Quaterniond(1e-200, 0, 0, 1e-200), Eigen::Vector3d::Zero());
  EXPECT_NEAR(tiny.rotation.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(tiny.rotation.z()), std::sqrt(0.5), 1e-12);
  // A zero quaternion is no rotation at all.
  EXPECT_FALSE(Rigid3d(Eigen::Quaterniond(0, 0, 0, 0), Eigen::Vector3d::Zero()).IsFinite());
}

}  // namespace
}  // namespace viewseq

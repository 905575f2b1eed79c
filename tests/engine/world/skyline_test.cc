#include "engine/world/skyline.h"

#include <gtest/gtest.h>

namespace viewseq {
namespace {

// A box 10 m east of the origin (x 10..12, y -1..1) whose top is 5 m above it: a rising ray
// towards it clears it only when steeper than 5 / 10.
TEST(Skyline, ARisingRayClearsABoxOnlyAboveItsSlope) {
  const Skyline skyline(Eigen::Vector3d(0, 0, 1), {{{10, -1, 0}, {12, 1, 6}}});
  EXPECT_TRUE(skyline.Clears(Eigen::Vector3d(1, 0, 0.51)));
  EXPECT_FALSE(skyline.Clears(Eigen::Vector3d(1, 0, 0.49)));
  EXPECT_FALSE(skyline.Clears(Eigen::Vector3d(1, 0.09, 0.49)));  // towards its corner
  EXPECT_TRUE(skyline.Clears(Eigen::Vector3d(1, 0.5, 0.01)));    // beside it
  EXPECT_TRUE(skyline.Clears(Eigen::Vector3d(-1, 0, 0.01)));     // behind the origin
  EXPECT_FALSE(skyline.Clears(Eigen::Vector3d(-1, 0, -0.01)));   // falling rays never
}

TEST(Skyline, BoxesAcrossTheBackwardDirectionAndOverTheOrigin) {
  // West of the origin, across the direction where the pseudo-angle wraps (-x is 2, and
  // +x, where 4 meets 0, is covered by the second box).
  const Skyline west(Eigen::Vector3d(0, 0, 0), {{{-12, -1, 0}, {-10, 1, 5}}});
  EXPECT_FALSE(west.Clears(Eigen::Vector3d(-1, 0, 0.4)));
  EXPECT_TRUE(west.Clears(Eigen::Vector3d(-1, 0, 0.6)));
  const Skyline east(Eigen::Vector3d(0, 0, 0), {{{10, -1, 0}, {12, 1, 5}}});
  EXPECT_FALSE(east.Clears(Eigen::Vector3d(1, -0.05, 0.4)));
  EXPECT_FALSE(east.Clears(Eigen::Vector3d(1, 0.05, 0.4)));
  // Standing under a crown's bounding box: nothing is cleared.
  const Skyline under(Eigen::Vector3d(0, 0, 1), {{{-2, -2, 3}, {2, 2, 6}}});
  EXPECT_FALSE(under.Clears(Eigen::Vector3d(0, 0.1, 1)));
  EXPECT_FALSE(under.Clears(Eigen::Vector3d(1, 0, 10)));
}

}  // namespace
}  // namespace viewseq

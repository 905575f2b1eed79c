#include "engine/world/shadow_reach.h"

#include <gtest/gtest.h>

namespace viewseq {
namespace {

// A 20 x 5 grid of 2 m cells with one 10 m prim in cell (10, 2) and the sun rising along +x
// at 45 degrees: a ray from the ground reaches 10 m after 10 m (5 cells).
TEST(ShadowReach, CountsTheTopsAheadOfACellTowardsTheSunOnly) {
  ShadowGrid grid;
  grid.nx = 20;
  grid.ny = 5;
  grid.cell_m = 2;
  grid.cell_tops.assign(100, 0.0);
  grid.cell_tops[2 * 20 + 10] = 10;
  const Eigen::Vector3d sun = Eigen::Vector3d(1, 0, 1).normalized();
  const std::vector<double> reach = ShadowReachTops(grid, sun, 10.01);
  auto at = [&](int i, int j) { return reach[static_cast<std::size_t>(j) * 20 + i]; };
  // Before the prim (towards -x) and within the reach: the prim counts, also from the
  // neighbouring rows (a start point may lie off the cell's centre line).
  for (int i = 4; i <= 11; ++i) {
    EXPECT_EQ(at(i, 2), 10) << i;
    EXPECT_EQ(at(i, 1), 10) << i;
    EXPECT_EQ(at(i, 3), 10) << i;
  }
  // Two rows away, far before it, and behind it (the sun is the other way): nothing.
  EXPECT_EQ(at(8, 0), 0);
  EXPECT_EQ(at(8, 4), 0);
  EXPECT_EQ(at(0, 2), 0);
  EXPECT_EQ(at(13, 2), 0);
}

TEST(ShadowReach, ASunOnTheHorizonGivesTheTallestTopEverywhere) {
  ShadowGrid grid;
  grid.nx = 3;
  grid.ny = 3;
  grid.cell_tops.assign(9, 1.0);
  const std::vector<double> reach = ShadowReachTops(grid, Eigen::Vector3d(1, 0, 0), 7.5);
  for (double top : reach) EXPECT_EQ(top, 7.5);
}

}  // namespace
}  // namespace viewseq

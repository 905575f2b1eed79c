#include "engine/synthesis/view_coverage.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace viewseq {
namespace {

// A small synthetic map laid out like the campus: an acquisition road along y = 0
// (x in [-30, 30], camera 1.6 m high), a building north of it (y in [6, 16]) of which the
// road saw only the south facade, a facade 40 m south across an open square, and the ground
// near the road.
constexpr double kCameraHeight = 1.6;

Map RoadMap() {
  Map map;
  for (double x = -30; x <= 30; x += 0.5) {
    Keyframe k;
    k.id = static_cast<int>(map.keyframes.size());
    k.camera = Camera::Equirectangular(64, 32);
    k.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(x, 0, kCameraHeight), 0);
    map.keyframes.push_back(k);
  }
  auto add = [&](double x, double y, double z) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(x, y, z);
    map.points.push_back(p);
  };
  for (double x = -20; x <= 20; x += 0.5) {
    for (double z = 0.25; z <= 8; z += 0.5) add(x, 6, z);
  }
  for (double x = -40; x <= 40; x += 0.7) {
    for (double z = 0.35; z <= 10; z += 0.7) add(x, -40, z);
  }
  for (double x = -30; x <= 30; x += 1) {
    for (double y = -5; y <= 4; y += 1) add(x, y, 0);
  }
  return map;
}

class ViewCoverageTest : public ::testing::Test {
 protected:
  Map map_ = RoadMap();
  ViewSynthesizer synthesizer_{map_};
  ViewCoveragePredictor predictor_{synthesizer_};
};

TEST_F(ViewCoverageTest, ScoreFallsWithDistanceFromTheKeyframes) {
  EXPECT_NEAR(predictor_.height_m(), kCameraHeight, 1e-9);
  // The study's bands, into the square. Measured: 0.433, 0.403, 0.313, 0.231, 0.188, 0.093
  // (relative to the road 1, 0.93, 0.72, 0.53, 0.43, 0.21; the study's product on the campus:
  // 1, 0.95, 0.80, 0.58, 0.50, 0.36).
  std::vector<double> scores;
  for (double offset : {0.0, 3.0, 6.0, 10.0, 20.0, 30.0}) {
    scores.push_back(predictor_.At({0, -offset}).score);
  }
  EXPECT_GT(scores[0], 0.4);
  for (std::size_t i = 1; i < scores.size(); ++i) {
    EXPECT_LT(scores[i], scores[i - 1] - 0.02) << "band " << i;
  }
  EXPECT_LT(scores[3], 0.65 * scores[0]);
  EXPECT_LT(scores[5], 0.3 * scores[0]);
  // Windows with points do not fall as much: the square's far facade stays in view.
  EXPECT_GT(predictor_.At({0, -30}).point_share, 0.25);
}

TEST_F(ViewCoverageTest, ScoreIsLowInsideAndBehindTheBuilding) {
  const double on_road = predictor_.At({0, 0}).score;
  const ViewCoverageSample inside = predictor_.At({0, 11});
  const ViewCoverageSample behind = predictor_.At({0, 20});
  // The facade the road saw is in view, but only from its back.
  EXPECT_GT(inside.point_share, 0.2);
  EXPECT_LT(inside.score, 0.1 * on_road);
  EXPECT_LT(behind.score, 0.1 * on_road);
  EXPECT_EQ(inside.sources_in_sight, 0);
}

TEST_F(ViewCoverageTest, GridCoversTheKeyframesAndAgreesWithAt) {
  CoverageGridOptions options;
  options.cell_m = 5;
  options.margin_m = 10;
  const ViewCoverageGrid grid = ComputeViewCoverageGrid(predictor_, options);
  ASSERT_FALSE(grid.empty());
  EXPECT_EQ(grid.cols, 16);  // 80 m / 5 m
  EXPECT_EQ(grid.rows, 4);   // 20 m / 5 m
  const Eigen::Vector2d cell = grid.origin + Eigen::Vector2d(7, 2) * grid.cell_m;
  EXPECT_FLOAT_EQ(static_cast<float>(grid.ScoreAt(cell)),
                  static_cast<float>(predictor_.At(cell).score));
  EXPECT_TRUE(std::isnan(grid.ScoreAt({0, 100})));
}

TEST_F(ViewCoverageTest, GapsAreWhereARouteLeavesTheCoveredArea) {
  CoverageGridOptions options;
  options.cell_m = 2;
  options.margin_m = 14;
  const ViewCoverageGrid grid = ComputeViewCoverageGrid(predictor_, options);
  // Along the road, then north through the building and off the grid.
  const std::vector<Eigen::Vector2d> route = {{-10, 0}, {0, 0}, {0, 30}};
  const std::vector<CoverageGap> gaps = FindCoverageGaps(grid, route, 0.2);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].begin.x(), 0, 1e-9);
  EXPECT_GT(gaps[0].begin.y(), 2);
  EXPECT_LT(gaps[0].begin.y(), 7);
  EXPECT_NEAR(gaps[0].end.y(), 30, 1e-9);
  EXPECT_TRUE(std::isnan(gaps[0].lowest_score));
  EXPECT_TRUE(FindCoverageGaps(grid, {{-10, 0}, {10, 0}}, 0.2).empty());
}

TEST(ViewCoverageOptions, BadFieldsAreNamed) {
  ViewCoverageOptions options;
  options.max_angle_deg = 5;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const OptionsError& e) {
    EXPECT_NE(std::string(e.what()).find("good_angle_deg"), std::string::npos);
  }
  CoverageGridOptions grid;
  grid.cell_m = 0;
  EXPECT_THROW(grid.Check(), OptionsError);
}

}  // namespace
}  // namespace viewseq

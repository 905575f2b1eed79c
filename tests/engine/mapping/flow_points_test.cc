// Flow points: dense optical flow between keyframe pairs, triangulated at the map's poses.
#include "engine/mapping/flow_points.h"

#include <filesystem>

#include "simulated_run.h"
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/mapping/map_evaluation.h"
#include "engine/mapping/visual_odometry.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

TEST(FlowPoints, DensifyTheMapWithPointsOnTheTrueSurfaces) {
  const fs::path dir = fs::temp_directory_path() / ("viewseq_flow_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  testing::SimulatedRunOptions run;
  run.frames = 16;
  const Dataset dataset = testing::WriteSimulatedRun(dir / "dataset", run);
  MappingOptions mapping;
  mapping.flow_points = false;
  MappingReport tracked;
  Map map = BuildMapFromSequence(dataset, mapping, Progress(), &tracked);
  const std::size_t tracked_points = map.points.size();
  EXPECT_TRUE(tracked.flow_points.is_null());

  FlowPointOptions options;
  options.pair_every = 2;
  const FlowPointReport report = AddFlowPoints(options, &map, Progress());
  EXPECT_GT(report.pairs, 4);
  EXPECT_EQ(report.candidates, report.round_trip_failed + report.parallax_failed +
                                   report.distance_failed + report.ray_error_failed +
                                   report.points_added);
  EXPECT_EQ(map.points.size(), tracked_points + static_cast<std::size_t>(report.points_added));
  // More points than the tracker gave, and as accurate as its points within a margin.
  EXPECT_GT(report.points_added, static_cast<int>(tracked_points));
  Map flow_only = map;
  flow_only.points.erase(flow_only.points.begin(),
                         flow_only.points.begin() + static_cast<long>(tracked_points));
  MappingReport evaluated;
  EvaluateMapPointsAgainstDepth(flow_only, dataset, &evaluated);
  ASSERT_TRUE(evaluated.point_error_median_percent.has_value());
  ASSERT_TRUE(tracked.point_error_median_percent.has_value());
  std::printf("flow points %d (tracked %zu): median error %.2f %% (tracked %.2f %%)\n",
              report.points_added, tracked_points, *evaluated.point_error_median_percent,
              *tracked.point_error_median_percent);
  EXPECT_LT(*evaluated.point_error_median_percent, 2 * *tracked.point_error_median_percent + 1.0);

  // Mapping adds them by default (with its own pair spacing) and reports them apart.
  MappingReport with_flow;
  const Map densified = BuildMapFromSequence(dataset, MappingOptions(), Progress(), &with_flow);
  ASSERT_FALSE(with_flow.flow_points.is_null());
  const int added = with_flow.flow_points["points_added"].get<int>();
  EXPECT_GT(added, 0);
  EXPECT_EQ(densified.points.size(), tracked_points + static_cast<std::size_t>(added));
  EXPECT_EQ(with_flow.points, static_cast<int>(densified.points.size()));

  FlowPointOptions bad;
  bad.grid_step_deg = 0;
  EXPECT_THROW(AddFlowPoints(bad, &map, Progress()), OptionsError);
  Map missing = map;
  missing.keyframes[0].image_path = dir / "no_such_image.png";
  EXPECT_THROW(AddFlowPoints(options, &missing, Progress()), IoError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace viewseq

#include "engine/route/route.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/route/placement.h"

namespace viewseq {
namespace {

// The paper's test route: three legs joined by two turns.
Route TwoTurnRoute() {
  Route route;
  route.name = "paper";
  route.vertices = {{0, 0}, {30, 0}, {30, 30}, {0, 30}};
  return route;
}

TEST(Placement, PaperTwelveLocationsOnTenPositions) {
  const std::vector<Location> locations = PlaceLocations(TwoTurnRoute(), PlacementOptions());
  ASSERT_EQ(locations.size(), 12u);
  EXPECT_EQ(locations.back().position_index, 9);
  int turn_locations = 0;
  for (std::size_t i = 0; i < locations.size(); ++i) {
    const Location& l = locations[i];
    if (l.id.size() == 4) ++turn_locations;
    EXPECT_NEAR(l.arc_length_m, 10.0 * l.position_index, 1e-9) << l.id;
    EXPECT_NEAR(l.world_from_cam.translation.z(), 1.2, 1e-12);
    // The camera looks along its heading.
    const Eigen::Vector3d forward = l.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(forward.x(), std::cos(l.heading_rad), 1e-9) << l.id;
    EXPECT_NEAR(forward.y(), std::sin(l.heading_rad), 1e-9) << l.id;
  }
  EXPECT_EQ(turn_locations, 4);
  EXPECT_EQ(locations[3].id, "P03a");
  EXPECT_EQ(locations[4].id, "P03b");
  EXPECT_NEAR(locations[3].heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(locations[4].heading_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(locations[7].id, "P06a");
  EXPECT_EQ(locations[8].id, "P06b");
  EXPECT_NEAR(std::abs(locations[8].heading_rad), M_PI, 1e-12);
  EXPECT_EQ(locations[11].id, "P09");
  EXPECT_NEAR(locations[11].position.x(), 0.0, 1e-9);
  EXPECT_NEAR(locations[11].position.y(), 30.0, 1e-9);
}

TEST(Placement, ARouteThatWouldGetMillionsOfLocationsIsRefusedBeforePlacing) {
  // Issue 18, defect 3: a 1e7 m route, or --spacing 1e-9, made a million locations and
  // gigabytes. The count is estimated first and capped.
  Route long_route;
  long_route.name = "far";
  long_route.vertices = {{0, 0}, {1e7, 0}};
  try {
    PlaceLocations(long_route, PlacementOptions());
    ADD_FAILURE() << "a million locations were placed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("route 'far'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than 10000"), std::string::npos) << e.what();
  }
  PlacementOptions tiny;
  tiny.spacing_m = 1e-9;
  EXPECT_THROW(PlaceLocations(TwoTurnRoute(), tiny), InputError);
  // The paper's route at a fine but sane spacing is still placed.
  PlacementOptions fine;
  fine.spacing_m = 0.1;
  EXPECT_GT(PlaceLocations(TwoTurnRoute(), fine).size(), 800u);
}

TEST(Placement, TrainingViewpointsAreCentredAndSpaced) {
  const Route route = TwoTurnRoute();
  const PlacementOptions options;
  const std::vector<Location> locations = PlaceLocations(route, options);
  const Location& l = locations[4];  // P03b, facing +y
  const std::vector<Rigid3d> poses = TrainingViewpoints(route, l, options);
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_NEAR((poses[2].translation - l.world_from_cam.translation).norm(), 0, 1e-12);
  for (int k = 1; k < 5; ++k) {
    const Eigen::Vector3d step = poses[k].translation - poses[k - 1].translation;
    EXPECT_NEAR(step.norm(), 0.3, 1e-12);
    EXPECT_NEAR(step.y(), 0.3, 1e-12);
    EXPECT_LT(RotationAngleBetween(poses[k].rotation, l.world_from_cam.rotation), 1e-9);
  }
}

TEST(Route, JsonRoundTripAndFiles) {
  const Route route = TwoTurnRoute();
  const Route back = RouteFromJson(RouteToJson(route), "mem");
  EXPECT_EQ(back.name, route.name);
  ASSERT_EQ(back.vertices.size(), route.vertices.size());
  for (std::size_t i = 0; i < route.vertices.size(); ++i) {
    EXPECT_EQ(back.vertices[i], route.vertices[i]);
  }
  const auto path = std::filesystem::temp_directory_path() / "viewseq_route_test.json";
  WriteRoute(path, route);
  EXPECT_EQ(ReadRoute(path).vertices.size(), 4u);
  std::filesystem::remove(path);
}

TEST(Route, BadInputIsRefusedOrWarned) {
  // Non-finite numbers are refused, naming the field.
  nlohmann::json json = RouteToJson(TwoTurnRoute());
  json["vertices"][2][1] = "nan";
  try {
    RouteFromJson(json, "r.json");
    FAIL() << "accepted a string coordinate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vertices[2][1]");
    EXPECT_EQ(e.file(), "r.json");
  }
  Route bad = TwoTurnRoute();
  bad.vertices[1].x() = std::nan("");
  EXPECT_THROW(PlaceLocations(bad, PlacementOptions()), InputError);
  // Zero-length segments are warned about and dropped.
  Route repeated = TwoTurnRoute();
  repeated.vertices.insert(repeated.vertices.begin() + 1, repeated.vertices[1]);
  EXPECT_EQ(ValidateRoute(repeated).size(), 1u);
  EXPECT_EQ(PlaceLocations(repeated, PlacementOptions()).size(), 12u);
  // One point: a warning, and placement refuses with a clear error.
  Route single;
  single.vertices = {{1, 2}, {1, 2}};
  EXPECT_FALSE(ValidateRoute(single).empty());
  EXPECT_THROW(PlaceLocations(single, PlacementOptions()), InputError);
  PlacementOptions zero;
  zero.spacing_m = 0;
  EXPECT_THROW(PlaceLocations(TwoTurnRoute(), zero), OptionsError);
}

}  // namespace
}  // namespace viewseq

#include "engine/world/scene.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/world/condition.h"

namespace viewseq {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("viewseq_world_" + std::to_string(::getpid()) + "_" + name);
}

TEST(Campus, HasTheObjectsTheIssueAsksFor) {
  const Scene scene = BuildCampusScene(1);
  EXPECT_GE(scene.buildings.size(), 8u);
  EXPECT_GE(scene.trees.size(), 40u);
  EXPECT_GE(scene.props.size(), 10u);
  for (const auto& b : scene.buildings) {
    EXPECT_GE(b.height_m, 8.0) << b.name;
    EXPECT_LE(b.height_m, 25.0) << b.name;
  }
  EXPECT_NEAR(scene.max_xy.x() - scene.min_xy.x(), 150.0, 1e-9);
  EXPECT_NEAR(scene.max_xy.y() - scene.min_xy.y(), 150.0, 1e-9);
}

TEST(Campus, RoutesHaveTheirLengthsAndSeparation) {
  const Scene scene = BuildCampusScene(1);
  const auto acquisition = SceneRoute(scene, "acquisition");
  const auto test = SceneRoute(scene, "test");
  EXPECT_NEAR(PolylineLength(acquisition), 150.0, 10.0);
  EXPECT_NEAR(PolylineLength(test), 90.0, 1e-9);  // ten positions 10 m apart
  EXPECT_EQ(test.size(), 4u);                     // two turns
  // Most of the test route is at least 8 m from the acquisition route.
  int far = 0, total = 0;
  for (double s = 0; s <= 90.0; s += 1.0, ++total) {
    double left = s;
    Eigen::Vector2d p = test.back();
    for (std::size_t i = 1; i < test.size(); ++i) {
      const double length = (test[i] - test[i - 1]).norm();
      if (left <= length) {
        p = test[i - 1] + left / length * (test[i] - test[i - 1]);
        break;
      }
      left -= length;
    }
    far += DistanceToPolyline(p, acquisition) >= 8.0;
  }
  EXPECT_GE(far, 0.9 * total);
}

TEST(Campus, NoTreeOrBuildingStandsOnARoute) {
  const Scene scene = BuildCampusScene(1);
  for (const auto& [name, route] : scene.routes) {
    for (const auto& t : scene.trees) {
      EXPECT_GT(DistanceToPolyline(t.trunk_xy, route), t.crown_radii.x()) << name;
    }
    for (const auto& b : scene.buildings) {
      for (double f = 0; f <= 1.0; f += 0.01) {
        for (std::size_t i = 1; i < route.size(); ++i) {
          const Eigen::Vector2d p = route[i - 1] + f * (route[i] - route[i - 1]);
          const bool inside = p.x() > b.min_xy.x() && p.x() < b.max_xy.x() &&
                              p.y() > b.min_xy.y() && p.y() < b.max_xy.y();
          EXPECT_FALSE(inside) << name << " crosses " << b.name;
        }
      }
    }
  }
}

TEST(Campus, SeedChangesTreesNotLayout) {
  const Scene a = BuildCampusScene(1), b = BuildCampusScene(2);
  EXPECT_EQ(SceneToJson(a), SceneToJson(BuildCampusScene(1)));
  EXPECT_NE(SceneToJson(a)["trees"], SceneToJson(b)["trees"]);
  EXPECT_EQ(SceneToJson(a)["routes"], SceneToJson(b)["routes"]);
  ASSERT_EQ(a.buildings.size(), b.buildings.size());
  EXPECT_EQ(a.buildings[0].min_xy, b.buildings[0].min_xy);
}

TEST(SceneJson, RoundTripsThroughAFile) {
  const Scene scene = BuildCampusScene(3);
  const auto path = TempPath("scene.json");
  SaveSceneJson(scene, path);
  const Scene loaded = ResolveWorld(path.string());
  EXPECT_EQ(SceneToJson(loaded), SceneToJson(scene));
  std::filesystem::remove(path);
}

TEST(SceneJson, MalformedFieldIsNamed) {
  nlohmann::json json = SceneToJson(BuildCampusScene(1));
  json["buildings"][3]["height_m"] = -2;
  try {
    SceneFromJson(json, "edited.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("edited.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("buildings[3].height_m"), std::string::npos) << e.what();
  }
  json = SceneToJson(BuildCampusScene(1));
  json["trees"][0].erase("crown_center");
  EXPECT_THROW(SceneFromJson(json, "x.json"), InputError);
  json = SceneToJson(BuildCampusScene(1));
  json["props"][0]["kind"] = "statue";
  EXPECT_THROW(SceneFromJson(json, "x.json"), InputError);
  json = SceneToJson(BuildCampusScene(1));
  json["routes"]["test"] = nlohmann::json::array({nlohmann::json::array({1, 2})});
  EXPECT_THROW(SceneFromJson(json, "x.json"), InputError);
  json = SceneToJson(BuildCampusScene(1));
  json["version"] = 99;
  EXPECT_THROW(SceneFromJson(json, "x.json"), InputError);
}

TEST(SceneJson, SyntaxErrorNamesTheFileAndLine) {
  const auto path = TempPath("broken.json");
  {
    std::ofstream out(path);
    out << "{\n  \"format\": \"viewseq-scene\",\n  \"version\": 1,\n  oops\n}\n";
  }
  try {
    LoadSceneJson(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos);
    EXPECT_EQ(e.line(), 4) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(ResolveWorld, UnknownNamesThrowInputError) {
  EXPECT_THROW(ResolveWorld("atlantis"), InputError);
  EXPECT_THROW(ResolveWorld("/nonexistent/scene.json"), InputError);
  const Scene scene = ResolveWorld("campus");
  EXPECT_THROW(SceneRoute(scene, "nowhere"), InputError);
  EXPECT_THROW(ConditionPreset("sunset"), InputError);
  for (const auto& name : ConditionPresetNames()) EXPECT_NO_THROW(ConditionPreset(name).Check());
}

}  // namespace
}  // namespace viewseq

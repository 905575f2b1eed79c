// `viewseq route place`: locations on a route; `viewseq route export`: a world's named route.
#include <cstdio>

#include "app/cli/command.h"
#include "app/cli/settings_arguments.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/json_util.h"
#include "engine/io/output_guard.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#if VIEWSEQ_HAS_WORLD
#include "engine/world/scene.h"
#endif

namespace viewseq::cli {
namespace {

int RunRoutePlace(const Args& args) {
  const std::string out = args.Require("out");
  RefuseOutputOverInputs({out, "--out"}, {{args.Require("route"), "--route"}});
  const Route route = ReadRoute(args.Require("route"));
  for (const std::string& warning : ValidateRoute(route)) LogWarning(warning);
  const PlacementOptions options = SettingsFromArgs(args).placement;
  const std::vector<Location> locations = PlaceLocations(route, options);
  nlohmann::json json = LocationsToJson(route, options, locations);
  if (args.Has("with-training")) {
    for (std::size_t i = 0; i < locations.size(); ++i) {
      nlohmann::json poses = nlohmann::json::array();
      for (const Rigid3d& p : TrainingViewpoints(route, locations[i], options)) {
        poses.push_back({p.translation.x(), p.translation.y(), p.translation.z(), p.rotation.x(),
                         p.rotation.y(), p.rotation.z(), p.rotation.w()});
      }
      json["locations"][i]["training_poses"] = poses;
    }
  }
  WriteJsonFileAtomically(out, json);
  int positions = locations.empty() ? 0 : locations.back().position_index + 1;
  std::printf("%zu locations on %d positions along '%s' (%.1f m) -> %s\n", locations.size(),
              positions, route.name.c_str(), route.Length(), out.c_str());
  return 0;
}

const CommandRegistrar kPlace({
    "route place",
    "place locations (viewpoints) along a route at a regular spacing",
    "",
    {
        {"route", "R.json", "route file (docs/formats.md, Route JSON)", ""},
        {"spacing", "M", "distance between positions along a segment", "10"},
        {"turn-threshold", "DEG", "heading change that makes a vertex a turn (two locations)",
         "20"},
        {"training-views", "N", "training viewpoints per location", "5"},
        {"training-spacing", "M", "spacing of the training viewpoints", "0.3"},
        {"with-training", "", "also write each location's training poses", ""},
        {"out", "locations.json", "output (docs/formats.md, Locations JSON)", ""},
    },
    RunRoutePlace,
});

#if VIEWSEQ_HAS_WORLD
int RunRouteExport(const Args& args) {
  const std::string world = args.GetOr("world", "campus");
  const std::string out = args.Require("out");
  if (world != "campus") RefuseOutputOverInputs({out, "--out"}, {{world, "--world"}});
  const Scene scene = ParseOptionValue(args, "world", "campus", ResolveWorld);
  Route route;
  route.name = args.GetOr("name", "test");
  route.vertices = ParseOptionValue(
      args, "name", "test", [&](const std::string& name) { return SceneRoute(scene, name); });
  route.camera_height_m = args.GetDouble("camera-height", route.camera_height_m);
  if (!(route.camera_height_m > 0 && route.camera_height_m <= 10)) {
    throw UsageError("--camera-height " + *args.Get("camera-height") +
                     ": must be in (0, 10] m (above the ground)");
  }
  WriteRoute(out, route);
  std::printf("route '%s' of world '%s' (%zu vertices, %.1f m) -> %s\n", route.name.c_str(),
              scene.name.c_str(), route.vertices.size(), route.Length(), out.c_str());
  return 0;
}

const CommandRegistrar kExport({
    "route export",
    "write a world's named route (e.g. the campus test route) as a route file",
    "",
    {
        {"world", "NAME|FILE", "built-in world or scene .json", "campus"},
        {"name", "NAME", "route name in the world (acquisition, test)", "test"},
        {"camera-height", "M", "camera height of the route's viewpoints", "1.2"},
        {"out", "R.json", "route file", ""},
    },
    RunRouteExport,
});
#endif

}  // namespace
}  // namespace viewseq::cli

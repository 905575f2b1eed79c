// `viewseq generate`: the views of every location of a route, their records and, against an
// actual world, the quality table.
#include <cstdio>
#include <sstream>

#include "app/cli/command.h"
#include "app/cli/settings_arguments.h"
#include "app/cli/synthesis_arguments.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "engine/synthesis/route_views.h"
#if VIEWSEQ_HAS_WORLD
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#endif

namespace viewseq::cli {
namespace {

int RunGenerate(const Args& args) {
  const Map map = LoadMap(args.Require("map"));
  const std::string out = args.Require("out");
  std::vector<NamedPath> inputs = SynthesisInputs(args, map);
  inputs.push_back({args.Require("route"), "--route"});
  if (auto world = args.Get("actual-world"); world && *world != "campus") {
    inputs.push_back({*world, "--actual-world"});
  }
  RefuseOutputOverInputs({out, "--out"}, inputs);
  RefuseReplacingForeignFolder({out, "--out"}, OutputFolderKind::kViews, args.Has("force"));
  const Route route = ReadRoute(args.Require("route"));
  RouteViewsOptions options;
  const std::string methods = args.GetOr("method", "proposed,scaling");
  options.proposed = options.scaling = false;
  std::stringstream list(methods);
  for (std::string m; std::getline(list, m, ',');) {
    if (m == "proposed") {
      options.proposed = true;
    } else if (m == "scaling") {
      options.scaling = true;
    } else {
      throw UsageError("--method: unknown method '" + m + "' (proposed, scaling)");
    }
  }
  options.training_views = args.Has("training");
  const PipelineSettings settings = SettingsFromArgs(args);
  options.placement = settings.placement;
  options.threads = static_cast<int>(args.GetInt("threads", 0));
  for (const std::string& w : CheckRouteAgainstMap(route, map)) LogWarning(w);
  const std::vector<Location> locations = PlaceLocations(route, options.placement);

  const Camera camera = ViewCameraFromArgs(args, settings);
  const std::shared_ptr<KeyframeImages> images = KeyframeImagesFromArgs(args, map);
  SynthesisOptions synthesis = ViewSynthesisOptions(settings);
  ScalingOptions scaling_options = ViewScalingOptions(settings);
  synthesis.camera = scaling_options.camera = camera;
  const ViewSynthesizer proposed(map, images, synthesis);
  const ScalingSynthesizer scaling(map, images, scaling_options);

  ActualViewFunction actual;
#if VIEWSEQ_HAS_WORLD
  std::unique_ptr<Renderer> renderer;
  Condition condition;
  if (auto world = args.Get("actual-world")) {
    renderer = std::make_unique<Renderer>(ParseOptionValue(args, "actual-world", "", ResolveWorld));
    condition = ParseOptionValue(args, "condition", "acquisition", ConditionPreset);
    actual = [&](const Rigid3d& pose, const Camera& cam) {
      RenderOptions render;
      render.threads = 1;  // locations already run in parallel
      const RenderResult r = renderer->Render(cam, pose, condition, render);
      return ActualView{r.color, r.labels};
    };
  }
#else
  if (args.Has("actual-world")) throw UsageError("--actual-world: built without engine/world");
#endif
  const RouteViewsResult result = GenerateRouteViews(proposed, &scaling, route, locations, options,
                                                     out, actual, MakeTerminalProgress());
  FinishTerminalProgress();
  std::printf("%zu locations of '%s' -> %s\n", locations.size(), route.name.c_str(), out.c_str());
  if (actual) {
    std::printf("%-6s %8s %8s %8s %8s %8s\n", "id", "dist_m", "ssim_p", "ssim_s", "label_p",
                "label_s");
    for (const LocationViewResult& r : result.locations) {
      std::printf("%-6s %8.1f %8.3f %8.3f %8.3f %8.3f\n", r.location.id.c_str(),
                  r.distance_to_acquisition_m, r.proposed ? r.proposed->ssim : -1,
                  r.scaling ? r.scaling->ssim : -1, r.proposed ? r.proposed->label_agreement : -1,
                  r.scaling ? r.scaling->label_agreement : -1);
    }
  }
  return 0;
}

const CommandRegistrar kRegistrar({
    "generate",
    "generate the views of every location of a route (proposed and scaling)",
    "",
    WithSynthesisRuleOptions({
        {"map", "MAP", "map folder", ""},
        {"route", "R.json", "route file", ""},
        {"out", "VIEWS", "output folder (docs/formats.md, Generated views folder)", ""},
        {"force", "", "replace an existing --out that is not a views folder", ""},
        {"method", "LIST", "proposed, scaling or both", "proposed,scaling"},
        {"camera", "SPEC", "camera of the generated views",
         "the settings' views, pinhole:320x240:hfov=80"},
        {"window", "PX", "window edge", "the settings' views, 20"},
        {"min-points", "N", "points a window needs for a plane (fewer: as without points)", "1"},
        {"spacing", "M", "location spacing along the route", "10"},
        {"nominal-depth", "M", "scene depth of the scaling formula", "20"},
        {"training", "", "also generate the five training viewpoints per location", ""},
        {"dataset", "DIR", "dataset of the map (for its label images)", ""},
        {"actual-world", "NAME|FILE", "render actual views from this world and compare", ""},
        {"condition", "NAME", "condition of the actual views", "acquisition"},
        {"threads", "N", "worker threads (0 = all cores)", "0"},
    }),
    RunGenerate,
});

}  // namespace
}  // namespace viewseq::cli

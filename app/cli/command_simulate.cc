// `viewseq simulate`: drive a route of a world and write a synthetic dataset folder.
#include <cstdio>
#include <string>
#include <utility>

#include "app/cli/command.h"
#include "engine/core/rng.h"
#include "engine/io/output_guard.h"
#include "engine/world/renderer.h"
#include "engine/world/simulator.h"

namespace viewseq::cli {
namespace {

int RunSimulate(const Args& args) {
  const std::string world = args.GetOr("world", "campus");
  const Scene scene = ParseOptionValue(args, "world", "campus", ResolveWorld);
  const std::string route_name = args.GetOr("route", "acquisition");
  const auto route = ParseOptionValue(args, "route", "acquisition", [&](const std::string& name) {
    return SceneRoute(scene, name);
  });
  const Condition condition = ParseOptionValue(args, "condition", "acquisition", ConditionPreset);
  const std::string out = args.Require("out");
  // A world that is not built in is a scene file.
  if (world != "campus") RefuseOutputOverInputs({out, "--out"}, {{world, "--world"}});
  RefuseReplacingForeignFolder({out, "--out"}, OutputFolderKind::kDataset, args.Has("force"));

  SimulationOptions options;
  const long long width = args.GetInt("width", 1024), height = args.GetInt("height", 512);
  for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (value < 1 || value > 16384) {
      throw UsageError(std::string("--") + name + " " + std::to_string(value) +
                       ": must be an integer from 1 to 16384");
    }
  }
  if (width * height > kMaxRenderPixels) {
    throw UsageError("--width " + std::to_string(width) + " --height " + std::to_string(height) +
                     ": " + std::to_string(width * height) + " pixels, more than the " +
                     std::to_string(kMaxRenderPixels) + " (8192x4096) a frame may have");
  }
  if (args.Has("camera")) {
    options.camera = ParseOptionValue(args, "camera", "", [](const std::string& text) {
      const Camera camera = Camera::Parse(text);
      CheckRenderSize(camera);
      return camera;
    });
  } else {
    options.camera = Camera::Equirectangular(static_cast<int>(width), static_cast<int>(height));
  }
  options.drive.spacing_m = args.GetDouble("spacing", options.drive.spacing_m);
  options.drive.camera_height_m = args.GetDouble("camera-height", options.drive.camera_height_m);
  options.drive.turn_radius_m = args.GetDouble("turn-radius", options.drive.turn_radius_m);
  const long long frames = args.GetInt("frames", 0);
  if (frames < 0) throw UsageError("--frames must be >= 0");
  options.max_frames = static_cast<int>(frames);
  options.seed = static_cast<std::uint64_t>(args.GetInt("seed", 1));
  options.odometry.seed = HashMix(options.seed, 0x0d0);
  options.render.supersample = static_cast<int>(args.GetInt("supersample", 1));
  options.render.shadows = !args.Has("no-shadows");
  options.write_labels = !args.Has("no-labels");
  options.write_depth = !args.Has("no-depth");
  options.world_name = world;
  options.dataset_name = scene.name + "-" + route_name + "-" + condition.name;

  const SimulationResult result =
      SimulateAcquisition(scene, route, condition, options, out, MakeTerminalProgress());
  FinishTerminalProgress();
  std::printf("wrote %s: %d frames over %.1f m of route '%s' (%s, condition %s)\n", out.c_str(),
              result.frame_count, result.length_m, route_name.c_str(),
              options.camera.ToString().c_str(), condition.name.c_str());
  return 0;
}

const CommandRegistrar kRegistrar({
    "simulate",
    "drive a route of a world and write a synthetic dataset (images, labels, depth, poses, "
    "odometry)",
    "",
    {
        {"world", "NAME|FILE", "built-in world or scene .json", "campus"},
        {"route", "NAME", "route of the world (campus: acquisition, test)", "acquisition"},
        {"condition", "NAME", "acquisition, test-a or test-b", "acquisition"},
        {"out", "DIR", "dataset folder to write (replaced atomically)", ""},
        {"force", "", "replace an existing --out that is not a dataset folder", ""},
        {"width", "PX", "equirectangular width", "1024"},
        {"height", "PX", "equirectangular height", "512"},
        {"camera", "SPEC", "another camera instead (e.g. pinhole:640x480:hfov=90)", ""},
        {"spacing", "M", "distance between frames", "0.3"},
        {"camera-height", "M", "camera height above the ground", "1.2"},
        {"turn-radius", "M", "radius of the rounded corners (0 = sharp)", "2"},
        {"frames", "N", "stop after N frames (0 = whole route)", "0"},
        {"seed", "N", "seeds sensor and odometry noise", "1"},
        {"supersample", "N", "1 or 2 (2x2 rays per pixel)", "1"},
        {"no-shadows", "", "skip sun shadow rays", ""},
        {"no-labels", "", "do not write labels/", ""},
        {"no-depth", "", "do not write depth/", ""},
    },
    RunSimulate,
});

}  // namespace
}  // namespace viewseq::cli

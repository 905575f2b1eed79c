// `viewseq simulate`: drive a route of a world and write a synthetic dataset folder.
#include <cstdio>

#include "app/cli/command.h"
#include "engine/core/rng.h"
#include "engine/world/simulator.h"

namespace viewseq::cli {
namespace {

int RunSimulate(const Args& args) {
  const std::string world = args.GetOr("world", "campus");
  const Scene scene = ResolveWorld(world);
  const std::string route_name = args.GetOr("route", "acquisition");
  const auto route = SceneRoute(scene, route_name);
  const Condition condition = ConditionPreset(args.GetOr("condition", "acquisition"));
  const std::string out = args.Require("out");

  SimulationOptions options;
  const long long width = args.GetInt("width", 1024), height = args.GetInt("height", 512);
  if (width < 1 || height < 1 || width > 65536 || height > 65536) {
    throw UsageError("--width and --height must be positive");
  }
  if (args.Has("camera")) {
    options.camera = Camera::Parse(*args.Get("camera"));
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

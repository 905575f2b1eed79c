// `viewseq world export` and `viewseq world info`: the built-in worlds as editable data.
#include <cstdio>

#include "app/cli/command.h"
#include "engine/io/output_guard.h"
#include "engine/world/scene.h"

namespace viewseq::cli {
namespace {

int RunWorldExport(const Args& args) {
  const std::string world = args.GetOr("world", "campus");
  const std::string out = args.Require("out");
  if (world != "campus") RefuseOutputOverInputs({out, "--out"}, {{world, "--world"}});
  const Scene scene = ParseOptionValue(args, "world", "campus", ResolveWorld);
  SaveSceneJson(scene, out);
  std::printf("wrote %s (%zu buildings, %zu trees, %zu props, %zu routes)\n", out.c_str(),
              scene.buildings.size(), scene.trees.size(), scene.props.size(), scene.routes.size());
  return 0;
}

int RunWorldInfo(const Args& args) {
  const Scene scene = ParseOptionValue(args, "world", "campus", ResolveWorld);
  std::printf("world:     %s (seed %llu)\n", scene.name.c_str(),
              static_cast<unsigned long long>(scene.seed));
  std::printf("extent:    x %.1f..%.1f m, y %.1f..%.1f m\n", scene.min_xy.x(), scene.max_xy.x(),
              scene.min_xy.y(), scene.max_xy.y());
  std::printf("buildings: %zu\ntrees:     %zu\nprops:     %zu\n", scene.buildings.size(),
              scene.trees.size(), scene.props.size());
  for (const auto& [name, line] : scene.routes) {
    std::printf("route %-12s %zu points, %.1f m\n", name.c_str(), line.size(),
                PolylineLength(line));
  }
  return 0;
}

const CommandRegistrar kExport({
    "world export",
    "write a world as scene JSON (to edit and pass back with --world FILE)",
    "",
    {
        {"world", "NAME|FILE", "built-in world or scene .json", "campus"},
        {"out", "JSON", "scene file to write", ""},
    },
    RunWorldExport,
});

const CommandRegistrar kInfo({
    "world info",
    "summarise a world: objects and routes",
    "",
    {{"world", "NAME|FILE", "built-in world or scene .json", "campus"}},
    RunWorldInfo,
});

}  // namespace
}  // namespace viewseq::cli

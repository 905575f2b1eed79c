// `viewseq map export MAP --format colmap-text|colmap-binary|ply|tum --out PATH`: a map in the
// formats of other tools (COLMAP, point-cloud viewers, trajectory evaluation).
#include <cstdio>
#include <filesystem>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/output_guard.h"
#include "engine/io/ply_io.h"
#include "engine/io/trajectory_io.h"
#include "engine/mapping/colmap_map.h"
#include "engine/mapping/map_io.h"

namespace viewseq::cli {
namespace {
namespace fs = std::filesystem;

int RunMapExport(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("map export needs one MAP folder");
  const std::string format = args.Require("format");
  if (format != "colmap-text" && format != "colmap-binary" && format != "ply" && format != "tum") {
    throw UsageError("--format: '" + format + "' is not colmap-text, colmap-binary, ply or tum");
  }
  const fs::path map_dir = fs::absolute(args.positional()[0]);
  const fs::path out = fs::absolute(args.Require("out"));
  RefuseOutputOverInputs({out, "--out"}, {{map_dir, "MAP"}});
  const bool colmap = format.rfind("colmap", 0) == 0;
  std::error_code error;
  if (colmap && fs::exists(out, error) && !args.Has("force")) {
    // A folder replaced whole: only an earlier export (the three COLMAP files) or an empty one.
    const bool empty = fs::is_directory(out, error) && fs::is_empty(out, error);
    if (!empty && !IsColmapModel(out)) {
      throw InputError(out.string(), 0, "",
                       "--out exists and is not a COLMAP model folder; pass --force to replace it");
    }
  }
  const Map map = LoadMap(map_dir);
  // The map is useless without its dataset's images: they are inputs too.
  RefuseOutputOverInputs({out, "--out"}, {{map.dataset_root, "the map's dataset"}});
  if (colmap) {
    int unseen = 0;
    const ColmapModel model = ColmapFromMap(map, &unseen);
    if (unseen > 0) {
      LogWarning(std::to_string(unseen) + " of " + std::to_string(map.points.size()) +
                 " points are inside no keyframe's image and were left out");
    }
    WriteColmapModel(model, out, format == "colmap-binary");
    std::printf("map export: %zu cameras, %zu images, %zu points (%s) -> %s\n",
                model.cameras.size(), model.images.size(), model.points.size(), format.c_str(),
                out.string().c_str());
    std::printf("  image names are relative to %s\n", map.dataset_root.string().c_str());
  } else if (format == "ply") {
    PointCloud cloud;
    for (const MapPoint& p : map.points) {
      cloud.positions.push_back(p.point_in_world);
      cloud.colors.push_back({p.r, p.g, p.b});
    }
    WritePly(out, cloud);
    std::printf("map export: %zu points -> %s\n", cloud.positions.size(), out.string().c_str());
  } else {
    Trajectory trajectory;
    for (const Keyframe& k : map.keyframes) trajectory.push_back({k.timestamp, k.world_from_cam});
    WriteTumTrajectory(out, trajectory);
    std::printf("map export: %zu poses -> %s\n", trajectory.size(), out.string().c_str());
  }
  return 0;
}

const CommandRegistrar kMapExport({
    "map export",
    "write a map for other tools: a COLMAP model (cameras, images, points3D), PLY points or a "
    "TUM trajectory",
    "MAP",
    {
        {"format", "NAME", "colmap-text, colmap-binary, ply or tum", ""},
        {"out", "PATH", "folder (colmap) or file (ply, tum) to write, atomically", ""},
        {"force", "", "replace an existing --out folder that is not a COLMAP model", ""},
    },
    RunMapExport,
});

}  // namespace
}  // namespace viewseq::cli

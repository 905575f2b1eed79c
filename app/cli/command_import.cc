// `viewseq import KIND SOURCE --out DATASET`: image sequences and models recorded elsewhere
// (a COLMAP model, EuRoC/ASL, TUM RGB-D, a folder of images, a video) as a dataset folder.
#include <cstdio>
#include <filesystem>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/io/output_guard.h"
#include "engine/io/sequence_import.h"
#include "engine/mapping/colmap_map.h"

namespace viewseq::cli {
namespace {
namespace fs = std::filesystem;

fs::path OptionalPath(const Args& args, const std::string& name) {
  const auto value = args.Get(name);
  return value ? fs::absolute(*value) : fs::path();
}

// Where a COLMAP model's images are when --images is not given: the project layout
// PROJECT/images beside PROJECT/sparse/0, or an images/ folder beside or inside the model.
fs::path DefaultColmapImages(const fs::path& model) {
  std::error_code error;
  for (const fs::path& candidate : {model.parent_path().parent_path() / "images",
                                    model.parent_path() / "images", model / "images"}) {
    if (fs::is_directory(candidate, error)) return candidate;
  }
  throw UsageError("import colmap: no images/ folder found near the model; give it with --images");
}

// What the command reads and writes.
struct ImportPaths {
  std::string kind;  // colmap, euroc, tum, images or video
  fs::path source, out, map_out, odometry, gps;
  fs::path images;  // colmap only
};

// The kind, the paths and the options that do not go together. Throws UsageError.
ImportPaths ImportPathsFromArgs(const Args& args) {
  if (args.positional().size() != 2) {
    throw UsageError("import needs KIND SOURCE (KIND: colmap, euroc, tum, images, video)");
  }
  ImportPaths paths;
  paths.kind = args.positional()[0];
  const std::string& kind = paths.kind;
  paths.source = fs::absolute(args.positional()[1]);
  if (kind != "colmap" && kind != "euroc" && kind != "tum" && kind != "images" && kind != "video") {
    throw UsageError("import: '" + kind + "' is not colmap, euroc, tum, images or video");
  }
  paths.out = fs::absolute(args.Require("out"));
  paths.map_out = OptionalPath(args, "map");
  paths.odometry = OptionalPath(args, "odometry");
  paths.gps = OptionalPath(args, "gps");
  if (kind == "colmap") {
    for (const char* option :
         {"odometry", "gps", "every", "distance", "camera", "start-time", "rate", "frames"}) {
      if (args.Has(option)) {
        throw UsageError(std::string("--") + option + " does not apply to import colmap");
      }
    }
  } else if (!paths.map_out.empty()) {
    throw UsageError("--map applies to import colmap only (build a map with viewseq map)");
  }
  if (!paths.odometry.empty() && !paths.gps.empty()) {
    throw UsageError("give --odometry or --gps, not both");
  }
  if (kind == "tum" && !args.Has("camera")) {
    throw UsageError(
        "import tum needs --camera: the TUM RGB-D folders hold no intrinsics (freiburg3: "
        "pinhole:640x480:fx=535.4,fy=539.2,cx=320.1,cy=247.6)");
  }
  if (kind == "colmap") {
    paths.images =
        args.Has("images") ? OptionalPath(args, "images") : DefaultColmapImages(paths.source);
  }
  return paths;
}

// The outputs may not overwrite an input, each other, or a folder of another kind (unless
// --force). Throws UsageError.
void RefuseImportOutputs(const ImportPaths& paths, bool force) {
  const std::vector<NamedPath> inputs = {{paths.source, "SOURCE"},
                                         {paths.odometry, "--odometry"},
                                         {paths.gps, "--gps"},
                                         {paths.images, "--images"}};
  RefuseOutputOverInputs({paths.out, "--out"}, inputs);
  RefuseReplacingForeignFolder({paths.out, "--out"}, OutputFolderKind::kDataset, force);
  if (!paths.map_out.empty()) {
    RefuseSameOutputs({{paths.out, "--out"}, {paths.map_out, "--map"}});
    RefuseOutputOverInputs({paths.map_out, "--map"}, inputs);
    RefuseReplacingForeignFolder({paths.map_out, "--map"}, OutputFolderKind::kMap, force);
  }
}

int ImportColmapModel(const ImportPaths& paths, const Progress& progress) {
  const ColmapImportReport report =
      ImportColmap(paths.source, paths.images, paths.out, paths.map_out, progress);
  FinishTerminalProgress();
  std::printf("import colmap: %d images, %d points -> %s\n", report.images, report.points,
              paths.out.string().c_str());
  std::printf("  camera: %s\n", report.camera.c_str());
  if (!paths.map_out.empty()) std::printf("  map: %s\n", paths.map_out.string().c_str());
  return 0;
}

int ImportSequence(const Args& args, const ImportPaths& paths, const Progress& progress) {
  SequenceImportOptions o;
  o.name = args.GetOr("name", "");
  if (args.Has("camera")) o.camera = ParseOptionValue(args, "camera", "", Camera::Parse);
  o.every_s = args.GetDouble("every", 0);
  o.every_m = args.GetDouble("distance", 0);
  o.start_time_s = args.GetDouble("start-time", 0);
  o.rate_hz = args.GetDouble("rate", 1);
  o.max_frames = static_cast<int>(args.GetInt("frames", 0));
  o.odometry = paths.odometry;
  o.gps = paths.gps;
  o.Check();
  ImportReport report;
  if (paths.kind == "images") {
    report = ImportImageFolder(paths.source, paths.out, o, progress);
  } else if (paths.kind == "video") {
    report = ImportVideo(paths.source, paths.out, o, progress);
  } else if (paths.kind == "euroc") {
    report = ImportEuroc(paths.source, paths.out, o, progress);
  } else {
    report = ImportTumRgbd(paths.source, paths.out, o, progress);
  }
  FinishTerminalProgress();
  std::printf("import %s: %d of %d frames -> %s\n", paths.kind.c_str(), report.frames_written,
              report.frames_seen, paths.out.string().c_str());
  std::printf("  camera: %s\n", report.camera.c_str());
  std::printf("  odometry: %s, ground truth: %s\n", report.has_odometry ? "yes" : "no",
              report.has_groundtruth ? "yes" : "no");
  return 0;
}

int RunImport(const Args& args) {
  const ImportPaths paths = ImportPathsFromArgs(args);
  RefuseImportOutputs(paths, args.Has("force"));
  const Progress progress = MakeTerminalProgress();
  return paths.kind == "colmap" ? ImportColmapModel(paths, progress)
                                : ImportSequence(args, paths, progress);
}

const CommandRegistrar kImport({
    "import",
    "import a COLMAP model, a EuRoC/ASL or TUM RGB-D sequence, a folder of equirectangular "
    "images or a 360 video as a dataset",
    "KIND SOURCE",
    {
        {"out", "DIR", "dataset folder to write (replaced atomically)", ""},
        {"force", "", "replace an existing --out (or --map) that is not a dataset (map)", ""},
        {"name", "NAME", "dataset name", "the folder name"},
        {"camera", "CAMERA", "camera string (tum: required; images, video: if not equirect)", ""},
        {"every", "S", "keep one frame every S seconds (0 = every frame)", "0"},
        {"distance", "M", "keep one frame every M metres travelled (needs poses)", "0"},
        {"start-time", "S", "images, video: timestamp of the first frame", "0"},
        {"rate", "HZ", "images: frames per second", "1"},
        {"frames", "N", "write N frames at most (0 = all)", "0"},
        {"odometry", "CSV", "odometry log timestamp,x,y,yaw matched by time", ""},
        {"gps", "CSV", "GPS log timestamp,lat,lon[,heading] matched by time (local ENU)", ""},
        {"images", "DIR", "colmap: the images folder", "PROJECT/images"},
        {"map", "DIR", "colmap: also write the model as a map folder", ""},
    },
    RunImport,
});

}  // namespace
}  // namespace viewseq::cli

// `viewseq map DATASET --out MAP [--posed] [options]`: visual odometry + triangulation (or a
// map from posed images), written as a map folder with report.json.
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "app/cli/command.h"
#include "app/cli/flow_point_arguments.h"
#include "app/cli/settings_arguments.h"
#include "engine/core/error.h"
#include "engine/io/dataset_io.h"
#include "engine/io/output_guard.h"
#include "engine/pipeline/build_map.h"

namespace viewseq::cli {
namespace {

MappingOptions MappingOptionsFromArgs(const Args& args) {
  MappingOptions o = SettingsFromArgs(args).mapping;
  o.tracker.features_per_bucket =
      static_cast<int>(args.GetInt("features-per-bucket", o.tracker.features_per_bucket));
  o.tracker.max_features = static_cast<int>(args.GetInt("max-features", o.tracker.max_features));
  o.tracker.lk_window_px = static_cast<int>(args.GetInt("lk-window", o.tracker.lk_window_px));
  o.tracker.pole_mask_deg = args.GetDouble("pole-mask", o.tracker.pole_mask_deg);
  o.sky_coloured_min_rise_m = args.GetDouble("sky-coloured-min-rise", o.sky_coloured_min_rise_m);
  o.ransac_threshold_px = args.GetDouble("ransac-px", o.ransac_threshold_px);
  if (args.Has("solver")) {
    const std::string solver = args.GetOr("solver", "");
    if (solver == "five") {
      o.relative_pose.solver = RelativePoseSolver::kFivePoint;
    } else if (solver == "eight") {
      o.relative_pose.solver = RelativePoseSolver::kEightPoint;
    } else {
      throw UsageError("--solver: '" + solver + "' is not eight or five");
    }
  }
  o.max_rotation_disagreement_deg =
      args.GetDouble("max-rotation-disagreement", o.max_rotation_disagreement_deg);
  o.pose_reference_frames =
      static_cast<int>(args.GetInt("reference-frames", o.pose_reference_frames));
  o.min_track_length = static_cast<int>(args.GetInt("min-track", o.min_track_length));
  o.min_parallax_deg = args.GetDouble("min-parallax", o.min_parallax_deg);
  o.max_reprojection_px = args.GetDouble("max-reprojection-px", o.max_reprojection_px);
  o.max_point_distance_m = args.GetDouble("max-distance", o.max_point_distance_m);
  o.camera_height_m = args.GetDouble("camera-height", o.camera_height_m);
  o.planar_motion = !args.Has("no-planar");
  o.user_scale_m = args.GetDouble("scale", o.user_scale_m);
  if (const auto text = args.Get("scale-from")) {
    std::istringstream in(*text);
    long long a = 0, b = 0;
    double metres = 0;
    std::string rest;
    if (!(in >> a >> b >> metres) || (in >> rest) || a < 0 || b < 0 || a > 1000000000 ||
        b > 1000000000) {
      throw UsageError("--scale-from '" + *text +
                       "': expected \"FRAME_A FRAME_B METRES\" (two frame numbers and the "
                       "distance between their camera centres)");
    }
    o.scale_from.frame_a = static_cast<int>(a);
    o.scale_from.frame_b = static_cast<int>(b);
    o.scale_from.metres = metres;
  }
  o.keyframe_every = static_cast<int>(args.GetInt("keyframe-every", o.keyframe_every));
  o.first_frame = static_cast<int>(args.GetInt("first", o.first_frame));
  o.max_frames = static_cast<int>(args.GetInt("frames", o.max_frames));
  o.bucket_size_m = args.GetDouble("bucket-size", o.bucket_size_m);
  ApplyFlowPointArgs(args, &o);
  o.Check();
  return o;
}

void PrintTrajectory(const char* name, const TrajectoryFigures& f) {
  std::printf(
      "  %-16s ATE %.3f m (%.3f %% of %.1f m), rotation drift %.2f deg/100 m, "
      "rotation rmse %.3f deg\n",
      name, f.ate_rmse_m, f.ate_percent_of_length, f.path_length_m, f.rotation_drift_deg_per_100m,
      f.rotation_rmse_deg);
}

int RunMap(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("map needs one DATASET folder");
  const std::filesystem::path dataset_dir = std::filesystem::absolute(args.positional()[0]);
  const std::filesystem::path out = std::filesystem::absolute(args.Require("out"));
  RefuseOutputOverInputs({out, "--out"}, {{dataset_dir, "DATASET"}});
  RefuseReplacingForeignFolder({out, "--out"}, OutputFolderKind::kMap, args.Has("force"));
  const Dataset dataset = ReadDataset(dataset_dir);
  const bool posed = args.Has("posed");

  BuildMapSettings settings;
  settings.out = out;
  if (posed) {
    settings.method = MapMethod::kPosed;
    PosedMapOptions& o = settings.posed;
    o = SettingsFromArgs(args).posed_mapping;
    o.max_features = static_cast<int>(args.GetInt("max-features", o.max_features));
    o.pair_window = static_cast<int>(args.GetInt("pair-window", o.pair_window));
    o.max_reprojection_px = args.GetDouble("max-reprojection-px", o.max_reprojection_px);
    o.min_parallax_deg = args.GetDouble("min-parallax", o.min_parallax_deg);
    o.bucket_size_m = args.GetDouble("bucket-size", o.bucket_size_m);
    if (args.Has("no-flow-points")) o.flow_points = false;
    o.flow.grid_step_deg = args.GetDouble("flow-step", o.flow.grid_step_deg);
  } else {
    settings.method = MapMethod::kVisualOdometry;
    settings.mapping = MappingOptionsFromArgs(args);
  }
  settings.Check();
  const Progress progress = MakeTerminalProgress();
  // The map folder appears only when complete (a cancellation leaves nothing).
  const MappingReport report = BuildMap(dataset, settings, progress).report;
  FinishTerminalProgress();

  std::printf("map: %d keyframes, %d points -> %s\n", report.keyframes, report.points,
              out.string().c_str());
  std::printf("  scale: %s%s\n", report.scale_source.c_str(),
              report.metric_scale ? "" : " (up to scale)");
  if (!posed) {
    std::printf("  poses: %d visual, %d odometry fallback of %d frames; tracking %.1f fps\n",
                report.frames_visual, report.frames_odometry, report.frames, report.tracking_fps);
  }
  if (report.visual) PrintTrajectory("visual odometry", *report.visual);
  if (report.odometry) PrintTrajectory("odometry only", *report.odometry);
  if (report.point_error_median_percent) {
    std::printf("  point error: median %.2f %% of the distance (%.3f m), %d points evaluated\n",
                *report.point_error_median_percent, report.point_error_median_m.value_or(0),
                report.points_evaluated);
  }
  if (report.reprojection_median_px) {
    std::printf("  reprojection error: median %.3f px\n", *report.reprojection_median_px);
  }
  if (report.pair_rotation_error_median_deg) {
    std::printf(
        "  neighbouring pairs (%d): rotation error median %.3f deg, translation "
        "direction error median %.3f deg\n",
        report.pairs_evaluated, *report.pair_rotation_error_median_deg,
        report.pair_translation_direction_error_median_deg.value_or(0));
  }
  // report.warnings were logged by the engine as they arose (printed once, not again here).
  return 0;
}

const CommandRegistrar kMap({
    "map",
    "build a map (keyframe poses + 3D points) from a dataset by visual odometry, or from "
    "posed images with --posed",
    "DATASET",
    WithFlowPointOptions({
        {"out", "DIR", "map folder to write (replaced atomically)", ""},
        {"force", "", "replace an existing --out that is not a map folder", ""},
        {"posed", "", "use the dataset's known poses (Strecha scenes): SIFT matching", ""},
        {"frames", "N", "use N frames (0 = all)", "0"},
        {"first", "N", "first frame to use", "0"},
        {"features-per-bucket", "N", "corners per detection cell", "24"},
        {"max-features", "N", "tracked features at most (posed: SIFT per image, 4000)", "4000"},
        {"lk-window", "PX", "Lucas-Kanade window edge", "9"},
        {"pole-mask", "DEG", "equirectangular: latitude band masked at each pole", "45"},
        {"ransac-px", "PX", "RANSAC inlier threshold", "0.5"},
        {"solver", "NAME", "minimal solver inside RANSAC: eight (point) or five (point)", "eight"},
        {"max-rotation-disagreement", "DEG", "visual vs odometry rotation before fallback", "2"},
        {"reference-frames", "N", "frames between a pose and its reference", "4"},
        {"min-track", "N", "frames a feature must be tracked to be triangulated", "3"},
        {"min-parallax", "DEG", "parallax angle a point needs", "2"},
        {"max-reprojection-px", "PX", "reprojection error allowed in every frame", "1.5"},
        {"max-distance", "M", "points farther from the camera are dropped", "80"},
        {"sky-coloured-min-rise", "M",
         "drop blue-sky-coloured tracked points this far above their camera (0: keep)", "1.8"},
        {"camera-height", "M", "camera height above the ground (odometry is planar)", "1.2"},
        {"no-planar", "", "with odometry: full 6-DOF poses instead of ground-plane motion", ""},
        {"scale", "M", "without odometry: translation per frame pair (0 = unit, up to scale)", "0"},
        {"scale-from", "\"A B M\"",
         "without odometry: frames A and B are M metres apart (scale_source: user)", ""},
        {"keyframe-every", "N", "every N-th frame becomes a keyframe", "1"},
        {"bucket-size", "M", "bucket edge recorded for view synthesis", "2"},
        {"pair-window", "N", "posed: match each image with the next N", "3"},
    }),
    RunMap,
});

}  // namespace
}  // namespace viewseq::cli

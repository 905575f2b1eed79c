// Mapping figures (engine/mapping): the simulated campus acquisition route at 1024x512 (ATE,
// rotation drift, point error against the rendered depth, point count, tracking rate) and the
// real Strecha scenes (neighbouring-pair relative pose, posed map of fountain-P11).
//
//   build/<dir>/tests/bench/mapping_bench                        # everything
//   VIEWSEQ_BENCH_DATASET=/path/to/dataset mapping_bench         # reuse a simulated dataset
//   VIEWSEQ_BENCH_FRAMES=120 mapping_bench   # simulate only the first 120 frames of the route
//   mapping_bench --benchmark_filter=OneCore   # tracking + relative pose on one core
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/parallel.h"
#include "engine/io/dataset_io.h"
#include "engine/io/strecha_io.h"
#include "engine/mapping/feature_tracker.h"
#include "engine/mapping/posed_map.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/world/simulator.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

const Dataset& CampusDataset() {
  static const Dataset dataset = [] {
    if (const char* given = std::getenv("VIEWSEQ_BENCH_DATASET")) {
      if (fs::exists(fs::path(given) / "dataset.json")) return ReadDataset(given);
    }
    const fs::path dir = fs::temp_directory_path() / "viewseq_mapping_bench_campus";
    if (fs::exists(dir / "dataset.json")) return ReadDataset(dir);
    const Scene scene = BuildCampusScene(1);
    SimulationOptions options;
    options.camera = Camera::Equirectangular(1024, 512);
    options.write_labels = false;
    if (const char* frames = std::getenv("VIEWSEQ_BENCH_FRAMES")) {
      options.max_frames = std::atoi(frames);
    }
    std::fprintf(stderr, "simulating the campus acquisition route into %s\n", dir.c_str());
    SimulateAcquisition(scene, scene.routes.at("acquisition"), ConditionPreset("acquisition"),
                        options, dir);
    return ReadDataset(dir);
  }();
  return dataset;
}

void PrintTrajectory(const char* name, const TrajectoryFigures& f) {
  std::printf("| %-16s | %8.3f | %6.3f | %8.2f | %8.3f |\n", name, f.ate_rmse_m,
              f.ate_percent_of_length, f.rotation_drift_deg_per_100m, f.rotation_rmse_deg);
}

void BM_CampusVisualOdometry(benchmark::State& state) {
  const Dataset& dataset = CampusDataset();
  MappingOptions options;
  options.min_track_length = static_cast<int>(state.range(0));
  MappingReport report;
  for (auto _ : state) {
    Map map = BuildMapFromSequence(dataset, options, Progress(), &report);
    benchmark::DoNotOptimize(map.points.data());
  }
  std::printf("\ncampus %dx%d, %d frames, min_track_length %d\n", dataset.camera.width(),
              dataset.camera.height(), report.frames, options.min_track_length);
  std::printf("| trajectory       | ATE m    | ATE %%  | drift deg/100m | rot rmse deg |\n");
  if (report.visual) PrintTrajectory("visual odometry", *report.visual);
  if (report.odometry) PrintTrajectory("odometry only", *report.odometry);
  std::printf(
      "points %d, point error median %.2f %% (%.3f m, %d evaluated); visual frames "
      "%d, odometry fallbacks %d; tracking + pose %.1f fps (one thread)\n",
      report.points, report.point_error_median_percent.value_or(-1),
      report.point_error_median_m.value_or(-1), report.points_evaluated, report.frames_visual,
      report.frames_odometry, report.tracking_fps);
  state.counters["points"] = report.points;
  state.counters["ate_percent"] = report.visual ? report.visual->ate_percent_of_length : -1;
  state.counters["point_err_pct"] = report.point_error_median_percent.value_or(-1);
  state.counters["fps"] = report.tracking_fps;
}
BENCHMARK(BM_CampusVisualOdometry)->Arg(5)->Arg(3)->Arg(8)->Iterations(1)->Unit(benchmark::kSecond);

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Tracking and relative pose on one core, the "60 frames/s at 1024x512": the first
// 200 frames of the campus run decoded beforehand, OpenCV on one thread, and per frame the
// tracker plus the relative pose against the previous frame with the visual odometry's
// options. Thread CPU time, so the figure does not depend on what else runs.
void BM_CampusTrackingOneCore(benchmark::State& state) {
  const Dataset& dataset = CampusDataset();
  const int frames = std::min<int>(200, static_cast<int>(dataset.frames.size()));
  std::vector<cv::Mat> images;
  for (int f = 0; f < frames; ++f) {
    images.push_back(cv::imread(dataset.frames[f].image_path.string(), cv::IMREAD_COLOR));
  }
  const Camera& camera = dataset.camera;
  const MappingOptions mapping;
  RelativePoseOptions relative_pose = mapping.relative_pose;
  relative_pose.ransac_threshold_deg = mapping.ransac_threshold_px * 360.0 / camera.width();
  // Argument 1: OpenGV's refinement through triangulation instead of the Sampson one.
  relative_pose.refine_through_triangulation = state.range(0) == 1;
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  double cpu_seconds = 0;
  int poses = 0;
  for (auto _ : state) {
    FeatureTracker tracker(camera, mapping.tracker);
    std::vector<TrackedFeature> previous;
    const double start = ThreadCpuSeconds();
    for (int f = 0; f < frames; ++f) {
      std::vector<int> continued;
      const std::vector<TrackedFeature>& features = tracker.Track(images[f], &continued);
      std::vector<Eigen::Vector3d> b1, b2;
      for (std::size_t i = 0; i < features.size(); ++i) {
        if (continued[i] < 0) continue;
        b1.push_back(camera.Unproject(previous[static_cast<std::size_t>(continued[i])].pixel));
        b2.push_back(camera.Unproject(features[i].pixel));
      }
      if (f > 0) poses += EstimateRelativePose(b1, b2, relative_pose).has_value();
      previous = features;
    }
    cpu_seconds += ThreadCpuSeconds() - start;
  }
  cv::setNumThreads(opencv_threads);
  const double per_frame = cpu_seconds / (static_cast<double>(state.iterations()) * frames);
  std::printf(
      "\ntracking + relative pose (%s refinement), %dx%d, %d frames, one core: %.1f ms per "
      "frame, %.1f frames/s (%d of %d poses found)\n",
      relative_pose.refine_through_triangulation ? "OpenGV" : "Sampson", camera.width(),
      camera.height(), frames, 1e3 * per_frame, 1.0 / per_frame,
      poses / static_cast<int>(state.iterations()), frames - 1);
  state.counters["cpu_ms_per_frame"] = 1e3 * per_frame;
  state.counters["fps_one_core"] = 1.0 / per_frame;
}
BENCHMARK(BM_CampusTrackingOneCore)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_StrechaPairs(benchmark::State& state) {
  const char* scenes[] = {"fountain-P11", "Herz-Jesus-P8", "entry-P10", "castle-P19"};
  const fs::path dir = fs::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha" / scenes[state.range(0)];
  if (!fs::exists(dir)) {
    state.SkipWithError("no Strecha data");
    return;
  }
  const Dataset dataset = ReadStrechaScene(dir);
  PosedMapOptions options;
  options.pair_window = state.range(0) == 0 ? 3 : 1;
  MappingReport report;
  for (auto _ : state) {
    Map map = BuildPosedMap(dataset, options, Progress(), &report);
    benchmark::DoNotOptimize(map.points.data());
  }
  std::printf(
      "\n%s: %d neighbouring pairs, rotation error median %.3f deg, translation "
      "direction error median %.3f deg; posed map (pair window %d): %d points, "
      "reprojection median %.3f px\n",
      scenes[state.range(0)], report.pairs_evaluated,
      report.pair_rotation_error_median_deg.value_or(-1),
      report.pair_translation_direction_error_median_deg.value_or(-1), options.pair_window,
      report.points, report.reprojection_median_px.value_or(-1));
  state.counters["rot_deg"] = report.pair_rotation_error_median_deg.value_or(-1);
  state.counters["dir_deg"] = report.pair_translation_direction_error_median_deg.value_or(-1);
  state.counters["points"] = report.points;
}
BENCHMARK(BM_StrechaPairs)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace viewseq

BENCHMARK_MAIN();

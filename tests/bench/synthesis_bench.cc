// Figures of the window-wise synthesis:
//   synthesis_bench                      ms per 640x480 view, lookup vs warp, 10k..1M points;
//                                        BM_LookupScaling: 1M against 10k points and the 2 ms
//                                        target in one run;
//                                        the scaling baseline (warp only) and a plain
//                                        cv::remap of the same size (reference for the warp)
// VIEWSEQ_THREADS=1 also limits OpenCV to one thread (cv::remap is parallel otherwise).
//   synthesis_bench --campus-figures     SSIM / label agreement per location, campus test route
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/route/placement.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/synthesis/window_sampling.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

// ---------------------------------------------------------------------------------------------
// Timing: a synthetic 150 m x 150 m map of building facades (points on the walls of random
// boxes) and 40 equirectangular 1024x512 keyframes along a road; the content of the images
// does not matter for the cost.

struct TimingScene {
  Map map;
  std::shared_ptr<KeyframeImages> images;
};

const TimingScene& SceneWithPoints(int point_count) {
  static std::map<int, TimingScene> cache;
  auto it = cache.find(point_count);
  if (it != cache.end()) return it->second;
  TimingScene scene;
  Rng rng = MakeRng(7, point_count);
  std::uniform_real_distribution<double> unit(0, 1);
  struct Box {
    Eigen::Vector2d lo, hi;
    double height;
  };
  std::vector<Box> boxes;
  while (boxes.size() < 60) {
    Box b;
    b.lo = Eigen::Vector2d(-75 + 140 * unit(rng), -75 + 140 * unit(rng));
    b.hi = b.lo + Eigen::Vector2d(5 + 20 * unit(rng), 5 + 20 * unit(rng));
    b.height = 4 + 14 * unit(rng);
    if (b.lo.y() < 4 && b.hi.y() > -4) continue;  // keep the road y = 0 free
    boxes.push_back(b);
  }
  for (int i = 0; i < point_count; ++i) {
    const Box& b = boxes[i % boxes.size()];
    const int side = static_cast<int>(unit(rng) * 4);
    const double t = unit(rng), z = unit(rng) * b.height;
    Eigen::Vector2d p;
    switch (side) {
      case 0:
        p = {b.lo.x() + t * (b.hi.x() - b.lo.x()), b.lo.y()};
        break;
      case 1:
        p = {b.lo.x() + t * (b.hi.x() - b.lo.x()), b.hi.y()};
        break;
      case 2:
        p = {b.lo.x(), b.lo.y() + t * (b.hi.y() - b.lo.y())};
        break;
      default:
        p = {b.hi.x(), b.lo.y() + t * (b.hi.y() - b.lo.y())};
        break;
    }
    MapPoint point;
    point.point_in_world = Eigen::Vector3d(p.x(), p.y(), z);
    scene.map.points.push_back(point);
  }
  std::vector<cv::Mat> images;
  for (int k = 0; k < 40; ++k) {
    Keyframe keyframe;
    keyframe.id = k;
    keyframe.camera = Camera::Equirectangular(1024, 512);
    keyframe.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(-70 + 3.5 * k, 0, 1.2), 0);
    scene.map.keyframes.push_back(keyframe);
    cv::Mat image(512, 1024, CV_8UC3);
    cv::randu(image, 0, 255);
    images.push_back(image);
  }
  scene.map.bucket_size_m = 2.0;
  scene.images = std::make_shared<KeyframeImages>(images);
  return cache.emplace(point_count, std::move(scene)).first->second;
}

// The synthesis settings of a benchmark row: 0 = ours (the defaults), 1 = the paper's method,
// 2 = the defaults before the study (mean depth, no line of sight, no sky visibility check).
// 0: ours (the defaults), 1: the paper's method, 2: the defaults before the front surface and
// line of sight, 3: the defaults before the planes on the ground and the 64 line-of-sight
// candidates. The facade map's ground is z = 0 (the cameras stand 1.2 m above it).
SynthesisOptions BenchOptions(int variant) {
  SynthesisOptions o;
  o.ground_height_m = 0.0;
  if (variant == 1) ApplySynthesisMethod(SynthesisMethod::kPaper, &o);
  if (variant == 2) {
    o.window_depth = WindowDepth::kMean;
    o.line_of_sight_candidates = 0;
    o.sky_visibility_candidates = 0;
    o.ground_under_planes = false;
  }
  if (variant == 3) {
    o.line_of_sight_candidates = 16;
    o.ground_under_planes = false;
  }
  return o;
}

void BM_GenerateView(benchmark::State& state) {
  const TimingScene& scene = SceneWithPoints(static_cast<int>(state.range(0)));
  const ViewSynthesizer synthesizer(scene.map, scene.images,
                                    BenchOptions(static_cast<int>(state.range(1))));
  // Viewpoints 10 m off the road, looking across the map at various headings.
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 16; ++i) {
    poses.push_back(WorldFromCamFromHeading(Eigen::Vector3d(-60 + 8 * i, 10, 1.2), 0.4 * i));
  }
  double lookup = 0, warp = 0, points = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    const GeneratedView view = synthesizer.Generate(poses[n % poses.size()]);
    benchmark::DoNotOptimize(view.image.data);
    lookup += view.timings.lookup_ms;
    warp += view.timings.warp_ms;
    points += view.points_in_view;
    ++n;
  }
  state.counters["lookup_ms"] = lookup / n;
  state.counters["warp_ms"] = warp / n;
  state.counters["points_in_view"] = points / n;
  state.counters["map_points"] = static_cast<double>(scene.map.points.size());
}
BENCHMARK(BM_GenerateView)
    ->ArgsProduct({{10000, 100000, 1000000}, {0, 1, 2, 3}})
    ->ArgNames({"points", "method"})
    ->Unit(benchmark::kMillisecond);

// The warp of BM_GenerateView alone (CPU time; Generate's warp_ms is wall-clock): the
// windows of its 16 views are generated once, then sampled again as Generate samples them.
struct WarpScene {
  const TimingScene* scene = nullptr;
  std::unique_ptr<ViewSynthesizer> synthesizer;
  std::vector<GeneratedView> views;
};

const WarpScene& ViewsToWarp() {
  static const WarpScene warp = [] {
    WarpScene w;
    w.scene = &SceneWithPoints(10000);
    w.synthesizer =
        std::make_unique<ViewSynthesizer>(w.scene->map, w.scene->images, BenchOptions(0));
    for (int i = 0; i < 16; ++i) {
      w.views.push_back(w.synthesizer->Generate(
          WorldFromCamFromHeading(Eigen::Vector3d(-60 + 8 * i, 10, 1.2), 0.4 * i)));
    }
    return w;
  }();
  return warp;
}

// Warps the windows of `view` again into a new image; returns the number of runs of windows
// with one source (cv::remap calls).
int WarpAgain(const WarpScene& warp, const GeneratedView& view, cv::Mat* image) {
  const SynthesisOptions& options = warp.synthesizer->options();
  // As Generate does: only windows without a source are filled beforehand.
  *image = cv::Mat(view.image.size(), CV_8UC3);
  cv::Mat labels;
  synthesis_detail::ViewWarper warper(options.unfilled_gray, image, &labels);
  int previous = -2, runs = 0;
  for (const WindowRecord& record : view.windows) {
    if (record.source_keyframe < 0) {
      (*image)(record.rect).setTo(cv::Scalar::all(options.unfilled_gray));
      continue;
    }
    runs += record.source_keyframe != previous || record.rect.x == 0 ? 1 : 0;
    previous = record.source_keyframe;
    warper.Warp(record, warp.synthesizer->keyframes()[record.source_keyframe].camera,
                options.mapping_grid_px, warp.scene->images->Image(record.source_keyframe),
                cv::Mat());
  }
  warper.Flush();
  return runs;
}

void BM_WarpView(benchmark::State& state) {
  const WarpScene& warp = ViewsToWarp();
  std::size_t n = 0;
  double runs = 0;
  cv::Mat image;
  for (auto _ : state) {
    runs += WarpAgain(warp, warp.views[n++ % warp.views.size()], &image);
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["remap_runs"] = runs / n;
}
BENCHMARK(BM_WarpView)->Unit(benchmark::kMillisecond);

// The scaling baseline: one mapping for the whole view, so only the warp (and choosing the
// keyframe) is timed.
void BM_ScalingView(benchmark::State& state) {
  const TimingScene& scene = SceneWithPoints(10000);
  const ScalingSynthesizer synthesizer(scene.map, scene.images);
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 16; ++i) {
    poses.push_back(WorldFromCamFromHeading(Eigen::Vector3d(-60 + 8 * i, 1, 1.2), 0.4 * i));
  }
  double warp = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    const GeneratedView view = synthesizer.Generate(poses[n % poses.size()]);
    benchmark::DoNotOptimize(view.image.data);
    warp += view.timings.warp_ms;
    ++n;
  }
  state.counters["warp_ms"] = warp / n;
}
BENCHMARK(BM_ScalingView)->Unit(benchmark::kMillisecond);

// The reference of the warp: cv::remap (bilinear, wrapping in u) of a 640x480 view from one
// of the timing scene's equirectangular keyframes through a precomputed map (the exact
// sampling positions of a view turned by 0.7 rad), as CV_32FC2 (what a caller of cv::remap
// usually hands it) and converted to fixed point (CV_16SC2 + CV_16UC1) beforehand.
struct RemapMaps {
  cv::Mat map_float, map_fixed1, map_fixed2;
};

const RemapMaps& ReferenceMaps() {
  static const RemapMaps maps = [] {
    RemapMaps m;
    const TimingScene& scene = SceneWithPoints(10000);
    const Camera camera = SynthesisOptions().camera;
    const Camera& source_camera = scene.map.keyframes[0].camera;
    const int source_width = source_camera.width();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.map_float = cv::Mat(camera.height(), camera.width(), CV_32FC2);
    for (int y = 0; y < camera.height(); ++y) {
      for (int x = 0; x < camera.width(); ++x) {
        const Eigen::Vector2d p =
            *source_camera.Project(R * camera.Unproject(Eigen::Vector2d(x, y)));
        m.map_float.at<cv::Vec2f>(y, x) =
            cv::Vec2f(static_cast<float>(p.x() < 0 ? p.x() + source_width : p.x()),
                      static_cast<float>(std::max(p.y(), 0.0)));
      }
    }
    cv::convertMaps(m.map_float, cv::noArray(), m.map_fixed1, m.map_fixed2, CV_16SC2);
    return m;
  }();
  return maps;
}

// range(0): 0 = the CV_32FC2 map, 1 = the fixed-point map.
void BM_RemapReference(benchmark::State& state) {
  const RemapMaps& maps = ReferenceMaps();
  const cv::Mat& source = SceneWithPoints(10000).images->Image(0);
  const bool fixed = state.range(0) == 1;
  const cv::Mat& map1 = fixed ? maps.map_fixed1 : maps.map_float;
  const cv::Mat& map2 = fixed ? maps.map_fixed2 : cv::Mat();
  cv::Mat out(maps.map_float.size(), CV_8UC3);
  for (auto _ : state) {
    cv::remap(source, out, map1, map2, cv::INTER_LINEAR, cv::BORDER_WRAP);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_RemapReference)->Arg(0)->Arg(1)->ArgName("fixed_point")->Unit(benchmark::kMillisecond);

double ThreadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The ratio measured under the same load: each iteration warps one view
// (BM_WarpView) and remaps the reference with both maps (BM_RemapReference), each timed in CPU
// time of this thread; the counters are the means and the ratios of the sums.
void BM_WarpAgainstRemap(benchmark::State& state) {
  const WarpScene& warp = ViewsToWarp();
  const RemapMaps& maps = ReferenceMaps();
  const cv::Mat& source = warp.scene->images->Image(0);
  cv::Mat image, out(maps.map_float.size(), CV_8UC3);
  double warp_ms = 0, remap_ms = 0, remap_fixed_ms = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    const double t0 = ThreadCpuMs();
    WarpAgain(warp, warp.views[n++ % warp.views.size()], &image);
    const double t1 = ThreadCpuMs();
    cv::remap(source, out, maps.map_float, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_WRAP);
    const double t2 = ThreadCpuMs();
    cv::remap(source, out, maps.map_fixed1, maps.map_fixed2, cv::INTER_LINEAR, cv::BORDER_WRAP);
    const double t3 = ThreadCpuMs();
    benchmark::DoNotOptimize(image.data);
    benchmark::DoNotOptimize(out.data);
    warp_ms += t1 - t0;
    remap_ms += t2 - t1;
    remap_fixed_ms += t3 - t2;
  }
  state.counters["warp_ms"] = warp_ms / n;
  state.counters["remap_ms"] = remap_ms / n;
  state.counters["remap_fixed_ms"] = remap_fixed_ms / n;
  state.counters["warp_over_remap"] = warp_ms / remap_ms;
  state.counters["warp_over_remap_fixed"] = warp_ms / remap_fixed_ms;
}
BENCHMARK(BM_WarpAgainstRemap)->Unit(benchmark::kMillisecond);

// Issue 20's lookup targets in one run: each iteration generates the view of one of the 16
// poses of BM_GenerateView from the 10k-point and from the 1M-point map (ours, the defaults),
// timed in CPU time of this thread; 64 iterations, so every pose counts four times at both
// sizes. Counters: mean CPU ms per view and of its lookup (Generate's wall-clock lookup_ms
// scaled to CPU time is not available: lookup_share is lookup_ms / total_ms of the same
// views), the ratio 1M / 10k (target 1.2) and the 10k view against the 2 ms target.
void BM_LookupScaling(benchmark::State& state) {
  const TimingScene& small = SceneWithPoints(10000);
  const TimingScene& large = SceneWithPoints(1000000);
  const ViewSynthesizer at_10k(small.map, small.images, BenchOptions(0));
  const ViewSynthesizer at_1m(large.map, large.images, BenchOptions(0));
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 16; ++i) {
    poses.push_back(WorldFromCamFromHeading(Eigen::Vector3d(-60 + 8 * i, 10, 1.2), 0.4 * i));
  }
  // Warm up: source images and per-thread buffers.
  for (const Rigid3d& pose : poses) {
    benchmark::DoNotOptimize(at_10k.Generate(pose).image.data);
    benchmark::DoNotOptimize(at_1m.Generate(pose).image.data);
  }
  double ms_10k = 0, ms_1m = 0, lookup_share_10k = 0, lookup_share_1m = 0, points_1m = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    const Rigid3d& pose = poses[n % poses.size()];
    const double t0 = ThreadCpuMs();
    const GeneratedView a = at_10k.Generate(pose);
    const double t1 = ThreadCpuMs();
    const GeneratedView b = at_1m.Generate(pose);
    const double t2 = ThreadCpuMs();
    benchmark::DoNotOptimize(a.image.data);
    benchmark::DoNotOptimize(b.image.data);
    ms_10k += t1 - t0;
    ms_1m += t2 - t1;
    lookup_share_10k += a.timings.lookup_ms / a.timings.total_ms;
    lookup_share_1m += b.timings.lookup_ms / b.timings.total_ms;
    points_1m += b.points_in_view;
    ++n;
  }
  state.counters["view_10k_ms"] = ms_10k / n;
  state.counters["view_1m_ms"] = ms_1m / n;
  state.counters["lookup_10k_ms"] = ms_10k / n * lookup_share_10k / n;
  state.counters["lookup_1m_ms"] = ms_1m / n * lookup_share_1m / n;
  state.counters["1m_over_10k"] = ms_1m / ms_10k;
  state.counters["10k_over_2ms"] = ms_10k / n / 2.0;
  state.counters["points_in_view_1m"] = points_1m / n;
}
BENCHMARK(BM_LookupScaling)->Iterations(64)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------------------------------------
// Campus figures: keyframes rendered every 1 m along the acquisition route (equirectangular
// 1024x512), map points from their depth images on a sparse grid, actual views rendered at
// the test route's locations.

int CampusFigures(double keyframe_spacing_m) {
  const Scene scene = BuildCampusScene(1);
  const Renderer renderer(scene);
  const Condition condition = ConditionPreset("acquisition");
  RenderOptions options;
  const Camera equirect = Camera::Equirectangular(1024, 512);
  Map map;
  std::vector<cv::Mat> images, labels;
  const std::vector<Eigen::Vector2d> acquisition = SceneRoute(scene, "acquisition");
  for (std::size_t s = 0; s + 1 < acquisition.size(); ++s) {
    const Eigen::Vector2d d = acquisition[s + 1] - acquisition[s];
    for (double along = 0; along < d.norm(); along += keyframe_spacing_m) {
      const Eigen::Vector2d p = acquisition[s] + along * d.normalized();
      Keyframe keyframe;
      keyframe.id = static_cast<int>(map.keyframes.size());
      keyframe.camera = equirect;
      keyframe.world_from_cam =
          WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2), std::atan2(d.y(), d.x()));
      const RenderResult r = renderer.Render(equirect, keyframe.world_from_cam, condition, options);
      for (int v = 6; v < equirect.height(); v += 12) {
        for (int u = 6; u < equirect.width(); u += 12) {
          const float depth = r.depth.at<float>(v, u);
          if (!std::isfinite(depth) || depth > 100) continue;
          MapPoint point;
          point.point_in_world =
              keyframe.world_from_cam * (depth * equirect.Unproject(Eigen::Vector2d(u, v)));
          map.points.push_back(point);
        }
      }
      images.push_back(r.color);
      labels.push_back(r.labels);
      map.keyframes.push_back(keyframe);
    }
  }
  auto sources = std::make_shared<KeyframeImages>(images, labels);
  const ViewSynthesizer proposed(map, sources);
  const ScalingSynthesizer scaling(map, sources);
  Route route;
  route.name = "test";
  route.vertices = SceneRoute(scene, "test");
  const std::vector<Location> locations = PlaceLocations(route, PlacementOptions());
  std::printf("campus: %zu keyframes every %.1f m, %zu map points, %zu locations\n",
              map.keyframes.size(), keyframe_spacing_m, map.points.size(), locations.size());
  std::printf("%-5s %7s %7s %9s %9s %9s %9s %8s\n", "id", "x", "y", "dist_m", "ssim_p", "ssim_s",
              "label_p", "label_s");
  for (const Location& l : locations) {
    const RenderResult actual =
        renderer.Render(proposed.options().camera, l.world_from_cam, condition, options);
    const GeneratedView p = proposed.Generate(l.world_from_cam);
    const GeneratedView s = scaling.Generate(l.world_from_cam);
    const ViewQuality qp = CompareViews(p.image, actual.color, p.labels, actual.labels, 32);
    const ViewQuality qs = CompareViews(s.image, actual.color, s.labels, actual.labels, 32);
    double distance = 1e9;
    for (const Keyframe& k : map.keyframes) {
      distance = std::min(distance, (k.world_from_cam.translation.head<2>() - l.position).norm());
    }
    std::printf("%-5s %7.1f %7.1f %9.1f %9.3f %9.3f %9.3f %8.3f\n", l.id.c_str(), l.position.x(),
                l.position.y(), distance, qp.ssim, qs.ssim, qp.label_agreement, qs.label_agreement);
  }
  return 0;
}

}  // namespace
}  // namespace viewseq

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--campus-figures") == 0) {
      const double spacing = i + 1 < argc ? std::atof(argv[i + 1]) : 0;
      return viewseq::CampusFigures(spacing > 0 ? spacing : 1.0);
    }
  }
  if (std::getenv("VIEWSEQ_THREADS")) cv::setNumThreads(viewseq::DefaultThreadCount());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Ray caster throughput on the built-in campus: milliseconds per 1024x512 equirectangular
// frame with sun shadows (the simulator's default frame), and per 640x480 pinhole view.
// Prints rays/s (primary rays) and frames/s; run with VIEWSEQ_THREADS to pin the threads.
#include <benchmark/benchmark.h>

#include "engine/core/parallel.h"
#include "engine/world/renderer.h"
#include "engine/world/vehicle.h"

namespace viewseq {
namespace {

const Renderer& Campus() {
  static const Renderer renderer(BuildCampusScene(1));
  return renderer;
}

// Poses along the acquisition route so that the figure is an average over real frames.
const std::vector<VehiclePose>& Poses() {
  static const std::vector<VehiclePose> poses = [] {
    DriveOptions options;
    options.spacing_m = 15.0;
    return DriveRoute(SceneRoute(Campus().scene(), "acquisition"), options);
  }();
  return poses;
}

void Run(benchmark::State& state, const Camera& camera, const char* condition_name, bool shadows,
         int supersample) {
  const Condition condition = ConditionPreset(condition_name);
  RenderOptions options;
  options.shadows = shadows;
  options.supersample = supersample;
  std::size_t frame = 0;
  for (auto _ : state) {
    const auto& pose = Poses()[frame++ % Poses().size()];
    RenderResult result = Campus().Render(camera, pose.world_from_cam, condition, options);
    benchmark::DoNotOptimize(result.color.data);
  }
  const double rays =
      static_cast<double>(camera.width()) * camera.height() * supersample * supersample;
  state.counters["rays_per_s"] = benchmark::Counter(rays * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["threads"] = DefaultThreadCount();
}

void BM_Equirect1024x512Shadows(benchmark::State& state) {
  Run(state, Camera::Equirectangular(1024, 512), "acquisition", true, 1);
}
void BM_Equirect1024x512NoShadows(benchmark::State& state) {
  Run(state, Camera::Equirectangular(1024, 512), "acquisition", false, 1);
}
void BM_Equirect1024x512Overcast(benchmark::State& state) {
  Run(state, Camera::Equirectangular(1024, 512), "test-a", true, 1);
}
void BM_Pinhole640x480Shadows(benchmark::State& state) {
  Run(state, Camera::PinholeFromHfov(640, 480, 70), "acquisition", true, 1);
}
void BM_Pinhole640x480Supersampled(benchmark::State& state) {
  Run(state, Camera::PinholeFromHfov(640, 480, 70), "acquisition", true, 2);
}

BENCHMARK(BM_Equirect1024x512Shadows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Equirect1024x512NoShadows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Equirect1024x512Overcast)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Pinhole640x480Shadows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Pinhole640x480Supersampled)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace viewseq

BENCHMARK_MAIN();

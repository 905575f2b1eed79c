// Ray caster throughput on the built-in campus: milliseconds per 1024x512 equirectangular
// frame with sun shadows (the simulator's default frame), and per 640x480 pinhole view.
// Prints rays/s (primary rays) and frames/s; run with VIEWSEQ_THREADS to pin the threads.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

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

// CPU seconds used by the whole process (all threads) so far.
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void Run(benchmark::State& state, const Camera& camera, const char* condition_name, bool shadows,
         int supersample) {
  const Condition condition = ConditionPreset(condition_name);
  RenderOptions options;
  options.shadows = shadows;
  options.supersample = supersample;
  std::size_t frame = 0;
  const double cpu_start = ProcessCpuSeconds();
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
  // Core-seconds per frame over all threads: on a shared, loaded machine the wall time
  // depends on the other processes, this figure does not; frames/s on idle cores is about
  // threads / cpu_s_per_frame.
  const double cpu_per_frame =
      (ProcessCpuSeconds() - cpu_start) / static_cast<double>(state.iterations());
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu_per_frame;
  state.counters["idle_fps_estimate"] = DefaultThreadCount() / cpu_per_frame;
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

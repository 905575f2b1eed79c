// Route packages on this machine: export, read + verify, and the navigation-phase rate, for
// the campus experiment (quick preset; VIEWSEQ_BENCH_FULL=1 for the full-size experiment).
// Prints the package size and the proposed method's rates in-process and through the package.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <benchmark/benchmark.h>

#include "engine/package/navigation_run.h"
#include "engine/package/package_export.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/trained_route_from_experiment.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  fs::path dir;
  ExperimentReport report;
  RoutePackageContents contents;
  fs::path package;
  std::uint64_t size = 0;
};

Fixture& Shared() {
  static std::unique_ptr<Fixture> fixture = [] {
    auto f = std::make_unique<Fixture>();
    f->dir = fs::temp_directory_path() / "viewseq_package_bench";
    fs::remove_all(f->dir);
    const bool full = std::getenv("VIEWSEQ_BENCH_FULL") != nullptr;
    const ExperimentOptions options = full ? ExperimentOptions() : ExperimentOptions::Quick();
    f->report = RunExperiment(options, f->dir / "work", Progress());
    f->contents =
        BuildRoutePackageContents(TrainedRouteFromExperiment(f->report, ViewMethod::kProposed));
    f->package = f->dir / "test.vsroute";
    f->size = WriteRoutePackage(f->contents, f->package);
    const MethodResult& r = f->report.Method(ViewMethod::kProposed);
    RouteNavigator navigator(ReadRoutePackage(f->package));
    navigator.Reset();
    std::vector<std::vector<double>> beliefs;
    for (const cv::Mat& input : f->report.test_inputs) {
      beliefs.push_back(navigator.Step(navigator.PrepareImage(input)).belief);
    }
    const LocalizationMetrics through = ComputeLocalizationMetrics(
        beliefs, r.true_location, static_cast<int>(f->report.locations.size()),
        f->report.options.filter.nonzero_epsilon);
    std::printf(
        "%s experiment: package %.1f KiB, %zu locations, camera %s\n"
        "proposed in-process: recognition %.1f %%, highest %.1f %%; through the package: "
        "recognition %.1f %%, highest %.1f %% (%d inputs)\n",
        full ? "full" : "quick", static_cast<double>(f->size) / 1024.0,
        f->contents.manifest.locations.size(), f->contents.manifest.camera.ToString().c_str(),
        r.metrics.recognition_rate, r.metrics.highest_score_rate, through.recognition_rate,
        through.highest_score_rate, through.inputs);
    return f;
  }();
  return *fixture;
}

void BM_ExportPackage(benchmark::State& state) {
  Fixture& f = Shared();
  WriteRoutePackageOptions force;
  force.force = true;
  for (auto _ : state) {
    const RoutePackageContents contents =
        BuildRoutePackageContents(TrainedRouteFromExperiment(f.report, ViewMethod::kProposed));
    WriteRoutePackage(contents, f.dir / "bench.vsroute", force);
  }
  state.counters["package_KiB"] = static_cast<double>(f.size) / 1024.0;
}
BENCHMARK(BM_ExportPackage)->Unit(benchmark::kMillisecond);

void BM_ReadAndVerifyPackage(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) {
    RouteNavigator navigator(ReadRoutePackage(f.package));
    benchmark::DoNotOptimize(navigator.belief().data());
  }
}
BENCHMARK(BM_ReadAndVerifyPackage)->Unit(benchmark::kMillisecond);

void BM_NavigationStep(benchmark::State& state) {
  Fixture& f = Shared();
  RouteNavigator navigator(ReadRoutePackage(f.package));
  std::size_t i = 0;
  for (auto _ : state) {
    const cv::Mat& input = f.report.test_inputs[i++ % f.report.test_inputs.size()];
    benchmark::DoNotOptimize(navigator.Step(navigator.PrepareImage(input)).best_location);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NavigationStep)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace viewseq

BENCHMARK_MAIN();

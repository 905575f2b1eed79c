// Speed of the geometry kernels other modules call in loops: perspective extraction from a
// panorama (map computation and the warp itself), camera projection and two-ray triangulation.
//
//   build/<dir>/tests/bench/geometry_bench
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/geometry/camera.h"
#include "engine/geometry/image_warp.h"
#include "engine/geometry/triangulation.h"

namespace viewseq {
namespace {

cv::Mat Panorama(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  return image;
}

// A 640x480, 90 degree view from a 2048x1024 panorama: maps and warp.
void BM_ExtractPerspective(benchmark::State& state) {
  const Camera equirect = Camera::Equirectangular(2048, 1024);
  const Camera pinhole = Camera::PinholeFromHfov(640, 480, 90);
  const cv::Mat panorama = Panorama(2048, 1024);
  const Eigen::Matrix3d rotation = VirtualViewRotation(2.5, 0.1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ExtractPerspective(panorama, equirect, pinhole, rotation).data);
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_ExtractPerspective)->Unit(benchmark::kMillisecond);

// The same with the maps computed once (the reuse pattern for a fixed geometry).
void BM_ApplyPrecomputedMaps(benchmark::State& state) {
  const Camera equirect = Camera::Equirectangular(2048, 1024);
  const Camera pinhole = Camera::PinholeFromHfov(640, 480, 90);
  const cv::Mat panorama = Panorama(2048, 1024);
  const RemapMaps maps = ComputeRemapMaps(equirect, pinhole, VirtualViewRotation(2.5, 0.1));
  for (auto _ : state) benchmark::DoNotOptimize(ApplyRemapMaps(panorama, maps).data);
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_ApplyPrecomputedMaps)->Unit(benchmark::kMillisecond);

void BM_ProjectUnprojectEquirect(benchmark::State& state) {
  const Camera camera = Camera::Equirectangular(2048, 1024);
  Eigen::Vector3d ray(0.3, -0.2, 0.9);
  for (auto _ : state) {
    const auto pixel = camera.Project(ray);
    ray = camera.Unproject(*pixel) + Eigen::Vector3d(1e-9, 0, 0);
    benchmark::DoNotOptimize(ray);
  }
}
BENCHMARK(BM_ProjectUnprojectEquirect);

void BM_TriangulateLinear(benchmark::State& state) {
  const Ray a{{0, 0, 0}, {0.1, 0.02, 1}}, b{{1, 0, 0}, {-0.1, 0.02, 1}};
  for (auto _ : state) benchmark::DoNotOptimize(TriangulateLinear(a, b));
}
BENCHMARK(BM_TriangulateLinear);

void BM_TriangulateMidpoint(benchmark::State& state) {
  const Ray a{{0, 0, 0}, {0.1, 0.02, 1}}, b{{1, 0, 0}, {-0.1, 0.02, 1}};
  for (auto _ : state) benchmark::DoNotOptimize(TriangulateMidpoint(a, b));
}
BENCHMARK(BM_TriangulateMidpoint);

}  // namespace
}  // namespace viewseq

BENCHMARK_MAIN();

// Real photographs, every image left out in turn: the four Strecha scenes of ../shared/data.
// For each held-out image, the posed map of the others (BuildPosedMap, as `viewseq map` builds
// it; with --flow also flow points between neighbouring images) generates the held-out image
// at its true camera, beside the scaling baseline from the same images. Prints PSNR, SSIM and
// the filled share per image, and the means per scene and overall.
//
//   strecha_bench [--flow] [--second-sources N] [--scene NAME]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/io/strecha_io.h"
#include "engine/mapping/flow_points.h"
#include "engine/mapping/posed_map.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {
namespace {

struct HeldOutFigures {
  double psnr_proposed = 0, ssim_proposed = 0, psnr_scaling = 0, ssim_scaling = 0;
  double filled = 0;
  std::size_t points = 0;
};

Dataset WithoutFrame(const Dataset& scene, int held_out) {
  Dataset rest = scene;
  rest.frames.clear();
  rest.per_frame_cameras.clear();
  for (std::size_t i = 0; i < scene.frames.size(); ++i) {
    if (static_cast<int>(i) == held_out) continue;
    rest.frames.push_back(scene.frames[i]);
    rest.frames.back().index = static_cast<int>(rest.frames.size()) - 1;
    rest.per_frame_cameras.push_back(scene.CameraOf(static_cast<int>(i)));
  }
  return rest;
}

struct BenchSettings {
  bool flow = false;
  int second_sources = SynthesisOptions{}.second_source_candidates;
  std::string scene;
};

HeldOutFigures GenerateHeldOut(const Dataset& scene, int held_out, const BenchSettings& bench) {
  MappingReport report;
  Map map = BuildPosedMap(WithoutFrame(scene, held_out), PosedMapOptions{}, Progress(), &report);
  if (bench.flow) {
    FlowPointOptions flow_options;
    flow_options.pair_every = 1;
    // Pairs of neighbouring images: half the median distance between them.
    std::vector<double> spacing;
    for (std::size_t k = 1; k < map.keyframes.size(); ++k) {
      spacing.push_back((map.keyframes[k].world_from_cam.translation -
                         map.keyframes[k - 1].world_from_cam.translation)
                            .norm());
    }
    std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
    flow_options.baseline_m = 0.5 * spacing[spacing.size() / 2];
    flow_options.grid_step_deg = 0.25;
    AddFlowPoints(flow_options, &map, Progress());
  }
  std::vector<std::filesystem::path> paths;
  for (const Keyframe& keyframe : map.keyframes) paths.push_back(keyframe.image_path);
  auto sources = std::make_shared<KeyframeImages>(paths);
  const Camera camera = scene.CameraOf(held_out);
  SynthesisOptions options;
  options.camera = camera;
  options.near_m = 0.3;
  options.far_m = 100;
  options.second_source_candidates = bench.second_sources;
  const ViewSynthesizer proposed(map, sources, options);
  ScalingOptions scaling_options;
  scaling_options.camera = camera;
  scaling_options.nominal_depth_m = 10;
  const ScalingSynthesizer scaling(map, sources, scaling_options);
  const Rigid3d& pose = *scene.frames[held_out].world_from_cam_truth;
  const cv::Mat actual = cv::imread(scene.frames[held_out].image_path.string());
  const GeneratedView p = proposed.Generate(pose);
  const GeneratedView s = scaling.Generate(pose);
  HeldOutFigures figures;
  figures.psnr_proposed = Psnr(p.image, actual);
  figures.ssim_proposed = Ssim(p.image, actual);
  figures.psnr_scaling = Psnr(s.image, actual);
  figures.ssim_scaling = Ssim(s.image, actual);
  figures.filled =
      1.0 - static_cast<double>(p.unfilled_pixels) / (camera.width() * camera.height());
  figures.points = map.points.size();
  return figures;
}

void PrintRow(const std::string& scene, const std::string& image, const HeldOutFigures& f) {
  std::printf("| %s | %s | %zu | %.2f / %.3f | %.2f / %.3f | %.3f |\n", scene.c_str(),
              image.c_str(), f.points, f.psnr_proposed, f.ssim_proposed, f.psnr_scaling,
              f.ssim_scaling, f.filled);
}

void Add(HeldOutFigures* sum, const HeldOutFigures& f) {
  sum->psnr_proposed += f.psnr_proposed;
  sum->ssim_proposed += f.ssim_proposed;
  sum->psnr_scaling += f.psnr_scaling;
  sum->ssim_scaling += f.ssim_scaling;
  sum->filled += f.filled;
  sum->points += f.points;
}

HeldOutFigures Mean(HeldOutFigures sum, int n) {
  sum.psnr_proposed /= n;
  sum.ssim_proposed /= n;
  sum.psnr_scaling /= n;
  sum.ssim_scaling /= n;
  sum.filled /= n;
  sum.points /= static_cast<std::size_t>(n);
  return sum;
}

int Run(const BenchSettings& bench) {
  const std::filesystem::path root = VIEWSEQ_SHARED_DATA_DIR "/strecha";
  std::printf(
      "| scene | held out | map points | PSNR / SSIM proposed | PSNR / SSIM scaling | "
      "filled |\n|---|---|---|---|---|---|\n");
  HeldOutFigures all;
  int all_count = 0, scaling_beaten = 0;
  for (const char* name : {"fountain-P11", "Herz-Jesus-P8", "entry-P10", "castle-P19"}) {
    if (!bench.scene.empty() && bench.scene != name) continue;
    const Dataset scene = ReadStrechaScene(root / name);
    HeldOutFigures scene_sum;
    const int n = static_cast<int>(scene.frames.size());
    for (int held_out = 0; held_out < n; ++held_out) {
      const HeldOutFigures f = GenerateHeldOut(scene, held_out, bench);
      PrintRow(name, scene.frames[held_out].image_path.filename().string(), f);
      std::fflush(stdout);
      Add(&scene_sum, f);
      Add(&all, f);
      ++all_count;
      if (f.ssim_proposed > f.ssim_scaling) ++scaling_beaten;
    }
    PrintRow(name, "mean", Mean(scene_sum, n));
  }
  if (all_count == 0) {
    std::fprintf(stderr, "strecha_bench: no scene named '%s'\n", bench.scene.c_str());
    return 2;
  }
  PrintRow("all", "mean", Mean(all, all_count));
  std::printf("SSIM above the scaling baseline at %d of %d images\n", scaling_beaten, all_count);
  return 0;
}

}  // namespace
}  // namespace viewseq

int main(int argc, char** argv) {
  viewseq::BenchSettings bench;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--flow") == 0) {
      bench.flow = true;
    } else if (std::strcmp(argv[i], "--scene") == 0 && i + 1 < argc) {
      bench.scene = argv[++i];
    } else if (std::strcmp(argv[i], "--second-sources") == 0 && i + 1 < argc) {
      bench.second_sources = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: strecha_bench [--flow] [--second-sources N] [--scene NAME]\n");
      return 2;
    }
  }
  return viewseq::Run(bench);
}

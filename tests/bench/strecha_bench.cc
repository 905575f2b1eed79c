// Real photographs, every image left out in turn: the four Strecha scenes of ../shared/data.
// For each held-out image, the posed map of the others (BuildPosedMap, as `viewseq map` builds
// it) generates the held-out image at its true camera three ways: on the map without flow
// points with one source per window (second_source_candidates 0) and with the synthesis
// defaults, and with both defaults (flow points between neighbouring images); beside the
// scaling baseline from the same images. Prints PSNR, SSIM and the filled share per image, and the
// means per scene and overall.
//
//   strecha_bench [--scene NAME]
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/io/strecha_io.h"
#include "engine/mapping/posed_map.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {
namespace {

// The figures of one generated image against the photograph.
struct ViewFigures {
  double psnr = 0, ssim = 0, filled = 0;
};

// The variants, in column order.
enum Variant { kOneSource, kDefaults, kWithFlowPoints, kScaling, kVariantCount };

struct HeldOutFigures {
  std::array<ViewFigures, kVariantCount> views;
  double points = 0, flow_points = 0;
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

ViewFigures Compare(const GeneratedView& view, const cv::Mat& actual) {
  return {Psnr(view.image, actual), Ssim(view.image, actual),
          1.0 - static_cast<double>(view.unfilled_pixels) / (actual.cols * actual.rows)};
}

HeldOutFigures GenerateHeldOut(const Dataset& scene, int held_out) {
  MappingReport report;
  PosedMapOptions map_options;
  map_options.flow_points = false;  // added below, after the views without them
  Map map = BuildPosedMap(WithoutFrame(scene, held_out), map_options, Progress(), &report);
  std::vector<std::filesystem::path> paths;
  for (const Keyframe& keyframe : map.keyframes) paths.push_back(keyframe.image_path);
  auto sources = std::make_shared<KeyframeImages>(paths);
  const Camera camera = scene.CameraOf(held_out);
  SynthesisOptions options;
  options.camera = camera;
  options.near_m = 0.3;
  options.far_m = 100;
  SynthesisOptions one_source = options;
  one_source.second_source_candidates = 0;
  ScalingOptions scaling_options;
  scaling_options.camera = camera;
  scaling_options.nominal_depth_m = 10;
  const Rigid3d& pose = *scene.frames[held_out].world_from_cam_truth;
  const cv::Mat actual = cv::imread(scene.frames[held_out].image_path.string());
  HeldOutFigures figures;
  figures.points = static_cast<double>(map.points.size());
  figures.views[kOneSource] =
      Compare(ViewSynthesizer(map, sources, one_source).Generate(pose), actual);
  figures.views[kDefaults] = Compare(ViewSynthesizer(map, sources, options).Generate(pose), actual);
  figures.views[kScaling] =
      Compare(ScalingSynthesizer(map, sources, scaling_options).Generate(pose), actual);
  AddPosedMapFlowPoints(PosedMapOptions{}, &map, Progress());
  figures.flow_points = static_cast<double>(map.points.size()) - figures.points;
  figures.views[kWithFlowPoints] =
      Compare(ViewSynthesizer(map, sources, options).Generate(pose), actual);
  return figures;
}

void PrintRow(const std::string& scene, const std::string& image, const HeldOutFigures& f) {
  std::printf("| %s | %s | %.0f | %.0f |", scene.c_str(), image.c_str(), f.points, f.flow_points);
  for (const ViewFigures& v : f.views)
    std::printf(" %.2f / %.3f / %.3f |", v.psnr, v.ssim, v.filled);
  std::printf("\n");
  std::fflush(stdout);
}

void Add(HeldOutFigures* sum, const HeldOutFigures& f, double weight) {
  sum->points += weight * f.points;
  sum->flow_points += weight * f.flow_points;
  for (int v = 0; v < kVariantCount; ++v) {
    sum->views[v].psnr += weight * f.views[v].psnr;
    sum->views[v].ssim += weight * f.views[v].ssim;
    sum->views[v].filled += weight * f.views[v].filled;
  }
}

int Run(const std::string& only_scene) {
  const std::filesystem::path root = VIEWSEQ_SHARED_DATA_DIR "/strecha";
  std::printf(
      "PSNR / SSIM / filled share\n\n| scene | held out | map points | flow points | one source | "
      "defaults | defaults + flow points | scaling |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<HeldOutFigures> all;
  for (const char* name : {"fountain-P11", "Herz-Jesus-P8", "entry-P10", "castle-P19"}) {
    if (!only_scene.empty() && only_scene != name) continue;
    const Dataset scene = ReadStrechaScene(root / name);
    const int n = static_cast<int>(scene.frames.size());
    HeldOutFigures mean;
    for (int held_out = 0; held_out < n; ++held_out) {
      all.push_back(GenerateHeldOut(scene, held_out));
      PrintRow(name, scene.frames[held_out].image_path.filename().string(), all.back());
      Add(&mean, all.back(), 1.0 / n);
    }
    PrintRow(name, "mean", mean);
  }
  if (all.empty()) {
    std::fprintf(stderr, "strecha_bench: no scene named '%s'\n", only_scene.c_str());
    return 2;
  }
  HeldOutFigures mean;
  int beaten[kVariantCount] = {};
  for (const HeldOutFigures& f : all) {
    Add(&mean, f, 1.0 / all.size());
    for (int v = 0; v < kScaling; ++v) beaten[v] += f.views[v].ssim > f.views[kScaling].ssim;
  }
  PrintRow("all", "mean", mean);
  std::printf(
      "\nSSIM above the scaling baseline: one source %d, defaults %d, + flow points %d of %zu\n",
      beaten[kOneSource], beaten[kDefaults], beaten[kWithFlowPoints], all.size());
  return 0;
}

}  // namespace
}  // namespace viewseq

int main(int argc, char** argv) {
  std::string scene;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scene") == 0 && i + 1 < argc) {
      scene = argv[++i];
    } else {
      std::fprintf(stderr, "usage: strecha_bench [--scene NAME]\n");
      return 2;
    }
  }
  return viewseq::Run(scene);
}

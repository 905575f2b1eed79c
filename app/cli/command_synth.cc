// `viewseq synth`: one generated view of a map at a pose, with its window records.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "app/cli/command.h"
#include "app/cli/pose_argument.h"
#include "app/cli/settings_arguments.h"
#include "app/cli/synthesis_arguments.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/io/json_util.h"
#include "engine/mapping/map_io.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq::cli {
namespace {

void WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  std::string extension = path.extension().string();
  if (extension.empty()) extension = ".png";
  if (!cv::imencode(extension, image, bytes)) {
    throw InputError("cannot encode '" + path.string() + "' as " + extension);
  }
  WriteFileAtomically(path, bytes);
}

int RunSynth(const Args& args) {
  const Map map = LoadMap(args.Require("map"));
  const std::string out = args.Require("out");
  const std::vector<NamedPath> outputs = {{out, "--out"},
                                          {args.GetOr("labels", ""), "--labels"},
                                          {args.GetOr("records", ""), "--records"}};
  RefuseSameOutputs(outputs);
  // An image format is chosen by the extension; an unknown one is refused before the view is
  // computed, not by OpenCV's "could not find encoder" after it.
  for (const NamedPath& image : {outputs[0], outputs[1]}) {
    if (!image.path.empty() && image.path.has_extension() &&
        !cv::haveImageWriter(image.path.string())) {
      throw UsageError(image.name + " " + image.path.string() +
                       ": no image format has the extension '" + image.path.extension().string() +
                       "' (use .png, .jpg, .bmp or .tiff)");
    }
  }
  for (const NamedPath& output : outputs)
    RefuseOutputOverInputs(output, SynthesisInputs(args, map));
  const Rigid3d pose = ParsePoseArgument(args.Require("pose"));
  const PipelineSettings settings = SettingsFromArgs(args);
  const Camera camera = ViewCameraFromArgs(args, settings);
  const std::string method = args.GetOr("method", "proposed");
  const std::shared_ptr<KeyframeImages> images = KeyframeImagesFromArgs(args, map);
  GeneratedView view;
  if (method == "proposed" || method == "ours" || method == "paper") {
    SynthesisOptions options = ViewSynthesisOptions(settings);
    options.camera = camera;
    const ViewSynthesizer synthesizer(map, images, options);
    view = synthesizer.Generate(pose);
  } else if (method == "scaling") {
    ScalingOptions options = ViewScalingOptions(settings);
    options.camera = camera;
    const ScalingSynthesizer synthesizer(map, images, options);
    view = synthesizer.Generate(pose);
  } else {
    throw UsageError("--method must be 'proposed' (= ours), 'ours', 'paper' or 'scaling'");
  }
  for (const std::string& warning : view.warnings) LogWarning(warning);
  WritePngAtomically(out, view.image);
  if (auto labels = args.Get("labels")) {
    if (view.labels.empty()) throw InputError("--labels: the map's keyframes have no label images");
    WritePngAtomically(*labels, view.labels);
  }
  if (auto records = args.Get("records")) {
    WriteJsonFileAtomically(*records, GeneratedViewRecordsToJson(view));
  }
  const double total = camera.width() * double(camera.height());
  std::printf(
      "%s view %dx%d -> %s: %d points in view, %d of %zu windows without points, "
      "%.2f%% unfilled, %.1f ms (lookup %.1f, warp %.1f)\n",
      method.c_str(), camera.width(), camera.height(), out.c_str(), view.points_in_view,
      view.empty_windows, view.windows.size(), 100.0 * view.unfilled_pixels / total,
      view.timings.total_ms, view.timings.lookup_ms, view.timings.warp_ms);
  return 0;
}

const CommandRegistrar kRegistrar({
    "synth",
    "generate the view of a map at a pose (window-wise homographies or scaling)",
    "",
    WithSynthesisRuleOptions({
        {"map", "MAP", "map folder", ""},
        {"pose", "\"x y z qx qy qz qw\"", "world_from_cam in TUM order (camera z forward)", ""},
        {"camera", "SPEC", "pinhole:WxH:hfov=DEG or pinhole:WxH:fx=..,fy=..,cx=..,cy=..",
         "the settings' views, pinhole:320x240:hfov=80"},
        {"method", "NAME",
         "proposed (our rules, also 'ours'), paper (the paper's rules) or scaling", "proposed"},
        {"window", "PX", "window edge", "the settings' views, 20"},
        {"near", "M", "nearest point depth used (proposed)", "0.5"},
        {"far", "M", "farthest point depth used (proposed)", "200"},
        {"sky-angle", "DEG", "angle limit of the rotation-only rule (proposed)", "5"},
        {"nominal-depth", "M", "scene depth of the scaling formula (scaling)", "20"},
        {"dataset", "DIR", "dataset whose label images are warped along", ""},
        {"out", "V.png", "generated image", ""},
        {"labels", "PNG", "generated label image (needs --dataset with labels)", ""},
        {"records", "records.json", "per-window records (docs/formats.md)", ""},
    }),
    RunSynth,
});

}  // namespace
}  // namespace viewseq::cli

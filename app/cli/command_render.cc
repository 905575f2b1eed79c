// `viewseq render`: one view of a world at a pose, with its label and depth images.
#include <cstdio>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "app/cli/command.h"
#include "app/cli/pose_argument.h"
#include "engine/core/error.h"
#include "engine/core/object_class.h"
#include "engine/io/atomic_file.h"
#include "engine/io/output_guard.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq::cli {
namespace {

void WriteImage(const std::filesystem::path& path, const cv::Mat& image) {
  std::string extension = path.extension().string();
  if (extension.empty()) throw InputError("output '" + path.string() + "' needs an extension");
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(extension, image, bytes);
  } catch (const cv::Exception& e) {
    throw InputError("cannot encode '" + path.string() + "' as " + extension + ": " + e.what());
  }
  if (!ok) throw InputError("cannot encode '" + path.string() + "' as " + extension);
  WriteFileAtomically(path, bytes);
}

cv::Mat ColoredLabels(const cv::Mat& labels) {
  cv::Mat out(labels.size(), CV_8UC3);
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      const auto c = ObjectClassColorBgr(static_cast<ObjectClass>(labels.at<std::uint8_t>(y, x)));
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(c[0], c[1], c[2]);
    }
  }
  return out;
}

int RunRender(const Args& args) {
  const std::string world = args.GetOr("world", "campus");
  const std::vector<NamedPath> outputs = {{args.Require("out"), "--out"},
                                          {args.GetOr("labels", ""), "--labels"},
                                          {args.GetOr("depth", ""), "--depth"}};
  RefuseSameOutputs(outputs);
  for (const NamedPath& image : outputs) {
    if (!image.path.empty() && !cv::haveImageWriter(image.path.string())) {
      throw UsageError(image.name + " " + image.path.string() +
                       ": no image format has the extension '" + image.path.extension().string() +
                       "' (use .png, .jpg, .bmp or .tiff)");
    }
  }
  if (world != "campus") {
    for (const NamedPath& output : outputs) RefuseOutputOverInputs(output, {{world, "--world"}});
  }
  const Scene scene = ParseOptionValue(args, "world", "campus", ResolveWorld);
  const Rigid3d world_from_cam = ParsePoseArgument(args.Require("pose"));
  const Camera camera =
      ParseOptionValue(args, "camera", "pinhole:640x480:hfov=70", [](const std::string& text) {
        const Camera camera = Camera::Parse(text);
        CheckImagePixels(camera);
        return camera;
      });
  const Condition condition = ParseOptionValue(args, "condition", "acquisition", ConditionPreset);
  const std::string out = args.Require("out");
  RenderOptions options;
  options.shadows = !args.Has("no-shadows");
  options.supersample = static_cast<int>(args.GetInt("supersample", 1));
  options.noise_seed = static_cast<std::uint64_t>(args.GetInt("seed", 1));
  if (options.supersample != 1 && options.supersample != 2) {
    throw UsageError("--supersample must be 1 or 2");
  }
  const Renderer renderer(scene);
  const RenderResult result = renderer.Render(camera, world_from_cam, condition, options);
  WriteImage(out, result.color);
  if (auto labels = args.Get("labels")) {
    WriteImage(*labels, args.Has("label-colors") ? ColoredLabels(result.labels) : result.labels);
  }
  if (auto depth = args.Get("depth")) WriteImage(*depth, result.depth);
  std::printf("wrote %s (%dx%d, %s)\n", out.c_str(), camera.width(), camera.height(),
              camera.ToString().c_str());
  return 0;
}

const CommandRegistrar kRegistrar({
    "render",
    "render a view of a world at a pose (colour, labels, depth)",
    "",
    {
        {"world", "NAME|FILE", "built-in world or scene .json", "campus"},
        {"pose", "\"x y z qx qy qz qw\"", "world_from_cam in TUM order (camera z forward)", ""},
        {"camera", "SPEC",
         "pinhole:WxH:hfov=DEG, pinhole:WxH:fx=..,fy=..,cx=..,cy=.. or "
         "equirect:WxH",
         "pinhole:640x480:hfov=70"},
        {"condition", "NAME", "acquisition, test-a or test-b", "acquisition"},
        {"out", "PNG", "colour image", ""},
        {"labels", "PNG", "label image (ObjectClass ids)", ""},
        {"label-colors", "", "write the label image in the overlay colours instead of ids", ""},
        {"depth", "TIFF", "depth image (float metres, inf for sky)", ""},
        {"supersample", "N", "1 or 2 (2x2 rays per pixel)", "1"},
        {"no-shadows", "", "skip sun shadow rays", ""},
        {"seed", "N", "sensor noise seed", "1"},
    },
    RunRender,
});

}  // namespace
}  // namespace viewseq::cli

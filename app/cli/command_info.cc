// `viewseq info PATH`: what a dataset folder or a Strecha scene holds.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/cli/command.h"
#include "engine/io/dataset.h"
#include "engine/io/dataset_io.h"
#include "engine/io/strecha_io.h"

namespace viewseq::cli {
namespace {

bool AllFrames(const Dataset& dataset, bool (*has)(const DatasetFrame&)) {
  if (dataset.frames.empty()) return false;
  for (const DatasetFrame& frame : dataset.frames) {
    if (!has(frame)) return false;
  }
  return true;
}

int RunInfo(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("expected one PATH (see --help)");
  const Dataset dataset = ReadDataset(args.positional()[0]);
  const bool strecha = !IsDatasetFolder(dataset.root) && IsStrechaScene(dataset.root);
  const bool labels = AllFrames(dataset, [](const DatasetFrame& f) { return !!f.label_path; });
  const bool depth = AllFrames(dataset, [](const DatasetFrame& f) { return !!f.depth_path; });
  const bool truth = dataset.HasGroundTruth();
  const bool odometry = dataset.HasOdometry();
  const int frames = static_cast<int>(dataset.frames.size());
  const double length = dataset.TrajectoryLength();
  const char* length_source = truth ? "ground truth" : odometry ? "odometry" : "no poses";
  std::string kind = strecha ? "Strecha scene (posed images)" : "dataset";
  if (dataset.synthetic) kind = "synthetic dataset";

  if (args.Has("json")) {
    nlohmann::json json;
    json["path"] = dataset.root.string();
    json["name"] = dataset.name;
    json["kind"] = strecha ? "strecha" : "dataset";
    json["frames"] = frames;
    json["camera"] = dataset.camera.ToString();
    json["per_frame_cameras"] = dataset.per_frame_cameras.size();
    json["width"] = dataset.camera.width();
    json["height"] = dataset.camera.height();
    json["trajectory_length_m"] = length;
    json["trajectory_source"] = length_source;
    json["ground_truth"] = truth;
    json["odometry"] = odometry;
    json["labels"] = labels;
    json["depth"] = depth;
    json["synthetic"] = dataset.synthetic;
    json["world"] = dataset.world;
    json["condition"] = dataset.condition;
    std::cout << json.dump(2) << "\n";
    return 0;
  }
  auto yes_no = [](bool value) { return value ? "yes" : "no"; };
  std::printf("path:          %s\n", dataset.root.string().c_str());
  std::printf("name:          %s\n", dataset.name.c_str());
  std::printf("kind:          %s\n", kind.c_str());
  if (dataset.synthetic) {
    std::printf("world:         %s (condition %s)\n", dataset.world.c_str(),
                dataset.condition.empty() ? "-" : dataset.condition.c_str());
  }
  std::printf("frames:        %d%s\n", frames, truth ? " posed images" : " images");
  std::printf("camera:        %s%s\n", dataset.camera.ToString().c_str(),
              dataset.per_frame_cameras.empty() ? "" : " (first frame; one camera per frame)");
  std::printf("resolution:    %dx%d\n", dataset.camera.width(), dataset.camera.height());
  std::printf("trajectory:    %.2f m (%s)\n", length, length_source);
  std::printf("ground truth:  %s\n", yes_no(truth));
  std::printf("odometry:      %s\n", yes_no(odometry));
  std::printf("labels:        %s\n", yes_no(labels));
  std::printf("depth:         %s\n", yes_no(depth));
  return 0;
}

const CommandRegistrar kInfo({
    "info",
    "show frames, camera, resolution, trajectory length and ground truth of a dataset or "
    "Strecha scene",
    "PATH",
    {{"json", "", "print the information as JSON", ""}},
    RunInfo,
});

}  // namespace
}  // namespace viewseq::cli

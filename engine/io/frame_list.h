#pragma once

// The frames of an imported sequence and the writer that turns them into a dataset folder:
// shared by the importers of engine/io (sequence_import.cc, benchmark_import.cc), not a
// public API.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/io/sequence_import.h"

namespace viewseq {

// The frames of a source before any is decoded: their times, names and ground truth, and a
// loader called with increasing indices (a video cannot go back).
struct FrameList {
  std::string kind;
  std::vector<double> timestamps;
  std::vector<std::string> names;             // for messages (file names, "frame 12 of x.mp4")
  std::vector<std::optional<Rigid3d>> truth;  // empty when the source has none
  std::string truth_file;
  std::function<cv::Mat(std::size_t)> load;
};

// Chooses, decodes and writes the frames: those inside the pose logs' time ranges, at most
// one every `every_s` seconds or every `every_m` metres.
ImportReport WriteFrames(FrameList& list, const Camera& camera, const std::filesystem::path& out,
                         const SequenceImportOptions& options, const Progress& progress,
                         nlohmann::json provenance);

// An image file decoded as it is (any depth and channels); throws InputError naming it.
cv::Mat ReadImage(const std::filesystem::path& path);

}  // namespace viewseq

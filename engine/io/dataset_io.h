#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"

namespace viewseq {

// The current version of dataset.json.
constexpr int kDatasetFormatVersion = 1;

// True when `folder` holds a dataset.json.
bool IsDatasetFolder(const std::filesystem::path& folder);

// Opens a dataset: a folder with dataset.json (docs/formats.md, "Dataset folder"), or a
// Strecha scene folder with cameras/ and images/ (posed images with per-frame cameras and the
// ground truth from the camera files). Validates everything it reads: dataset.json fields
// and version, that every images/NNNNNN.png (and labels/, depth/ when declared) exists for
// the declared frame count, that odometry.csv and groundtruth.tum have exactly one row per
// frame with matching timestamps. Throws InputError naming file, line and field, IoError when
// a file cannot be read. Images themselves are not decoded.
Dataset ReadDataset(const std::filesystem::path& folder);

// The image file names of frame `index` inside a dataset folder.
std::string DatasetImageName(int index);  // "000042.png"
std::string DatasetDepthName(int index);  // "000042.tiff"

// What a DatasetWriter writes into dataset.json besides the frames.
struct DatasetWriterOptions {
  std::string name;  // shown by `viewseq info`; defaults to the folder name
  Camera camera;     // every frame's camera
  bool synthetic = false;
  std::string world;      // synthetic: world name or scene file
  std::string condition;  // synthetic: condition preset name
  std::string units = "m";
  // Extra information kept verbatim under "provenance" (simulator options, seeds).
  std::string provenance_json = "{}";
};

// One frame handed to a DatasetWriter. `image` is CV_8UC3 (BGR) of the camera's size;
// `labels` (CV_8UC1, ObjectClass ids) and `depth` (CV_32FC1, metres along the ray, +inf for
// sky) are optional but must be given for every frame or for none; likewise the ground truth
// and the odometry.
struct DatasetWriterFrame {
  double timestamp = 0;
  cv::Mat image;
  std::optional<Rigid3d> world_from_cam_truth;
  std::optional<OdometrySample> odometry;
  cv::Mat labels;
  cv::Mat depth;
};

// Writes a dataset folder incrementally (the acquisition simulator's output): frames are
// written as they come into a staging folder `<folder>.partial-<random>`, and Finish() writes
// dataset.json, odometry.csv and groundtruth.tum and moves the folder into place. A writer
// destroyed without Finish() (an error, a cancelled job) removes the staging folder and leaves
// any previous dataset at `folder` as it was. Not thread-safe: one thread adds frames.
class DatasetWriter {
 public:
  // Throws OptionsError for an unusable camera, IoError when the staging folder cannot be made.
  DatasetWriter(const std::filesystem::path& folder, DatasetWriterOptions options);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Writes the frame's images. Throws InputError when an image has the wrong size or type or
  // when the frame gives a different set of optional parts than the first one, IoError when a
  // write fails.
  void AddFrame(const DatasetWriterFrame& frame);
  int frame_count() const;

  // Writes the metadata files, moves the folder into place and returns the dataset as
  // ReadDataset would. Throws IoError; InputError when no frame was added.
  Dataset Finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace viewseq

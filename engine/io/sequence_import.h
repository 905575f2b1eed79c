#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/io/dataset.h"
#include "engine/io/pose_logs.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {

// Importers of image sequences recorded elsewhere into a dataset folder (docs/formats.md,
// "Imported sequences"): a folder of images, a video, the EuRoC/ASL layout and the TUM RGB-D
// layout, with an optional odometry or GPS log matched to the frames by timestamp.

struct SequenceImportOptions {
  std::string name;                // dataset name (default: the output folder's name)
  std::optional<Camera> camera;    // overrides the camera found or assumed
  double every_s = 0;              // keep a frame at most every this many seconds (0: all)
  double every_m = 0;              // keep a frame every this many metres travelled (needs poses)
  double start_time_s = 0;         // images, video: the timestamp of the first frame
  double rate_hz = 1;              // images: frames per second
  int max_frames = 0;              // 0: no limit
  std::filesystem::path odometry;  // odometry CSV (timestamp,x,y,yaw), or empty
  std::filesystem::path gps;       // GPS CSV (timestamp,lat,lon[,heading]), or empty

  void Check() const;  // throws OptionsError
};

// What an import did.
struct ImportReport {
  std::string kind;
  int frames_seen = 0;         // frames of the source
  int frames_written = 0;      // frames of the dataset
  int frames_outside_log = 0;  // dropped: no odometry / ground truth at their time
  std::string camera;
  bool has_odometry = false, has_groundtruth = false;
  std::vector<std::string> warnings;
};

// A folder of images (.png, .jpg, .jpeg, .tif, .tiff, .bmp) in name order, frame i at
// start_time_s + i / rate_hz. The camera is equirectangular of the first image's size (which
// must be 2:1) unless options.camera is given; every image must have that size.
ImportReport ImportImageFolder(const std::filesystem::path& folder,
                               const std::filesystem::path& out,
                               const SequenceImportOptions& options, const Progress& progress);

// A video file read with OpenCV (cv::VideoCapture): frame i at start_time_s + i / fps. The
// camera as for ImportImageFolder. Throws InputError when OpenCV cannot open or decode it.
ImportReport ImportVideo(const std::filesystem::path& file, const std::filesystem::path& out,
                         const SequenceImportOptions& options, const Progress& progress);

// The EuRoC/ASL layout: SOURCE/mav0/cam0/data.csv (`#timestamp [ns],filename`), the images in
// cam0/data/, cam0/sensor.yaml (camera_model pinhole, intrinsics, resolution,
// distortion_model radial-tangential, distortion_coefficients, T_BS) and, when present,
// mav0/state_groundtruth_estimate0/data.csv as the ground truth (world_from_body * T_BS,
// interpolated to the image times). SOURCE may also be the mav0 folder itself.
ImportReport ImportEuroc(const std::filesystem::path& source, const std::filesystem::path& out,
                         const SequenceImportOptions& options, const Progress& progress);

// The TUM RGB-D layout: SOURCE/rgb.txt (`timestamp filename`) and, when present,
// SOURCE/groundtruth.txt (TUM trajectory) interpolated to the image times. The benchmark keeps
// the intrinsics outside the folder, so options.camera is required.
ImportReport ImportTumRgbd(const std::filesystem::path& source, const std::filesystem::path& out,
                           const SequenceImportOptions& options, const Progress& progress);

}  // namespace viewseq

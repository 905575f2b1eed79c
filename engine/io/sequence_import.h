#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/io/dataset.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {

// Importers of image sequences recorded elsewhere into a dataset folder (docs/formats.md,
// "Imported sequences"): a folder of images, a video, the EuRoC/ASL layout and the TUM RGB-D
// layout, with an optional odometry or GPS log matched to the frames by timestamp.

// One GPS/RTK fix: WGS84 latitude and longitude in degrees, heading in degrees clockwise from
// north when the receiver gives one.
struct GpsFix {
  double timestamp = 0;
  double latitude_deg = 0, longitude_deg = 0;
  std::optional<double> heading_deg;
};

// A GPS CSV: header `timestamp,lat,lon` or `timestamp,lat,lon,heading`, then one fix per row.
// Throws InputError naming file, line and field for a missing or different header, a row with
// the wrong number of values, a value that is not a finite number, a latitude outside
// [-90, 90] or a longitude outside [-180, 180], decreasing timestamps, no fix at all.
std::vector<GpsFix> ParseGpsCsv(const std::string& text, const std::string& file_name);

// The fixes as planar poses in the local east-north-up tangent plane around the first fix
// (x east, y north, metres; WGS84 ellipsoid, height 0). The yaw (counter-clockwise from east)
// comes from the heading when given, else from the direction of travel to the next fix that
// is more than 0.05 m away (the last direction is kept when standing).
std::vector<OdometrySample> GpsToLocalPoses(const std::vector<GpsFix>& fixes);

// The planar pose at `timestamp`, linear between the two neighbouring samples (the yaw along
// the shorter arc); nullopt outside [first, last] timestamp. Samples must be sorted.
std::optional<OdometrySample> InterpolateOdometry(const std::vector<OdometrySample>& samples,
                                                  double timestamp);
// The same for a trajectory (positions linear, rotations by slerp).
std::optional<Rigid3d> InterpolateTrajectory(const Trajectory& trajectory, double timestamp);

// Throws InputError naming `file` and field `timestamp` when [log_first, log_last] and
// [frames_first, frames_last] do not overlap ("covers 100-200 s, the frames 0-9.5 s").
void RefuseDisjointTimeRanges(double frames_first, double frames_last, double log_first,
                              double log_last, const std::string& file, const std::string& hint);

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

#include "engine/io/sequence_import.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/io/frame_list.h"
#include "engine/io/image_size.h"
#include "engine/io/odometry_io.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

// Opens a video file with the backends that read files (FFmpeg, then GStreamer), never a
// camera backend: with any backend OpenCV also tries gPhoto2, which takes the file name for a
// camera's, probes the USB bus for it and leaks what it found there.
void OpenVideoFile(const std::string& file, cv::VideoCapture& capture) {
  for (int backend : {cv::CAP_FFMPEG, cv::CAP_GSTREAMER}) {
    if (capture.open(file, backend)) return;
  }
}

std::string Seconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

// Converts a decoded image to 8-bit BGR of the camera's size; throws InputError naming it.
cv::Mat ToBgr(const cv::Mat& image, const Camera& camera, const std::string& name) {
  if (image.empty()) throw InputError(name, 0, "image", "cannot be decoded");
  cv::Mat bgr;
  cv::Mat eight = image;
  if (image.depth() == CV_16U) image.convertTo(eight, CV_8U, 1.0 / 256);
  if (eight.depth() != CV_8U) throw InputError(name, 0, "image", "is not an 8- or 16-bit image");
  if (eight.channels() == 1) {
    cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
  } else if (eight.channels() == 4) {
    cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = eight;
  }
  if (bgr.cols != camera.width() || bgr.rows != camera.height()) {
    throw InputError(name, 0, "size",
                     "the image is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                         " but the camera is " + std::to_string(camera.width()) + "x" +
                         std::to_string(camera.height()));
  }
  return bgr;
}

// The camera of an image or video source: options.camera, else equirectangular of the first
// frame's size, which must then be 2:1.
Camera SourceCamera(const SequenceImportOptions& options, int width, int height,
                    const std::string& name) {
  if (options.camera) {
    if (options.camera->width() != width || options.camera->height() != height) {
      throw InputError(name, 0, "size",
                       "is " + std::to_string(width) + "x" + std::to_string(height) +
                           " but --camera is " + options.camera->ToString());
    }
    return *options.camera;
  }
  if (width != 2 * height) {
    throw InputError(name, 0, "size",
                     "is " + std::to_string(width) + "x" + std::to_string(height) +
                         ", not 2:1 as an equirectangular image is (give the camera with "
                         "--camera pinhole:WxH:fx=..,fy=..,cx=..,cy=..)");
  }
  return Camera::Equirectangular(width, height);
}

// The planar poses of --odometry or --gps, or empty.
std::vector<OdometrySample> LoadPoseLog(const SequenceImportOptions& options, std::string* file) {
  if (!options.odometry.empty()) {
    *file = options.odometry.string();
    auto samples = ReadOdometryCsv(options.odometry);
    if (samples.empty()) throw InputError(*file, 2, "timestamp", "has no rows");
    return samples;
  }
  if (!options.gps.empty()) {
    *file = options.gps.string();
    return GpsToLocalPoses(ParseGpsCsv(ReadFileToString(options.gps), *file));
  }
  return {};
}

// Refuses frame times that decrease.
void CheckFrameTimes(const FrameList& list) {
  for (std::size_t i = 1; i < list.timestamps.size(); ++i) {
    if (list.timestamps[i] < list.timestamps[i - 1]) {
      throw InputError(list.names[i], 0, "timestamp",
                       "frame times must not decrease (" + Seconds(list.timestamps[i]) +
                           " s after " + Seconds(list.timestamps[i - 1]) + " s)");
    }
  }
}

// Refuses pose sources that do not overlap the frames' times, and 'every_m' without poses.
void CheckPoseSources(const FrameList& list, const std::vector<OdometrySample>& log,
                      const std::string& log_file, const SequenceImportOptions& options) {
  const double first = list.timestamps.front(), last = list.timestamps.back();
  if (!log.empty()) {
    RefuseDisjointTimeRanges(first, last, log.front().timestamp, log.back().timestamp, log_file,
                             list.kind == "video" || list.kind == "images"
                                 ? " (set the time of the first frame with --start-time)"
                                 : "");
  }
  const bool has_truth = !list.truth.empty();
  if (has_truth) {
    bool any = false;
    for (const auto& t : list.truth) any |= t.has_value();
    if (!any) {
      throw InputError(
          list.truth_file, 0, "timestamp",
          "no pose lies within the frames' times " + Seconds(first) + "-" + Seconds(last) + " s");
    }
  }
  if (options.every_m > 0 && log.empty() && !has_truth) {
    throw OptionsError(
        "option 'every_m' needs poses: an odometry or GPS log or the source's ground truth");
  }
}

DatasetWriterOptions MakeWriterOptions(const FrameList& list, const Camera& camera,
                                       const SequenceImportOptions& options,
                                       const std::string& log_file, nlohmann::json provenance) {
  DatasetWriterOptions writer_options;
  writer_options.name = options.name;
  writer_options.camera = camera;
  provenance["import"] = list.kind;
  if (!log_file.empty()) provenance["pose_log"] = log_file;
  if (options.every_s > 0) provenance["every_s"] = options.every_s;
  if (options.every_m > 0) provenance["every_m"] = options.every_m;
  writer_options.provenance_json = provenance.dump();
  return writer_options;
}

// Gives frame `i` its odometry and ground truth; false when it lies outside the range of either.
bool AttachPoses(const FrameList& list, std::size_t i, const std::vector<OdometrySample>& log,
                 DatasetWriterFrame* frame) {
  if (!log.empty()) {
    frame->odometry = InterpolateOdometry(log, frame->timestamp);
    if (!frame->odometry) return false;
  }
  if (!list.truth.empty()) {
    frame->world_from_cam_truth = list.truth[i];
    if (!frame->world_from_cam_truth) return false;
  }
  return true;
}

// The frame's position on the ground, from its odometry or else its ground truth; false when
// it has neither (and `position` is left as it was).
bool FramePosition(const DatasetWriterFrame& frame, Eigen::Vector2d* position) {
  if (frame.odometry) {
    *position = Eigen::Vector2d(frame.odometry->x, frame.odometry->y);
  } else if (frame.world_from_cam_truth) {
    *position = frame.world_from_cam_truth->translation.head<2>();
  } else {
    return false;
  }
  return true;
}

// The last frame written, which the next one must be far enough from.
struct LastWritten {
  bool written = false;  // none yet
  double time = 0;
  bool has_position = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

// True when a frame at time `t` comes too soon after the last one written (every_s), or too
// near it or without a position to tell (every_m).
bool TooCloseToLast(const LastWritten& last, double t, bool has_position,
                    const Eigen::Vector2d& position, const SequenceImportOptions& options) {
  if (!last.written) return false;
  if (options.every_m > 0) {
    return !has_position || !last.has_position ||
           (position - last.position).norm() < options.every_m;
  }
  return options.every_s > 0 && t - last.time < options.every_s - 1e-9;
}

// Decodes and writes the frames that have poses where poses are given and keep the spacing
// asked for, counting those left out for lying outside the poses' time range.
void WriteChosenFrames(const FrameList& list, const Camera& camera,
                       const SequenceImportOptions& options, const std::vector<OdometrySample>& log,
                       const Progress& progress, DatasetWriter* writer, ImportReport* report) {
  LastWritten last;
  for (std::size_t i = 0; i < list.timestamps.size(); ++i) {
    progress.Update(static_cast<double>(i) / list.timestamps.size(), "importing");
    if (options.max_frames > 0 && writer->frame_count() >= options.max_frames) break;
    const double t = list.timestamps[i];
    DatasetWriterFrame frame;
    frame.timestamp = t;
    if (!AttachPoses(list, i, log, &frame)) {
      ++report->frames_outside_log;
      continue;
    }
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    const bool has_position = FramePosition(frame, &position);
    if (TooCloseToLast(last, t, has_position, position, options)) continue;
    frame.image = ToBgr(list.load(i), camera, list.names[i]);
    writer->AddFrame(frame);
    last.written = true;
    last.time = t;
    last.position = position;
    last.has_position = has_position;
  }
}

bool IsImageExtension(std::string extension) {
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg" ||
         extension == ".tif" || extension == ".tiff" || extension == ".bmp";
}

}  // namespace

// Chooses, decodes and writes the frames: those inside the pose logs' time ranges, at most
// one every `every_s` seconds or every `every_m` metres.
ImportReport WriteFrames(FrameList& list, const Camera& camera, const fs::path& out,
                         const SequenceImportOptions& options, const Progress& progress,
                         nlohmann::json provenance) {
  options.Check();
  ImportReport report;
  report.kind = list.kind;
  report.camera = camera.ToString();
  report.frames_seen = static_cast<int>(list.timestamps.size());
  if (list.timestamps.empty()) throw InputError(list.kind + " source has no frames");
  CheckFrameTimes(list);
  std::string log_file;
  const std::vector<OdometrySample> log = LoadPoseLog(options, &log_file);
  CheckPoseSources(list, log, log_file, options);
  report.has_odometry = !log.empty();
  report.has_groundtruth = !list.truth.empty();

  const DatasetWriterOptions writer_options =
      MakeWriterOptions(list, camera, options, log_file, std::move(provenance));
  DatasetWriter writer(out, writer_options);
  WriteChosenFrames(list, camera, options, log, progress, &writer, &report);
  if (report.frames_outside_log > 0) {
    report.warnings.push_back(
        std::to_string(report.frames_outside_log) + " of " + std::to_string(report.frames_seen) +
        " frames lie outside the time range of " + (log_file.empty() ? list.truth_file : log_file) +
        " and were left out");
    LogWarning(report.warnings.back());
  }
  if (writer.frame_count() == 0) {
    throw InputError(log_file.empty() ? list.truth_file : log_file, 0, "timestamp",
                     "no frame lies within its time range");
  }
  report.frames_written = writer.frame_count();
  progress.Update(1.0, "writing dataset");
  writer.Finish();
  return report;
}

cv::Mat ReadImage(const fs::path& path) {
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), 0, "image", std::string("cannot be decoded: ") + e.what());
  }
  if (image.empty()) throw InputError(path.string(), 0, "image", "cannot be read or decoded");
  return image;
}

void SequenceImportOptions::Check() const {
  CheckOption(every_s >= 0 && std::isfinite(every_s), "every_s", "must not be negative");
  CheckOption(every_m >= 0 && std::isfinite(every_m), "every_m", "must not be negative");
  CheckOption(!(every_s > 0 && every_m > 0), "every_m", "cannot be combined with every_s");
  CheckOption(std::isfinite(start_time_s), "start_time_s", "must be finite");
  CheckOption(rate_hz > 0 && std::isfinite(rate_hz), "rate_hz", "must be positive");
  CheckOption(max_frames >= 0, "max_frames", "must not be negative");
  CheckOption(odometry.empty() || gps.empty(), "gps", "cannot be combined with odometry");
}

ImportReport ImportImageFolder(const fs::path& folder, const fs::path& out,
                               const SequenceImportOptions& options, const Progress& progress) {
  options.Check();
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError(folder.string(), 0, "", "is not a folder");
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && IsImageExtension(entry.path().extension().string())) {
      images.push_back(entry.path());
    }
  }
  if (error) throw IoError("cannot list '" + folder.string() + "': " + error.message());
  if (images.empty()) {
    throw InputError(folder.string(), 0, "", "has no images (.png, .jpg, .jpeg, .tif, .bmp)");
  }
  std::sort(images.begin(), images.end());
  FrameList list;
  list.kind = "images";
  for (std::size_t i = 0; i < images.size(); ++i) {
    list.timestamps.push_back(options.start_time_s + static_cast<double>(i) / options.rate_hz);
    list.names.push_back(images[i].string());
  }
  cv::Size size;
  if (const auto header = ReadImageSize(images[0])) {
    size = *header;
  } else {
    const cv::Mat first = ReadImage(images[0]);
    size = first.size();
  }
  const Camera camera = SourceCamera(options, size.width, size.height, images[0].string());
  list.load = [&](std::size_t i) { return ReadImage(images[i]); };
  return WriteFrames(list, camera, out, options, progress,
                     {{"source", fs::absolute(folder).string()}, {"rate_hz", options.rate_hz}});
}

ImportReport ImportVideo(const fs::path& file, const fs::path& out,
                         const SequenceImportOptions& options, const Progress& progress) {
  options.Check();
  std::error_code error;
  if (!fs::is_regular_file(file, error)) throw InputError(file.string(), 0, "", "is not a file");
  cv::VideoCapture capture;
  try {
    OpenVideoFile(file.string(), capture);
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0, "", std::string("OpenCV cannot open it: ") + e.what());
  }
  if (!capture.isOpened()) {
    throw InputError(file.string(), 0, "",
                     "OpenCV cannot open it as a video (unknown container or codec)");
  }
  const double fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0) || !std::isfinite(fps) || fps > 1000) {
    throw InputError(file.string(), 0, "fps",
                     "the video declares " + FormatDouble(fps) + " frames per second");
  }
  const int width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  const int height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  // The declared frame count of some containers is wrong; count by grabbing (no decoding of
  // the pixels) and reopen.
  std::size_t count = 0;
  while (capture.grab()) {
    ++count;
    if (count % 64 == 0) progress.Update(0, "counting frames");
  }
  capture.release();
  OpenVideoFile(file.string(), capture);
  if (count == 0 || !capture.isOpened()) {
    throw InputError(file.string(), 0, "", "has no frame OpenCV can read");
  }
  const Camera camera = SourceCamera(options, width, height, file.string());
  FrameList list;
  list.kind = "video";
  for (std::size_t i = 0; i < count; ++i) {
    list.timestamps.push_back(options.start_time_s + static_cast<double>(i) / fps);
    list.names.push_back(file.string() + " frame " + std::to_string(i));
  }
  std::size_t next = 0;  // the index of the frame the next grab() returns
  list.load = [&](std::size_t i) {
    while (next <= i) {
      if (!capture.grab()) {
        throw InputError(file.string(), 0, "frame",
                         "frame " + std::to_string(next) + " cannot be read");
      }
      ++next;
    }
    cv::Mat frame;
    if (!capture.retrieve(frame) || frame.empty()) {
      throw InputError(file.string(), 0, "frame",
                       "frame " + std::to_string(i) + " cannot be decoded");
    }
    return frame;
  };
  return WriteFrames(list, camera, out, options, progress,
                     {{"source", fs::absolute(file).string()}, {"fps", fps}});
}

}  // namespace viewseq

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
#include "engine/io/image_size.h"
#include "engine/io/odometry_io.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

std::string Seconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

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

bool IsImageExtension(std::string extension) {
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg" ||
         extension == ".tif" || extension == ".tiff" || extension == ".bmp";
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

// Minimal reader of the YAML subset of EuRoC's sensor.yaml: `key: value` lines, one level of
// nesting by indentation (`T_BS: / data: [...]` becomes `T_BS.data`), bracket lists that may
// span lines, `#` comments and `%YAML` directives.
struct YamlValue {
  std::string text;
  int line = 0;
};
std::map<std::string, YamlValue> ParseSimpleYaml(const std::string& text) {
  std::map<std::string, YamlValue> values;
  const auto lines = SplitLines(text);
  std::string parent;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string line(lines[i]);
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (IsBlank(line) || line[0] == '%' || line.rfind("---", 0) == 0) continue;
    const bool indented = line[0] == ' ' || line[0] == '\t';
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key(SplitAt(line.substr(0, colon), ' ').back());
    std::string value(line.substr(colon + 1));
    const int number = static_cast<int>(i) + 1;
    if (value.find('[') != std::string::npos) {
      while (value.find(']') == std::string::npos && i + 1 < lines.size()) {
        std::string more(lines[++i]);
        const std::size_t h = more.find('#');
        if (h != std::string::npos) more = more.substr(0, h);
        value += " " + more;
      }
    }
    value = std::string(SplitAt(value, '\n').front());  // trimmed of blanks
    if (!indented) parent = key;
    values[indented ? parent + "." + key : key] = {value, number};
  }
  return values;
}

std::vector<double> YamlNumbers(const std::map<std::string, YamlValue>& yaml,
                                const std::string& key, std::size_t count,
                                const std::string& file) {
  const auto found = yaml.find(key);
  if (found == yaml.end()) throw InputError(file, 0, key, "is missing");
  std::string text = found->second.text;
  const std::size_t open = text.find('['), close = text.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open) {
    throw InputError(file, found->second.line, key, "expected a list [a, b, ...]");
  }
  std::vector<double> numbers;
  for (std::string_view item :
       SplitAt(std::string_view(text).substr(open + 1, close - open - 1), ',')) {
    numbers.push_back(ParseFiniteDouble(item, file, found->second.line, key));
  }
  if (numbers.size() != count) {
    throw InputError(
        file, found->second.line, key,
        "expected " + std::to_string(count) + " numbers, found " + std::to_string(numbers.size()));
  }
  return numbers;
}

std::string YamlString(const std::map<std::string, YamlValue>& yaml, const std::string& key,
                       const std::string& file) {
  const auto found = yaml.find(key);
  if (found == yaml.end()) throw InputError(file, 0, key, "is missing");
  std::string text(SplitAt(found->second.text, ',').front());
  if (text.size() >= 2 && (text.front() == '"' || text.front() == '\'')) {
    text = text.substr(1, text.size() - 2);
  }
  return text;
}

// A CSV row split at commas, or nullopt for a comment or blank line.
std::optional<std::vector<std::string_view>> CsvRow(std::string_view line) {
  if (IsBlank(line) || SplitWhitespace(line)[0][0] == '#') return std::nullopt;
  return SplitAt(line, ',');
}

// EuRoC timestamps are integer nanoseconds.
long long ParseNanoseconds(std::string_view token, const std::string& file, int line,
                           const std::string& field) {
  return ParseInteger(token, file, line, field, 0, 0x7fffffffffffffffLL);
}
double NanosecondsToSeconds(long long ns) {
  return static_cast<double>(ns / 1000000000LL) + static_cast<double>(ns % 1000000000LL) * 1e-9;
}

}  // namespace

void SequenceImportOptions::Check() const {
  CheckOption(every_s >= 0 && std::isfinite(every_s), "every_s", "must not be negative");
  CheckOption(every_m >= 0 && std::isfinite(every_m), "every_m", "must not be negative");
  CheckOption(!(every_s > 0 && every_m > 0), "every_m", "cannot be combined with every_s");
  CheckOption(std::isfinite(start_time_s), "start_time_s", "must be finite");
  CheckOption(rate_hz > 0 && std::isfinite(rate_hz), "rate_hz", "must be positive");
  CheckOption(max_frames >= 0, "max_frames", "must not be negative");
  CheckOption(odometry.empty() || gps.empty(), "gps", "cannot be combined with odometry");
}

std::vector<GpsFix> ParseGpsCsv(const std::string& text, const std::string& file_name) {
  const auto lines = SplitLines(text);
  if (lines.empty() || IsBlank(lines[0])) {
    throw InputError(file_name, 1, "header", "missing header line 'timestamp,lat,lon[,heading]'");
  }
  const auto header = SplitAt(lines[0], ',');
  const bool with_heading = header.size() == 4 && header[3] == "heading";
  if (!(header.size() == 3 || with_heading) || header[0] != "timestamp" || header[1] != "lat" ||
      header[2] != "lon") {
    throw InputError(file_name, 1, "header",
                     "expected 'timestamp,lat,lon' or 'timestamp,lat,lon,heading', found '" +
                         std::string(lines[0]) + "'");
  }
  static const char* kFields[] = {"timestamp", "lat", "lon", "heading"};
  const std::size_t columns = with_heading ? 4 : 3;
  std::vector<GpsFix> fixes;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    if (IsBlank(lines[i])) continue;
    const auto fields = SplitAt(lines[i], ',');
    if (fields.size() != columns) {
      throw InputError(file_name, line,
                       fields.size() < columns ? kFields[fields.size()] : kFields[columns - 1],
                       "expected " + std::to_string(columns) + " comma-separated values, found " +
                           std::to_string(fields.size()));
    }
    GpsFix fix;
    fix.timestamp = ParseFiniteDouble(fields[0], file_name, line, "timestamp");
    fix.latitude_deg = ParseFiniteDouble(fields[1], file_name, line, "lat");
    fix.longitude_deg = ParseFiniteDouble(fields[2], file_name, line, "lon");
    if (std::abs(fix.latitude_deg) > 90) {
      throw InputError(file_name, line, "lat",
                       FormatDouble(fix.latitude_deg) + " is outside [-90, 90] degrees");
    }
    if (std::abs(fix.longitude_deg) > 180) {
      throw InputError(file_name, line, "lon",
                       FormatDouble(fix.longitude_deg) + " is outside [-180, 180] degrees");
    }
    if (with_heading) fix.heading_deg = ParseFiniteDouble(fields[3], file_name, line, "heading");
    if (!fixes.empty() && fix.timestamp < fixes.back().timestamp) {
      throw InputError(file_name, line, "timestamp", "timestamps must not decrease");
    }
    fixes.push_back(fix);
  }
  if (fixes.empty()) throw InputError(file_name, 2, "timestamp", "has no fixes");
  return fixes;
}

std::vector<OdometrySample> GpsToLocalPoses(const std::vector<GpsFix>& fixes) {
  // WGS84 geodetic -> ECEF -> east-north-up at the first fix.
  constexpr double a = 6378137.0, f = 1 / 298.257223563;
  const double e2 = f * (2 - f);
  auto ecef = [&](const GpsFix& fix) {
    const double lat = fix.latitude_deg * kPi / 180, lon = fix.longitude_deg * kPi / 180;
    const double n = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    return Eigen::Vector3d(n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
                           n * (1 - e2) * std::sin(lat));
  };
  std::vector<OdometrySample> poses;
  if (fixes.empty()) return poses;
  const double lat0 = fixes[0].latitude_deg * kPi / 180, lon0 = fixes[0].longitude_deg * kPi / 180;
  const Eigen::Vector3d origin = ecef(fixes[0]);
  Eigen::Matrix3d enu_from_ecef;
  enu_from_ecef << -std::sin(lon0), std::cos(lon0), 0, -std::sin(lat0) * std::cos(lon0),
      -std::sin(lat0) * std::sin(lon0), std::cos(lat0), std::cos(lat0) * std::cos(lon0),
      std::cos(lat0) * std::sin(lon0), std::sin(lat0);
  for (const GpsFix& fix : fixes) {
    const Eigen::Vector3d enu = enu_from_ecef * (ecef(fix) - origin);
    OdometrySample s;
    s.timestamp = fix.timestamp;
    s.x = enu.x();
    s.y = enu.y();
    if (fix.heading_deg) s.yaw = WrapAngle(kPi / 2 - *fix.heading_deg * kPi / 180);
    poses.push_back(s);
  }
  // Without a heading: the direction of travel to the next fix far enough away; where the
  // receiver does not move any more, the previous direction.
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (fixes[i].heading_deg) continue;
    bool found = false;
    for (std::size_t j = i + 1; j < poses.size() && !found; ++j) {
      const double dx = poses[j].x - poses[i].x, dy = poses[j].y - poses[i].y;
      if (std::hypot(dx, dy) > 0.05) {
        poses[i].yaw = std::atan2(dy, dx);
        found = true;
      }
    }
    if (!found) poses[i].yaw = i > 0 ? poses[i - 1].yaw : 0.0;
  }
  return poses;
}

std::optional<OdometrySample> InterpolateOdometry(const std::vector<OdometrySample>& samples,
                                                  double timestamp) {
  if (samples.empty() || timestamp < samples.front().timestamp ||
      timestamp > samples.back().timestamp) {
    return std::nullopt;
  }
  const auto after =
      std::lower_bound(samples.begin(), samples.end(), timestamp,
                       [](const OdometrySample& s, double t) { return s.timestamp < t; });
  if (after == samples.begin() || after->timestamp == timestamp) return *after;
  const OdometrySample& a = *(after - 1);
  const OdometrySample& b = *after;
  const double s = (timestamp - a.timestamp) / (b.timestamp - a.timestamp);
  OdometrySample result;
  result.timestamp = timestamp;
  result.x = a.x + s * (b.x - a.x);
  result.y = a.y + s * (b.y - a.y);
  result.yaw = WrapAngle(a.yaw + s * WrapAngle(b.yaw - a.yaw));
  return result;
}

std::optional<Rigid3d> InterpolateTrajectory(const Trajectory& trajectory, double timestamp) {
  if (trajectory.empty() || timestamp < trajectory.front().timestamp ||
      timestamp > trajectory.back().timestamp) {
    return std::nullopt;
  }
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), timestamp,
                       [](const StampedPose& p, double t) { return p.timestamp < t; });
  if (after == trajectory.begin() || after->timestamp == timestamp) return after->world_from_cam;
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  const double s = (timestamp - a.timestamp) / (b.timestamp - a.timestamp);
  return Rigid3d(a.world_from_cam.rotation.slerp(s, b.world_from_cam.rotation),
                 a.world_from_cam.translation +
                     s * (b.world_from_cam.translation - a.world_from_cam.translation));
}

void RefuseDisjointTimeRanges(double frames_first, double frames_last, double log_first,
                              double log_last, const std::string& file, const std::string& hint) {
  if (log_last < frames_first || log_first > frames_last) {
    throw InputError(file, 0, "timestamp",
                     "covers " + Seconds(log_first) + "-" + Seconds(log_last) +
                         " s, which does not overlap the frames' " + Seconds(frames_first) + "-" +
                         Seconds(frames_last) + " s" + hint);
  }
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
    capture.open(file.string());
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
  capture.open(file.string());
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

namespace {

using YamlMap = std::map<std::string, YamlValue>;

// The pinhole camera of EuRoC's cam0/sensor.yaml, with its radial-tangential distortion when
// it gives one.
Camera EurocCamera(const YamlMap& yaml, const std::string& yaml_file) {
  const std::string model = YamlString(yaml, "camera_model", yaml_file);
  if (model != "pinhole") {
    throw InputError(yaml_file, yaml.at("camera_model").line, "camera_model",
                     "'" + model + "' is not supported (only pinhole)");
  }
  const auto intrinsics = YamlNumbers(yaml, "intrinsics", 4, yaml_file);
  const auto resolution = YamlNumbers(yaml, "resolution", 2, yaml_file);
  if (resolution[0] < 1 || resolution[1] < 1 || resolution[0] > 65536 || resolution[1] > 65536 ||
      resolution[0] != std::floor(resolution[0]) || resolution[1] != std::floor(resolution[1])) {
    throw InputError(yaml_file, yaml.at("resolution").line, "resolution",
                     "must be two positive integers");
  }
  if (!(intrinsics[0] > 0) || !(intrinsics[1] > 0)) {
    throw InputError(yaml_file, yaml.at("intrinsics").line, "intrinsics",
                     "focal lengths must be positive");
  }
  // EuRoC's principal point is in pixels with the top-left pixel's centre at 0 (OpenCV's).
  Camera camera = Camera::Pinhole(static_cast<int>(resolution[0]), static_cast<int>(resolution[1]),
                                  intrinsics[0], intrinsics[1], intrinsics[2], intrinsics[3]);
  if (yaml.count("distortion_model")) {
    const std::string distortion = YamlString(yaml, "distortion_model", yaml_file);
    if (distortion != "radial-tangential") {
      throw InputError(yaml_file, yaml.at("distortion_model").line, "distortion_model",
                       "'" + distortion + "' is not supported (only radial-tangential)");
    }
    const auto d = YamlNumbers(yaml, "distortion_coefficients", 4, yaml_file);
    camera = camera.WithDistortion(d[0], d[1], d[2], d[3]);
  }
  return camera;
}

// The camera's pose on the body (T_BS of sensor.yaml), or the identity without one.
Rigid3d EurocBodyFromCam(const YamlMap& yaml, const std::string& yaml_file) {
  Rigid3d body_from_cam;
  if (yaml.count("T_BS.data")) {
    const auto t = YamlNumbers(yaml, "T_BS.data", 16, yaml_file);
    Eigen::Matrix3d r;
    r << t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10];
    const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
    if (orthogonality > 1e-3 || r.determinant() < 0) {
      throw InputError(yaml_file, yaml.at("T_BS.data").line, "T_BS.data",
                       "its rotation is not a rotation");
    }
    body_from_cam = Rigid3d(r, Eigen::Vector3d(t[3], t[7], t[11]));
  }
  return body_from_cam;
}

// The images listed in cam0/data.csv: their times (in `list` as seconds, in `image_ns` as
// the integer nanoseconds of the file), names and paths.
void ReadEurocImageList(const fs::path& csv, const fs::path& cam, FrameList* list,
                        std::vector<fs::path>* images, std::vector<long long>* image_ns) {
  std::error_code error;
  const std::string file = csv.string();
  const std::string text = ReadFileToString(csv);
  const auto lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const auto row = CsvRow(lines[i]);
    if (!row) continue;
    if (row->size() != 2) {
      throw InputError(
          file, line, row->size() < 2 ? "filename" : "filename",
          "expected 'timestamp [ns],filename', found " + std::to_string(row->size()) + " values");
    }
    image_ns->push_back(ParseNanoseconds((*row)[0], file, line, "timestamp"));
    list->timestamps.push_back(NanosecondsToSeconds(image_ns->back()));
    const fs::path image = cam / "data" / std::string((*row)[1]);
    if (!fs::is_regular_file(image, error)) {
      throw InputError(file, line, "filename", "image '" + image.string() + "' is missing");
    }
    images->push_back(image);
    list->names.push_back(image.string());
  }
  if (images->empty()) throw InputError(file, 0, "", "lists no image");
}

// The body poses of state_groundtruth_estimate0/data.csv, timed in seconds since the first
// image.
Trajectory ReadEurocBodyTrajectory(const std::string& file, const std::string& text,
                                   long long first_image_ns) {
  Trajectory body;
  const auto lines = SplitLines(text);
  static const char* kFields[] = {"timestamp", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z",
                                  "q_RS_w",    "q_RS_x",   "q_RS_y",   "q_RS_z"};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const auto row = CsvRow(lines[i]);
    if (!row) continue;
    if (row->size() < 8) {
      throw InputError(file, line, kFields[row->size()],
                       "expected at least 8 values (timestamp, position, quaternion w x y z), "
                       "found " +
                           std::to_string(row->size()));
    }
    double v[8];
    v[0] =
        NanosecondsToSeconds(ParseNanoseconds((*row)[0], file, line, "timestamp") - first_image_ns);
    for (int k = 1; k < 8; ++k) v[k] = ParseFiniteDouble((*row)[k], file, line, kFields[k]);
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    if (q.norm() < 1e-9) throw InputError(file, line, "q_RS_w", "quaternion has zero norm");
    if (!body.empty() && v[0] < body.back().timestamp) {
      throw InputError(file, line, "timestamp", "timestamps must not decrease");
    }
    body.push_back({v[0], Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  if (body.empty()) throw InputError(file, 0, "", "has no pose");
  return body;
}

// The ground truth of every image: the body poses interpolated at its time, moved to the camera.
void AddEurocTruth(const fs::path& truth_path, const std::vector<long long>& image_ns,
                   const Rigid3d& body_from_cam, FrameList* list) {
  const std::string file = truth_path.string();
  list->truth_file = file;
  const std::string text = ReadFileToString(truth_path);
  const Trajectory body = ReadEurocBodyTrajectory(file, text, image_ns.front());
  const double origin = list->timestamps.front();
  RefuseDisjointTimeRanges(list->timestamps.front(), list->timestamps.back(),
                           origin + body.front().timestamp, origin + body.back().timestamp, file,
                           "");
  for (long long ns : image_ns) {
    const auto world_from_body =
        InterpolateTrajectory(body, NanosecondsToSeconds(ns - image_ns.front()));
    list->truth.push_back(world_from_body ? std::optional<Rigid3d>(*world_from_body * body_from_cam)
                                          : std::nullopt);
  }
}

}  // namespace

ImportReport ImportEuroc(const fs::path& source, const fs::path& out,
                         const SequenceImportOptions& options, const Progress& progress) {
  options.Check();
  std::error_code error;
  const fs::path mav = fs::is_directory(source / "mav0", error) ? source / "mav0" : source;
  const fs::path cam = mav / "cam0";
  const fs::path csv = cam / "data.csv";
  const fs::path yaml_path = cam / "sensor.yaml";
  if (!fs::is_regular_file(csv, error)) {
    throw InputError(csv.string(), 0, "",
                     "is missing: not a EuRoC/ASL folder (mav0/cam0/data.csv)");
  }
  const std::string yaml_file = yaml_path.string();
  const auto yaml = ParseSimpleYaml(ReadFileToString(yaml_path));
  Camera camera = EurocCamera(yaml, yaml_file);
  if (options.camera) camera = *options.camera;
  const Rigid3d body_from_cam = EurocBodyFromCam(yaml, yaml_file);

  FrameList list;
  list.kind = "euroc";
  std::vector<fs::path> images;
  // Interpolation in seconds since the first image, computed from the integer nanoseconds:
  // absolute times of 1.4e9 s as doubles resolve only 0.24 microseconds.
  std::vector<long long> image_ns;
  ReadEurocImageList(csv, cam, &list, &images, &image_ns);
  const fs::path truth_path = mav / "state_groundtruth_estimate0" / "data.csv";
  if (fs::is_regular_file(truth_path, error)) {
    AddEurocTruth(truth_path, image_ns, body_from_cam, &list);
  }
  list.load = [&](std::size_t i) { return ReadImage(images[i]); };
  return WriteFrames(list, camera, out, options, progress,
                     {{"source", fs::absolute(source).string()}});
}

ImportReport ImportTumRgbd(const fs::path& source, const fs::path& out,
                           const SequenceImportOptions& options, const Progress& progress) {
  options.Check();
  std::error_code error;
  if (!options.camera) {
    throw OptionsError(
        "option 'camera' is required: the TUM RGB-D folders hold no intrinsics (freiburg3: "
        "pinhole:640x480:fx=535.4,fy=539.2,cx=320.1,cy=247.6)");
  }
  const fs::path rgb = source / "rgb.txt";
  if (!fs::is_regular_file(rgb, error)) {
    throw InputError(rgb.string(), 0, "", "is missing: not a TUM RGB-D folder");
  }
  FrameList list;
  list.kind = "tum";
  std::vector<fs::path> images;
  {
    const std::string file = rgb.string();
    const std::string text = ReadFileToString(rgb);
    const auto lines = SplitLines(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const int line = static_cast<int>(i) + 1;
      if (IsBlank(lines[i])) continue;
      const auto fields = SplitWhitespace(lines[i]);
      if (fields[0][0] == '#') continue;
      if (fields.size() != 2) {
        throw InputError(
            file, line, fields.size() < 2 ? "filename" : "filename",
            "expected 'timestamp filename', found " + std::to_string(fields.size()) + " values");
      }
      list.timestamps.push_back(ParseFiniteDouble(fields[0], file, line, "timestamp"));
      const fs::path image = source / std::string(fields[1]);
      if (!fs::is_regular_file(image, error)) {
        throw InputError(file, line, "filename", "image '" + image.string() + "' is missing");
      }
      images.push_back(image);
      list.names.push_back(image.string());
    }
    if (images.empty()) throw InputError(file, 0, "", "lists no image");
  }
  const fs::path truth_path = source / "groundtruth.txt";
  if (fs::is_regular_file(truth_path, error)) {
    list.truth_file = truth_path.string();
    const Trajectory truth = ReadTumTrajectory(truth_path);
    if (truth.empty()) throw InputError(list.truth_file, 0, "", "has no pose");
    RefuseDisjointTimeRanges(list.timestamps.front(), list.timestamps.back(),
                             truth.front().timestamp, truth.back().timestamp, list.truth_file, "");
    for (double t : list.timestamps) list.truth.push_back(InterpolateTrajectory(truth, t));
  }
  list.load = [&](std::size_t i) { return ReadImage(images[i]); };
  return WriteFrames(list, *options.camera, out, options, progress,
                     {{"source", fs::absolute(source).string()}});
}

}  // namespace viewseq

// The importers of the benchmarks' layouts: EuRoC/ASL and TUM RGB-D.
#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/frame_list.h"
#include "engine/io/sequence_import.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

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

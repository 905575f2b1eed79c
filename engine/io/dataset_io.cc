#include "engine/io/dataset_io.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/depth_image.h"
#include "engine/io/json_util.h"
#include "engine/io/odometry_io.h"
#include "engine/io/strecha_io.h"
#include "engine/io/text_fields.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

constexpr const char* kDatasetFormatName = "viewseq-dataset";
// Timestamps are written with 6 decimals.
constexpr double kTimestampTolerance = 2e-6;

std::string Numbered(int index, const char* extension) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06d.%s", index, extension);
  return buffer;
}

// The line number of the `index`-th pose line of a TUM file (skipping blanks and comments).
int TumLineOfPose(const std::string& text, std::size_t index) {
  const auto lines = SplitLines(text);
  std::size_t pose = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto fields = SplitWhitespace(lines[i]);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (pose++ == index) return static_cast<int>(i) + 1;
  }
  return 0;
}

void RequireFile(const fs::path& path, const std::string& what) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path.string(), 0, "", what + " is missing");
  }
}

// What dataset.json says about the files of the frames.
struct FrameFiles {
  int count = 0;
  std::string image_format;  // png or jpg
  bool has_labels = false;
  bool has_depth = false;
};

// The fields of dataset.json other than the frames' timestamps: the format, the camera, units
// and provenance, into `dataset`; returns what it says of the frames' files.
FrameFiles ReadDatasetFields(const JsonView& view, const std::string& file, Dataset& dataset) {
  if (!view.IsObject()) view.Fail("must be a JSON object");
  if (view.String("format") != kDatasetFormatName) {
    view.Fail("format", "must be \"" + std::string(kDatasetFormatName) + "\"");
  }
  const int version = view.Int("version");
  if (version != kDatasetFormatVersion) {
    view.Fail("version", "version " + std::to_string(version) +
                             " is not supported (this build reads version " +
                             std::to_string(kDatasetFormatVersion) + ")");
  }
  dataset.name = view.StringOr("name", dataset.root.filename().string());
  try {
    dataset.camera = Camera::Parse(view.String("camera"));
  } catch (const InputError& e) {
    throw InputError(file, 0, "camera", e.what());
  }
  FrameFiles frames;
  frames.count = view.Int("frames");
  if (frames.count < 1) view.Fail("frames", "must be at least 1");
  dataset.units = view.StringOr("units", "m");
  if (dataset.units != "m") view.Fail("units", "only metres (\"m\") are supported");
  dataset.synthetic = view.BoolOr("synthetic", false);
  dataset.world = view.StringOr("world", "");
  dataset.condition = view.StringOr("condition", "");
  frames.image_format = view.StringOr("image_format", "png");
  if (frames.image_format != "png" && frames.image_format != "jpg") {
    view.Fail("image_format", "must be \"png\" or \"jpg\"");
  }
  frames.has_labels = view.BoolOr("has_labels", false);
  frames.has_depth = view.BoolOr("has_depth", false);
  return frames;
}

// The frames and their image, label and depth files, which must all be there; one image more
// than declared means the count is wrong.
void ListFrames(const JsonView& view, const FrameFiles& files, Dataset& dataset) {
  const fs::path& root = dataset.root;
  const char* extension = files.image_format.c_str();
  // The declared count is checked against the images really there before anything is
  // allocated for it: a count of millions with three images fails at the fourth image.
  for (int i = 0; i < files.count; ++i) {
    RequireFile(root / "images" / Numbered(i, extension), "image of frame " + std::to_string(i));
  }
  dataset.frames.resize(static_cast<std::size_t>(files.count));
  for (int i = 0; i < files.count; ++i) {
    DatasetFrame& frame = dataset.frames[static_cast<std::size_t>(i)];
    frame.index = i;
    frame.image_path = root / "images" / Numbered(i, extension);
    if (files.has_labels) {
      frame.label_path = root / "labels" / DatasetImageName(i);
      RequireFile(*frame.label_path, "label image of frame " + std::to_string(i));
    }
    if (files.has_depth) {
      frame.depth_path = root / "depth" / DatasetDepthName(i);
      RequireFile(*frame.depth_path, "depth image of frame " + std::to_string(i));
    }
  }
  const fs::path extra = root / "images" / Numbered(files.count, extension);
  std::error_code error;
  if (fs::exists(extra, error)) {
    view.Fail("frames", "declares " + std::to_string(files.count) + " frames but '" +
                            extra.filename().string() + "' exists");
  }
}

// dataset.json's "timestamps", one per frame, when it has them.
std::optional<std::vector<double>> ReadTimestamps(const JsonView& view, int frame_count) {
  if (!view.Has("timestamps")) return std::nullopt;
  const JsonView list = view.Array("timestamps");
  if (list.size() != static_cast<std::size_t>(frame_count)) {
    list.Fail("has " + std::to_string(list.size()) + " entries for " + std::to_string(frame_count) +
              " frames");
  }
  std::vector<double> timestamps(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) timestamps[i] = list.DoubleAt(i);
  return timestamps;
}

// A timestamp of frame `i` read from `where` (line `line`) must be dataset.json's, if any.
void CheckTimestamp(const std::optional<std::vector<double>>& timestamps, std::size_t i, double t,
                    const std::string& where, int line) {
  if (!timestamps) return;
  const double expected = (*timestamps)[i];
  if (std::abs(t - expected) > kTimestampTolerance * std::max(1.0, std::abs(t))) {
    throw InputError(where, line, "timestamp",
                     FormatDouble(t) + " differs from frame " + std::to_string(i) +
                         "'s timestamp " + FormatDouble(expected) + " in dataset.json");
  }
}

// odometry.csv, when there: one row per frame.
void AddOdometry(const std::optional<std::vector<double>>& timestamps, Dataset& dataset) {
  const fs::path odometry_path = dataset.root / "odometry.csv";
  std::error_code error;
  if (!fs::exists(odometry_path, error)) return;
  const auto samples = ReadOdometryCsv(odometry_path);
  if (samples.size() != dataset.frames.size()) {
    throw InputError(odometry_path.string(), static_cast<int>(samples.size()) + 1, "rows",
                     std::to_string(samples.size()) + " rows for " +
                         std::to_string(dataset.frames.size()) + " frames");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    CheckTimestamp(timestamps, i, samples[i].timestamp, odometry_path.string(),
                   static_cast<int>(i) + 2);
    dataset.frames[i].odometry = samples[i];
    if (!timestamps) dataset.frames[i].timestamp = samples[i].timestamp;
  }
}

// groundtruth.tum, when there: one pose per frame.
void AddGroundTruth(const std::optional<std::vector<double>>& timestamps, Dataset& dataset) {
  const fs::path truth_path = dataset.root / "groundtruth.tum";
  std::error_code error;
  if (!fs::exists(truth_path, error)) return;
  const std::string text = ReadFileToString(truth_path);
  const Trajectory truth = ParseTumTrajectory(text, truth_path.string());
  if (truth.size() != dataset.frames.size()) {
    throw InputError(truth_path.string(), 0, "poses",
                     std::to_string(truth.size()) + " poses for " +
                         std::to_string(dataset.frames.size()) + " frames");
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    CheckTimestamp(timestamps, i, truth[i].timestamp, truth_path.string(), TumLineOfPose(text, i));
    dataset.frames[i].world_from_cam_truth = truth[i].world_from_cam;
    if (!timestamps && !dataset.frames[i].odometry) {
      dataset.frames[i].timestamp = truth[i].timestamp;
    }
  }
}

Dataset ReadDatasetFolder(const fs::path& root) {
  const fs::path json_path = root / "dataset.json";
  const std::string file = json_path.string();
  const nlohmann::json json = ReadJsonFile(json_path);
  const JsonView view(json, file);
  Dataset dataset;
  dataset.root = root;
  const FrameFiles files = ReadDatasetFields(view, file, dataset);
  ListFrames(view, files, dataset);
  const std::optional<std::vector<double>> timestamps = ReadTimestamps(view, files.count);
  AddOdometry(timestamps, dataset);
  AddGroundTruth(timestamps, dataset);
  // dataset.json's timestamps, else the odometry's or the ground truth's, else the index.
  for (std::size_t i = 0; i < dataset.frames.size(); ++i) {
    if (timestamps) {
      dataset.frames[i].timestamp = (*timestamps)[i];
    } else if (!dataset.frames[i].odometry && !dataset.frames[i].world_from_cam_truth) {
      dataset.frames[i].timestamp = static_cast<double>(i);
    }
  }
  return dataset;
}

}  // namespace

std::string DatasetImageName(int index) { return Numbered(index, "png"); }
std::string DatasetDepthName(int index) { return Numbered(index, "tiff"); }

bool IsDatasetFolder(const fs::path& folder) {
  std::error_code error;
  return fs::is_regular_file(folder / "dataset.json", error);
}

Dataset ReadDataset(const fs::path& folder) {
  std::error_code error;
  const fs::path root = fs::absolute(folder, error).lexically_normal();
  if (!fs::exists(root, error)) throw InputError(root.string(), 0, "", "does not exist");
  if (!fs::is_directory(root, error)) {
    throw InputError(root.string(), 0, "", "is not a folder (expected a dataset or Strecha scene)");
  }
  if (IsDatasetFolder(root)) {
    return NameInputOnBadAlloc((root / "dataset.json").string(),
                               [&] { return ReadDatasetFolder(root); });
  }
  if (IsStrechaScene(root)) {
    return NameInputOnBadAlloc(root.string(), [&] { return ReadStrechaScene(root); });
  }
  throw InputError(root.string(), 0, "",
                   "is neither a dataset (no dataset.json) nor a Strecha scene (cameras/ and "
                   "images/)");
}

struct DatasetWriter::State {
  fs::path folder;
  DatasetWriterOptions options;
  nlohmann::json provenance;
  AtomicDirectory directory;
  std::vector<double> timestamps;
  Trajectory truth;
  std::vector<OdometrySample> odometry;
  bool has_truth = false, has_odometry = false, has_labels = false, has_depth = false;
  bool finished = false;

  State(const fs::path& f, DatasetWriterOptions o)
      : folder(fs::absolute(f).lexically_normal()), options(std::move(o)), directory(folder) {}
};

DatasetWriter::DatasetWriter(const fs::path& folder, DatasetWriterOptions options) {
  if (options.camera.width() < 1 || options.camera.height() < 1) {
    throw OptionsError("option 'camera' must have a positive image size");
  }
  if (options.units != "m") throw OptionsError("option 'units' must be \"m\"");
  nlohmann::json provenance;
  try {
    provenance =
        nlohmann::json::parse(options.provenance_json.empty() ? "{}" : options.provenance_json);
  } catch (const nlohmann::json::parse_error& e) {
    throw OptionsError(std::string("option 'provenance_json' is not valid JSON: ") + e.what());
  }
  state_ = std::make_unique<State>(folder, std::move(options));
  state_->provenance = std::move(provenance);
  std::error_code error;
  const fs::path images = state_->directory.staging() / "images";
  fs::create_directory(images, error);
  if (error) throw IoError("cannot create '" + images.string() + "': " + error.message());
}

DatasetWriter::~DatasetWriter() = default;

int DatasetWriter::frame_count() const { return static_cast<int>(state_->timestamps.size()); }

void DatasetWriter::AddFrame(const DatasetWriterFrame& frame) {
  State& s = *state_;
  if (s.finished) throw IoError("DatasetWriter: frame added after Finish()");
  const int index = frame_count();
  const std::string where = "frame " + std::to_string(index);
  const cv::Size size(s.options.camera.width(), s.options.camera.height());
  auto check_image = [&](const cv::Mat& image, int type, const char* field) {
    if (image.type() != type || image.size() != size) {
      throw InputError("", 0, std::string(field),
                       where + ": expected a " + std::to_string(size.width) + "x" +
                           std::to_string(size.height) + " image of type " + std::to_string(type) +
                           ", got " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + " of type " + std::to_string(image.type()));
    }
  };
  check_image(frame.image, CV_8UC3, "image");
  const bool truth = frame.world_from_cam_truth.has_value();
  const bool odometry = frame.odometry.has_value();
  const bool labels = !frame.labels.empty();
  const bool depth = !frame.depth.empty();
  if (index == 0) {
    s.has_truth = truth;
    s.has_odometry = odometry;
    s.has_labels = labels;
    s.has_depth = depth;
    std::error_code error;
    if (labels) fs::create_directory(s.directory.staging() / "labels", error);
    if (depth) fs::create_directory(s.directory.staging() / "depth", error);
    if (error) throw IoError("cannot create folders in '" + s.directory.staging().string() + "'");
  } else if (truth != s.has_truth || odometry != s.has_odometry || labels != s.has_labels ||
             depth != s.has_depth) {
    throw InputError("", 0, "frame",
                     where +
                         " gives a different set of ground truth / odometry / labels / "
                         "depth than frame 0");
  }
  if (labels) check_image(frame.labels, CV_8UC1, "labels");
  if (depth) check_image(frame.depth, CV_32FC1, "depth");
  if (!std::isfinite(frame.timestamp)) throw InputError("", 0, "timestamp", where + ": not finite");
  if (index > 0 && frame.timestamp < s.timestamps.back()) {
    throw InputError("", 0, "timestamp", where + ": timestamps must not decrease");
  }
  if (truth && !frame.world_from_cam_truth->IsFinite()) {
    throw InputError("", 0, "world_from_cam_truth", where + ": not finite");
  }
  auto write = [&](const fs::path& path, const cv::Mat& image) {
    bool ok = false;
    try {
      ok = cv::imwrite(path.string(), image);
    } catch (const cv::Exception& e) {
      throw IoError("cannot write '" + path.string() + "': " + e.what());
    }
    if (!ok) throw IoError("cannot write '" + path.string() + "'");
  };
  const fs::path staging = s.directory.staging();
  write(staging / "images" / DatasetImageName(index), frame.image);
  if (labels) write(staging / "labels" / DatasetImageName(index), frame.labels);
  if (depth) WriteDepthImage(staging / "depth" / DatasetDepthName(index), frame.depth);
  s.timestamps.push_back(frame.timestamp);
  if (truth) s.truth.push_back({frame.timestamp, *frame.world_from_cam_truth});
  if (odometry) {
    OdometrySample sample = *frame.odometry;
    sample.timestamp = frame.timestamp;
    s.odometry.push_back(sample);
  }
}

Dataset DatasetWriter::Finish() {
  State& s = *state_;
  if (s.finished) throw IoError("DatasetWriter: Finish() called twice");
  if (s.timestamps.empty()) throw InputError("", 0, "frames", "a dataset needs at least one frame");
  const fs::path staging = s.directory.staging();
  nlohmann::json json;
  json["format"] = kDatasetFormatName;
  json["version"] = kDatasetFormatVersion;
  json["name"] = s.options.name.empty() ? s.folder.filename().string() : s.options.name;
  json["camera"] = s.options.camera.ToString();
  json["frames"] = frame_count();
  json["units"] = s.options.units;
  json["image_format"] = "png";
  json["synthetic"] = s.options.synthetic;
  if (!s.options.world.empty()) json["world"] = s.options.world;
  if (!s.options.condition.empty()) json["condition"] = s.options.condition;
  json["has_labels"] = s.has_labels;
  json["has_depth"] = s.has_depth;
  json["has_odometry"] = s.has_odometry;
  json["has_groundtruth"] = s.has_truth;
  // Rounded like the CSV and TUM files so that the reader's consistency check holds exactly.
  nlohmann::json timestamps = nlohmann::json::array();
  for (double t : s.timestamps) timestamps.push_back(std::round(t * 1e6) / 1e6);
  json["timestamps"] = timestamps;
  json["provenance"] = s.provenance;
  if (s.has_odometry) WriteOdometryCsv(staging / "odometry.csv", s.odometry);
  if (s.has_truth) WriteTumTrajectory(staging / "groundtruth.tum", s.truth);
  WriteJsonFileAtomically(staging / "dataset.json", json);
  s.directory.Commit();
  s.finished = true;
  return ReadDataset(s.folder);
}

}  // namespace viewseq

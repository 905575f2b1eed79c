#include "engine/package/navigation_run.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/io/odometry_io.h"
#include "engine/io/text_fields.h"
#include "engine/package/package_export.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

bool IsImageFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff";
}

std::vector<fs::path> ImagesIn(const fs::path& folder) {
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());
  return images;
}

// A location given as its id ("P03") or its index ("3"); nullopt when neither.
std::optional<int> LocationByName(const RoutePackageManifest& m, std::string_view text) {
  for (const PackageLocation& l : m.locations) {
    if (l.name == text) return l.id;
  }
  if (text.empty() || text.size() > 9) return std::nullopt;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  const int index = std::stoi(std::string(text));
  if (index < static_cast<int>(m.locations.size())) return index;
  return std::nullopt;
}

// Ground truth of a posed frame: the nearest location facing the same way.
std::optional<int> TruthFromPose(const RoutePackageManifest& m, const Rigid3d& world_from_cam,
                                 const NavigationInputOptions& options) {
  const double heading = HeadingOfCamera(world_from_cam);
  std::optional<int> best;
  double best_distance = options.truth_radius_m;
  for (const PackageLocation& l : m.locations) {
    const Eigen::Vector2d d = (world_from_cam.translation - l.world_from_cam.translation).head<2>();
    const double turn = std::abs(WrapAngle(heading - l.heading_rad));
    if (d.norm() <= best_distance && turn <= DegToRad(options.truth_max_heading_deg)) {
      best = l.id;
      best_distance = d.norm();
    }
  }
  return best;
}

void ApplyTruthCsv(const fs::path& csv, const RoutePackageManifest& m,
                   std::vector<NavigationInput>& inputs) {
  const std::string file = csv.string();
  const std::string text = ReadFileToString(csv);
  const auto lines = SplitLines(text);
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    by_name[inputs[i].name] = i;
    by_name[inputs[i].image_path.filename().string()] = i;
  }
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const int line = static_cast<int>(n) + 1;
    if (IsBlank(lines[n])) continue;
    const auto fields = SplitAt(lines[n], ',');
    if (n == 0 && fields.size() == 2 && fields[0] == "frame" && fields[1] == "location") continue;
    if (fields.size() != 2) throw InputError(file, line, "row", "expected frame,location");
    std::size_t index = 0;
    auto named = by_name.find(std::string(fields[0]));
    if (named != by_name.end()) {
      index = named->second;
    } else {
      index = static_cast<std::size_t>(ParseInteger(fields[0], file, line, "frame", 0,
                                                    static_cast<long long>(inputs.size()) - 1));
    }
    const auto location = LocationByName(m, fields[1]);
    if (!location) {
      throw InputError(file, line, "location",
                       "'" + std::string(fields[1]) + "' is not a location of the package");
    }
    inputs[index].true_location = *location;
  }
}

}  // namespace

void NavigationInputOptions::Check() const {
  CheckOption(truth_radius_m > 0, "truth_radius_m", "must be positive");
  CheckOption(truth_max_heading_deg > 0 && truth_max_heading_deg <= 180, "truth_max_heading_deg",
              "must be in (0, 180]");
}

std::vector<NavigationInput> ListNavigationInputs(const fs::path& folder,
                                                  const RoutePackageManifest& manifest,
                                                  const fs::path& odometry_csv,
                                                  const fs::path& truth_csv,
                                                  const NavigationInputOptions& options) {
  options.Check();
  if (!fs::is_directory(folder)) throw IoError(folder.string() + ": not a folder");
  std::vector<NavigationInput> inputs;
  if (IsDatasetFolder(folder)) {
    const Dataset dataset = ReadDataset(folder);
    for (const DatasetFrame& frame : dataset.frames) {
      NavigationInput input;
      input.image_path = frame.image_path;
      input.name = fs::relative(frame.image_path, folder).generic_string();
      input.odometry = frame.odometry;
      if (frame.world_from_cam_truth) {
        input.true_location = TruthFromPose(manifest, *frame.world_from_cam_truth, options);
      }
      inputs.push_back(std::move(input));
    }
  } else {
    std::vector<std::pair<int, fs::path>> location_folders;
    bool other_folders = false;
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (!entry.is_directory()) continue;
      const auto location = LocationByName(manifest, entry.path().filename().string());
      if (location) {
        location_folders.push_back({*location, entry.path()});
      } else {
        other_folders = true;
      }
    }
    if (!location_folders.empty()) {
      if (other_folders) {
        throw InputError(folder.string(), 0, "folders",
                         "mixes location folders with folders that name no package location");
      }
      std::sort(location_folders.begin(), location_folders.end());
      for (const auto& [location, sub] : location_folders) {
        for (const fs::path& image : ImagesIn(sub)) {
          inputs.push_back(
              {fs::relative(image, folder).generic_string(), image, std::nullopt, location});
        }
      }
    } else {
      for (const fs::path& image : ImagesIn(folder)) {
        inputs.push_back({image.filename().string(), image, std::nullopt, std::nullopt});
      }
    }
  }
  if (inputs.empty()) throw InputError(folder.string(), 0, "images", "no images found");
  if (!odometry_csv.empty()) {
    const std::vector<OdometrySample> odometry = ReadOdometryCsv(odometry_csv);
    if (odometry.size() != inputs.size()) {
      throw InputError(odometry_csv.string(), 0, "rows",
                       "has " + std::to_string(odometry.size()) + " rows for " +
                           std::to_string(inputs.size()) + " images");
    }
    for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].odometry = odometry[i];
  }
  if (!truth_csv.empty()) ApplyTruthCsv(truth_csv, manifest, inputs);
  return inputs;
}

LocalizeResult LocalizeSequence(RouteNavigator& navigator,
                                const std::vector<NavigationInput>& inputs,
                                const LocalizeOptions& options, const Progress& progress) {
  options.Check();
  navigator.Reset();
  LocalizeResult result;
  result.inputs = inputs;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<double>> scored_beliefs;
  std::vector<int> scored_truth;
  bool warned_panorama = false;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    progress.Update(static_cast<double>(i) / inputs.size(), "localizing");
    const NavigationInput& input = inputs[i];
    const cv::Mat image = cv::imread(input.image_path.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      throw InputError(input.image_path.string(), 0, "image", "cannot be decoded as an image");
    }
    double yaw = 0;
    if (options.cut_along_route && input.odometry && !result.steps.empty()) {
      // Look along the route at the location the robot most likely is at.
      yaw = WrapAngle(navigator.LocationHeading(result.steps.back().best_location) -
                      input.odometry->yaw);
    }
    const Camera& camera = navigator.manifest().camera;
    if (!warned_panorama && image.cols == 2 * image.rows &&
        !(image.cols == camera.width() && image.rows == camera.height())) {
      // A 2:1 image is cut as an equirectangular panorama; say so, once, in case it is a
      // pinhole image of that shape.
      LogWarning(input.image_path.string() + ": " + std::to_string(image.cols) + "x" +
                 std::to_string(image.rows) +
                 " images are taken as equirectangular panoramas (2:1) and cut to the package "
                 "camera " +
                 camera.ToString());
      warned_panorama = true;
    }
    cv::Mat prepared;
    try {
      prepared = navigator.PrepareImage(image, yaw);
    } catch (const InputError& e) {
      // The navigator knows the image, not its file.
      throw InputError(input.image_path.string(), 0, "image", e.what());
    }
    result.steps.push_back(navigator.Step(prepared));
    if (input.true_location) {
      scored_beliefs.push_back(result.steps.back().belief);
      scored_truth.push_back(*input.true_location);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.scored_inputs = static_cast<int>(scored_truth.size());
  if (!scored_truth.empty()) {
    const MarkovFilterOptions filter = FilterOptionsFromJson(
        navigator.manifest().localization.value("filter", nlohmann::json()), "route package");
    result.metrics = ComputeLocalizationMetrics(
        scored_beliefs, scored_truth, static_cast<int>(navigator.manifest().locations.size()),
        filter.nonzero_epsilon);
  }
  progress.Update(1.0, "localizing");
  return result;
}

void WriteLocalizeCsv(const fs::path& path, const LocalizeResult& result,
                      const RoutePackageManifest& manifest) {
  std::ostringstream out;
  out << "frame,image,best_location,best_id,best_belief,true_location";
  for (const PackageLocation& l : manifest.locations) out << ",belief_" << l.name;
  out << "\n";
  for (std::size_t i = 0; i < result.steps.size(); ++i) {
    const NavigationStep& s = result.steps[i];
    std::string name = result.inputs[i].name;
    std::replace(name.begin(), name.end(), ',', '_');
    out << i << "," << name << "," << s.best_location << ","
        << manifest.locations.at(static_cast<std::size_t>(s.best_location)).name << ","
        << FormatDouble(s.best_belief) << "," << result.inputs[i].true_location.value_or(-1);
    for (double b : s.belief) out << "," << FormatDouble(b);
    out << "\n";
  }
  WriteFileAtomically(path, out.str());
}

std::string DescribeLocalizeResult(const LocalizeResult& result,
                                   const RoutePackageManifest& manifest) {
  std::ostringstream out;
  char line[256];
  std::snprintf(
      line, sizeof(line), "localized %zu frames against %zu locations in %.2f s (%.1f frames/s)\n",
      result.steps.size(), manifest.locations.size(), result.seconds, result.FramesPerSecond());
  out << line;
  if (!result.steps.empty()) {
    const NavigationStep& last = result.steps.back();
    std::snprintf(line, sizeof(line), "final estimate   %s (belief %.3f)\n",
                  manifest.locations.at(static_cast<std::size_t>(last.best_location)).name.c_str(),
                  last.best_belief);
    out << line;
  }
  if (result.metrics) {
    std::snprintf(line, sizeof(line),
                  "scored frames    %d\nrecognition rate %.1f %%\nhighest-score    %.1f %%\n",
                  result.scored_inputs, result.metrics->recognition_rate,
                  result.metrics->highest_score_rate);
    out << line;
  } else {
    out << "no ground truth given: rates not computed\n";
  }
  return out.str();
}

}  // namespace viewseq

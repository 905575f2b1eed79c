#include <algorithm>
#include <chrono>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_data.h"

namespace viewseq {
namespace {

// PNG files of a folder in name order, without label images (`*_labels.png`).
std::vector<std::filesystem::path> Pngs(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".png" && name.find("_labels") == std::string::npos) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

cv::Mat ReadColor(const std::filesystem::path& path) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(path.string(), 0, "", "image is unreadable");
  return image;
}

}  // namespace

ExperimentReport EvaluateRoute(const EvaluateRouteOptions& options, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const ExperimentOptions& xo = options.experiment;
  xo.Check();
  ExperimentReport report;
  report.options = xo;
  report.dataset_dir = options.dataset_dir;
  report.map_dir = options.map_dir;
  report.views_dir = options.views_dir;
  report.route_file = options.route_file;
  auto last = std::chrono::steady_clock::now();
  auto stage_done = [&](const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    report.timings.push_back({stage, std::chrono::duration<double>(now - last).count()});
    last = now;
  };

  report.route = ReadRoute(options.route_file);
  try {
    report.locations = PlaceLocations(report.route, xo.placement);
  } catch (const InputError& e) {
    throw InputError(options.route_file.string(), 0, "vertices", e.what());
  }
  if (report.locations.size() < 2) {
    throw InputError(options.route_file.string(), 0, "vertices",
                     "the route gives " + std::to_string(report.locations.size()) +
                         " location(s); localization needs at least two");
  }
  const int n = static_cast<int>(report.locations.size());

  ExperimentData data;
  bool any_method = false;
  for (int m = 0; m < kViewMethodCount; ++m) {
    const std::filesystem::path method_dir =
        options.views_dir / ViewMethodName(static_cast<ViewMethod>(m));
    data.has_method[m] = std::filesystem::is_directory(method_dir);
    data.views[m].assign(n, {});
    if (!data.has_method[m]) continue;
    any_method = true;
    for (int l = 0; l < n; ++l) {
      const std::filesystem::path loc_dir = method_dir / report.locations[l].id;
      const auto files = Pngs(loc_dir);
      if (files.empty()) {
        throw InputError(loc_dir.string(), 0, "",
                         "location " + report.locations[l].id + " has no training views (" +
                             ViewMethodName(static_cast<ViewMethod>(m)) + ")");
      }
      for (const auto& f : files) {
        LabelledImage li{ReadColor(f), {}};
        std::filesystem::path labels = f;
        labels.replace_filename(f.stem().string() + "_labels.png");
        if (std::filesystem::exists(labels)) {
          li.labels = cv::imread(labels.string(), cv::IMREAD_UNCHANGED);
          if (li.labels.empty() || li.labels.type() != CV_8UC1) {
            throw InputError(labels.string(), 0, "", "not an 8-bit single-channel label image");
          }
          if (m == 0) data.recognizer_train.push_back(li);
        }
        data.views[m][l].push_back(li);
      }
    }
  }
  if (!any_method) {
    throw InputError(options.views_dir.string(), 0, "",
                     "holds none of the folders actual/, proposed/, scaling/");
  }
  for (int l = 0; l < n; ++l) {
    const auto files = Pngs(options.test_dir / report.locations[l].id);
    for (const auto& f : files) {
      data.test_inputs.push_back(ReadColor(f));
      data.test_true_location.push_back(l);
    }
  }
  if (data.test_inputs.empty()) {
    throw InputError(options.test_dir.string(), 0, "",
                     "holds no test inputs (expected <location id>/NN.png)");
  }
  const cv::Size size = data.test_inputs.front().size();
  data.camera = Camera::PinholeFromHfov(size.width, size.height, xo.view_hfov_deg);
  if (!options.recognizer_model.empty()) {
    data.given_recognizer =
        std::make_shared<ObjectRecognizer>(ObjectRecognizer::Load(options.recognizer_model));
  } else if (!options.window_labels.empty()) {
    WindowTrainingSet set;
    set.grid = WindowGrid(size.width, size.height, xo.window_px);
    set.features = xo.features;
    AddWindowLabelFile(set, options.window_labels);
    data.given_recognizer = std::make_shared<ObjectRecognizer>(
        ObjectRecognizer::Train(set, xo.recognizer, progress.Sub(0, 0.3)));
  } else if (data.recognizer_train.empty()) {
    throw InputError(options.views_dir.string(), 0, "",
                     "no object model given and no label images (NN_labels.png) beside the "
                     "actual views to train one");
  }
  stage_done("read folders");
  ExperimentOptions run = xo;
  run.sensitivity = run.sensitivity && !data.given_recognizer;
  RunLearningAndEvaluation(data, run, report, progress.Sub(0.3, 1.0), stage_done);
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.complete = true;
  return report;
}

}  // namespace viewseq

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

// The route's locations with the experiment's placement; at least two.
std::vector<Location> RouteLocations(const EvaluateRouteOptions& options, const Route& route) {
  std::vector<Location> locations;
  try {
    locations = PlaceLocations(route, options.experiment.placement);
  } catch (const InputError& e) {
    throw InputError(options.route_file.string(), 0, "vertices", e.what());
  }
  if (locations.size() < 2) {
    throw InputError(options.route_file.string(), 0, "vertices",
                     "the route gives " + std::to_string(locations.size()) +
                         " location(s); localization needs at least two");
  }
  return locations;
}

// One location's training views of a method, with their label images where there are (those
// of the actual views also train the recogniser).
void ReadLocationViews(const std::filesystem::path& loc_dir, const std::string& location_id,
                       int method, ExperimentData& data, std::vector<LabelledImage>& views) {
  const auto files = Pngs(loc_dir);
  if (files.empty()) {
    throw InputError(loc_dir.string(), 0, "",
                     "location " + location_id + " has no training views (" +
                         ViewMethodName(static_cast<ViewMethod>(method)) + ")");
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
      if (method == 0) data.recognizer_train.push_back(li);
    }
    views.push_back(li);
  }
}

// views/<method>/<location id>/NN.png for the methods whose folders are there (at least one).
void ReadViewFolders(const std::filesystem::path& views_dir, const std::vector<Location>& locations,
                     ExperimentData& data) {
  const int n = static_cast<int>(locations.size());
  bool any_method = false;
  for (int m = 0; m < kViewMethodCount; ++m) {
    const std::filesystem::path method_dir = views_dir / ViewMethodName(static_cast<ViewMethod>(m));
    data.has_method[m] = std::filesystem::is_directory(method_dir);
    data.views[m].assign(n, {});
    if (!data.has_method[m]) continue;
    any_method = true;
    for (int l = 0; l < n; ++l) {
      ReadLocationViews(method_dir / locations[l].id, locations[l].id, m, data, data.views[m][l]);
    }
  }
  if (!any_method) {
    throw InputError(views_dir.string(), 0, "",
                     "holds none of the folders actual/, proposed/, scaling/");
  }
}

// test/<location id>/NN.png in route order, the location known from the folder.
void ReadTestInputs(const std::filesystem::path& test_dir, const std::vector<Location>& locations,
                    ExperimentData& data) {
  for (int l = 0; l < static_cast<int>(locations.size()); ++l) {
    for (const auto& f : Pngs(test_dir / locations[l].id)) {
      data.test_inputs.push_back(ReadColor(f));
      data.test_true_location.push_back(l);
    }
  }
  if (data.test_inputs.empty()) {
    throw InputError(test_dir.string(), 0, "",
                     "holds no test inputs (expected <location id>/NN.png)");
  }
}

// The recogniser given (a model, or trained now from a window-label file), else none: it is
// trained from the label images beside the actual views, which must then be there.
void ChooseRecognizer(const EvaluateRouteOptions& options, const cv::Size& size,
                      const Progress& progress, ExperimentData& data) {
  const ExperimentOptions& xo = options.experiment;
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
  report.locations = RouteLocations(options, report.route);
  ExperimentData data;
  ReadViewFolders(options.views_dir, report.locations, data);
  ReadTestInputs(options.test_dir, report.locations, data);
  const cv::Size size = data.test_inputs.front().size();
  data.camera = Camera::PinholeFromHfov(size.width, size.height, xo.view_hfov_deg);
  ChooseRecognizer(options, size, progress, data);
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

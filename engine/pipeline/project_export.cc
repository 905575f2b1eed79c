#include "engine/pipeline/project_export.h"

#include <algorithm>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "engine/io/output_guard.h"
#include "engine/io/project_file.h"
#include "engine/mapping/map_io.h"
#include "engine/package/package_export.h"
#include "engine/package/package_signature.h"
#include "engine/pipeline/pipeline_settings.h"
#include "engine/pipeline/trained_route_from_experiment.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

std::vector<cv::Mat> ReadViews(const fs::path& folder) {
  std::vector<fs::path> files;
  if (fs::is_directory(folder)) {
    for (const auto& e : fs::directory_iterator(folder)) {
      if (e.path().extension() == ".png") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> views;
  for (const fs::path& f : files) {
    cv::Mat image = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(f.string(), 0, "image", "cannot be decoded");
    views.push_back(image);
  }
  if (views.empty()) throw InputError(folder.string(), 0, "views", "no views (NN.png) found");
  return views;
}

// The route as a temporary file beside the output, removed afterwards.
struct RouteFileBeside {
  RouteFileBeside(const fs::path& out, const Route& route) : path(UniqueSiblingPath(out, "route")) {
    WriteRoute(path, route);
  }
  ~RouteFileBeside() {
    std::error_code ec;
    fs::remove(path, ec);
  }
  fs::path path;
};

// Not even --force replaces the project or a folder it reads; an existing package only with
// --force.
void RefuseExportOverInputs(const ProjectExportOptions& options, const Project& project) {
  std::vector<NamedPath> inputs = {{options.project_file, "--project"},
                                   {project.dataset_dir, "the project's dataset"},
                                   {project.map_dir, "the project's map"},
                                   {options.signing_key, "--sign"}};
  for (const auto& [name, dir] : project.views_dirs) {
    inputs.push_back({dir, "the views of route '" + name + "'"});
    inputs.push_back({dir.parent_path() / "models", "the models of route '" + name + "'"});
  }
  RefuseOutputOverInputs({options.out, "--out"}, inputs);
  if (fs::exists(options.out) && !options.force) {
    throw IoError(options.out.string() + ": file exists (use --force to replace it)");
  }
}

// The project's route of that name, with the studio's per-route spacing when recorded.
struct ProjectRoute {
  Route route;
  std::optional<double> spacing_m;
};

ProjectRoute FindProjectRoute(const Project& project, const ProjectExportOptions& options) {
  std::optional<ProjectRoute> found;
  for (const nlohmann::json& j : project.routes) {
    if (j.is_object() && j.value("name", "") == options.route_name) {
      found = ProjectRoute{RouteFromJson(j, options.project_file.string(), "routes"), {}};
      if (j.contains("spacing_m") && j["spacing_m"].is_number() && j["spacing_m"] > 0) {
        found->spacing_m = j["spacing_m"].get<double>();
      }
    }
  }
  if (!found) {
    throw InputError(options.project_file.string(), 0, "routes",
                     "the project has no route named '" + options.route_name + "'");
  }
  return *found;
}

// The figures of report.json beside the route's views for `method_name` (null without them);
// a truncated or mistyped report is refused naming the file and the field.
nlohmann::json EvaluationBeside(const fs::path& root, const std::string& method_name) {
  const fs::path report_file = root / "report.json";
  if (!fs::exists(report_file)) return nullptr;
  const nlohmann::json report = ReadJsonFile(report_file);
  const JsonView view(report, report_file.string());
  if (!view.IsObject()) view.Fail("must be a JSON object");
  if (!view.Has("methods") || !view.Object("methods").Has(method_name)) return nullptr;
  const JsonView r = view.Object("methods").Object(method_name);
  return {{"source", "report.json"},
          {"inputs", r.IntOr("inputs", 0)},
          {"recognition_rate", r.DoubleOr("recognition_rate", 0.0)},
          {"highest_score_rate", r.DoubleOr("highest_score_rate", 0.0)},
          {"single_view_accuracy", r.DoubleOr("single_view_accuracy", 0.0)}};
}

// The models trained beside the route's views (models/objects.svm, models/<method>/), its
// views and the figures of report.json.
TrainedRoute ReuseTrainedModels(const Route& route, const ExperimentOptions& experiment,
                                const fs::path& views_dir, const std::string& method_name) {
  const fs::path root = views_dir.parent_path();
  LogInfo("using the trained models in " + (root / "models").string());
  TrainedRoute trained;
  trained.route = route;
  trained.locations = PlaceLocations(route, experiment.placement);
  trained.recognizer =
      std::make_shared<ObjectRecognizer>(ObjectRecognizer::Load(root / "models" / "objects.svm"));
  trained.models =
      std::make_shared<LocationModels>(LocationModels::Load(root / "models" / method_name));
  const WindowGrid& grid = trained.recognizer->grid();
  trained.camera =
      Camera::PinholeFromHfov(grid.image_width, grid.image_height, experiment.view_hfov_deg);
  trained.filter = experiment.filter;
  for (const Location& l : trained.locations) {
    trained.views.push_back(ReadViews(views_dir / method_name / l.id));
  }
  trained.view_method = method_name;
  trained.placement_spacing_m = experiment.placement.spacing_m;
  trained.evaluation = EvaluationBeside(root, method_name);
  return trained;
}

}  // namespace

ExperimentOptions ExperimentOptionsFromSettings(const nlohmann::json& settings,
                                                const std::string& source) {
  return ExperimentOptionsFor(PipelineSettingsFromProject(settings, source));
}

ViewMethod ViewMethodFromName(const std::string& name) {
  for (int m = 0; m < kViewMethodCount; ++m) {
    if (name == ViewMethodName(static_cast<ViewMethod>(m))) return static_cast<ViewMethod>(m);
  }
  throw OptionsError("view method must be actual, proposed or scaling, got '" + name + "'");
}

ProjectExportResult ExportProjectRoute(const ProjectExportOptions& options,
                                       const Progress& progress) {
  const std::string method_name = ViewMethodName(options.method);
  RefuseOutputOverInputs({options.out, "--out"}, {{options.project_file, "--project"}});
  const Project project = ReadProject(options.project_file);
  RefuseExportOverInputs(options, project);
  // The key is read before any training, so a wrong path fails at once.
  const std::string signing_key =
      options.signing_key.empty() ? std::string() : ReadSigningKey(options.signing_key);
  const ProjectRoute route = FindProjectRoute(project, options);
  auto views_it = project.views_dirs.find(options.route_name);
  if (views_it == project.views_dirs.end()) {
    throw InputError(options.project_file.string(), 0, "views." + options.route_name,
                     "no views were generated for this route (generate them first)");
  }
  const fs::path views_dir = views_it->second;
  const fs::path root = views_dir.parent_path();
  const fs::path objects_model = root / "models" / "objects.svm";
  ExperimentOptions experiment =
      ExperimentOptionsFromSettings(project.settings, options.project_file.string());
  // The locations the views were generated for: the route's own spacing wins.
  if (route.spacing_m) experiment.placement.spacing_m = *route.spacing_m;

  TrainedRoute trained;
  bool trained_now = false;
  if (fs::exists(objects_model) && fs::exists(root / "models" / method_name / "locations.json")) {
    trained = ReuseTrainedModels(route.route, experiment, views_dir, method_name);
  } else {
    // Not trained yet: the localization module trains the recogniser (unless one exists)
    // and the location SVMs from the project's folders, and evaluates them.
    LogInfo("training the models of route '" + options.route_name + "'");
    const RouteFileBeside route_file(options.out, route.route);
    EvaluateRouteOptions evaluate;
    evaluate.dataset_dir = project.dataset_dir;
    evaluate.map_dir = project.map_dir;
    evaluate.route_file = route_file.path;
    evaluate.views_dir = views_dir;
    evaluate.test_dir = root / "test";
    if (fs::exists(objects_model)) evaluate.recognizer_model = objects_model;
    evaluate.experiment = experiment;
    const ExperimentReport report = EvaluateRoute(evaluate, progress.Sub(0.0, 0.9));
    trained_now = true;
    trained = TrainedRouteFromExperiment(report, options.method, "");
  }
  // The project's tree with the spacing the locations were placed at.
  PipelineSettings settings =
      PipelineSettingsFromProject(project.settings, options.project_file.string());
  settings.placement.spacing_m = experiment.placement.spacing_m;
  trained.settings = PipelineSettingsToJson(settings);
  if (trained.source_map_id.empty() && !project.map_dir.empty()) {
    trained.source_map_id = LoadMap(project.map_dir).id;
  }
  trained.generator = options.generator;
  const RoutePackageContents contents = BuildRoutePackageContents(trained, progress.Sub(0.9, 0.95));
  WriteRoutePackageOptions write;
  write.force = options.force;
  write.signing_key_pem = signing_key;
  write.signing_key_source = options.signing_key.string();
  ProjectExportResult result;
  result.out = options.out;
  result.bytes = WriteRoutePackage(contents, options.out, write, progress.Sub(0.95, 1.0));
  result.locations = contents.manifest.locations.size();
  result.trained_now = trained_now;
  return result;
}

}  // namespace viewseq

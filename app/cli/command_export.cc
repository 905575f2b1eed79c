// `viewseq export --project P.vsproj --route NAME [--method proposed] --out X.vsroute`: a
// trained route package from a project, training what is not trained yet.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/atomic_file.h"
#include "engine/io/project_file.h"
#include "engine/localization/experiment.h"
#include "engine/mapping/map_io.h"
#include "engine/package/package_export.h"
#include "engine/package/route_package.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"

namespace viewseq::cli {
namespace {

namespace fs = std::filesystem;

ViewMethod MethodFromName(const std::string& name) {
  for (int m = 0; m < kViewMethodCount; ++m) {
    if (name == ViewMethodName(static_cast<ViewMethod>(m))) return static_cast<ViewMethod>(m);
  }
  throw UsageError("--method must be actual, proposed or scaling, got '" + name + "'");
}

// The experiment settings the project was made with (settings.demo), over the defaults.
ExperimentOptions OptionsFromProject(const Project& project) {
  ExperimentOptions o;
  const nlohmann::json s = project.settings.value("demo", nlohmann::json::object());
  if (!s.is_object()) return o;
  if (s.value("quick", false)) o = ExperimentOptions::Quick();
  o.seed = s.value("seed", o.seed);
  o.view_width = s.value("view_width", o.view_width);
  o.view_height = s.value("view_height", o.view_height);
  o.view_hfov_deg = s.value("view_hfov_deg", o.view_hfov_deg);
  o.window_px = s.value("window_px", o.window_px);
  o.inputs_per_location = s.value("inputs_per_location", o.inputs_per_location);
  if (s.contains("filter")) o.filter = FilterOptionsFromJson(s["filter"], project.file.string());
  if (s.contains("location") && s["location"].is_object()) {
    o.location.encoding =
        LocationEncodingFromName(s["location"].value("encoding", std::string("onehot")));
  }
  if (s.contains("placement") && s["placement"].is_object()) {
    const nlohmann::json& p = s["placement"];
    o.placement.spacing_m = p.value("spacing_m", o.placement.spacing_m);
    o.placement.turn_threshold_deg = p.value("turn_threshold_deg", o.placement.turn_threshold_deg);
    o.placement.training_views = p.value("training_views", o.placement.training_views);
    o.placement.training_spacing_m = p.value("training_spacing_m", o.placement.training_spacing_m);
  }
  return o;
}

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

int RunExport(const Args& args) {
  const fs::path project_file = fs::absolute(args.Require("project"));
  const std::string route_name = args.Require("route");
  const ViewMethod method = MethodFromName(args.GetOr("method", "proposed"));
  const std::string method_name = ViewMethodName(method);
  const fs::path out = fs::absolute(args.Require("out"));
  WriteRoutePackageOptions write;
  write.force = args.Has("force");
  if (fs::exists(out) && !write.force) {
    throw IoError(out.string() + ": file exists (use --force to replace it)");
  }

  const Project project = ReadProject(project_file);
  std::optional<Route> route;
  for (const nlohmann::json& j : project.routes) {
    if (j.is_object() && j.value("name", "") == route_name) {
      route = RouteFromJson(j, project_file.string(), "routes");
    }
  }
  if (!route) {
    throw InputError(project_file.string(), 0, "routes",
                     "the project has no route named '" + route_name + "'");
  }
  auto views_it = project.views_dirs.find(route_name);
  if (views_it == project.views_dirs.end()) {
    throw InputError(project_file.string(), 0, "views." + route_name,
                     "no views were generated for this route (run viewseq generate first)");
  }
  const fs::path views_dir = views_it->second;
  const fs::path root = views_dir.parent_path();
  const fs::path objects_model = root / "models" / "objects.svm";
  const fs::path location_models = root / "models" / method_name;
  const ExperimentOptions options = OptionsFromProject(project);
  const Progress progress = MakeTerminalProgress();

  TrainedRoute trained;
  if (fs::exists(objects_model) && fs::exists(location_models / "locations.json")) {
    LogInfo("using the trained models in " + (root / "models").string());
    trained.route = *route;
    trained.locations = PlaceLocations(*route, options.placement);
    trained.recognizer = std::make_shared<ObjectRecognizer>(ObjectRecognizer::Load(objects_model));
    trained.models = std::make_shared<LocationModels>(LocationModels::Load(location_models));
    const WindowGrid& grid = trained.recognizer->grid();
    trained.camera =
        Camera::PinholeFromHfov(grid.image_width, grid.image_height, options.view_hfov_deg);
    trained.filter = options.filter;
    for (const Location& l : trained.locations) {
      trained.views.push_back(ReadViews(views_dir / method_name / l.id));
    }
    trained.view_method = method_name;
    if (fs::exists(root / "report.json")) {
      const nlohmann::json report = nlohmann::json::parse(ReadFileToString(root / "report.json"));
      if (report.contains("methods") && report["methods"].contains(method_name)) {
        const nlohmann::json& r = report["methods"][method_name];
        trained.evaluation = {{"source", "report.json"},
                              {"inputs", r.value("inputs", 0)},
                              {"recognition_rate", r.value("recognition_rate", 0.0)},
                              {"highest_score_rate", r.value("highest_score_rate", 0.0)},
                              {"single_view_accuracy", r.value("single_view_accuracy", 0.0)}};
      }
    }
  } else {
    // Not trained yet: the localization module trains the recogniser (unless one exists)
    // and the location SVMs from the project's folders, and evaluates them.
    LogInfo("training the models of route '" + route_name + "'");
    const RouteFileBeside route_file(out, *route);
    EvaluateRouteOptions evaluate;
    evaluate.dataset_dir = project.dataset_dir;
    evaluate.map_dir = project.map_dir;
    evaluate.route_file = route_file.path;
    evaluate.views_dir = views_dir;
    evaluate.test_dir = root / "test";
    if (fs::exists(objects_model)) evaluate.recognizer_model = objects_model;
    evaluate.experiment = options;
    const ExperimentReport report = EvaluateRoute(evaluate, progress.Sub(0.0, 0.9));
    trained = TrainedRouteFromExperiment(report, method, "");
  }
  if (trained.source_map_id.empty() && !project.map_dir.empty()) {
    trained.source_map_id = LoadMap(project.map_dir).id;
  }
  trained.generator = std::string("viewseq ") + VIEWSEQ_VERSION;
  const RoutePackageContents contents = BuildRoutePackageContents(trained, progress.Sub(0.9, 0.95));
  const std::uint64_t size = WriteRoutePackage(contents, out, write, progress.Sub(0.95, 1.0));
  FinishTerminalProgress();
  std::printf("wrote %s (%.1f KiB, %zu locations, %s views)\n", out.string().c_str(),
              static_cast<double>(size) / 1024.0, contents.manifest.locations.size(),
              method_name.c_str());
  return 0;
}

const CommandRegistrar kExport({
    "export",
    "write a trained route package (.vsroute) of a project's route, training what is missing",
    "",
    {{"project", "P.vsproj", "the project", ""},
     {"route", "NAME", "route of the project", ""},
     {"method", "NAME", "views to package: actual, proposed or scaling", "proposed"},
     {"out", "X.vsroute", "package to write", ""},
     {"force", "", "replace an existing package", ""}},
    RunExport,
});

}  // namespace
}  // namespace viewseq::cli

// The studio's main job as one path: select a route, Generate views (the training folders of
// the route, written beside the saved project and recorded in it), Evaluate (the location
// SVMs trained on those views, localising the route's test inputs), Export (the route
// package). Each step is a background job with progress and Cancel, enabled only when its
// inputs exist; the Routes dock says what to do next or why a step cannot run.
//
// Folder of a route's work, beside the project file `<dir>/<name>.vsproj`:
//   <dir>/<name>-routes/<route>/views/<method>/<location id>/NN.png   Generate views
//   <dir>/<name>-routes/<route>/test/<location id>/NN.png             Generate views (world)
//   <dir>/<name>-routes/<route>/route.json                            what the views are for
//   <dir>/<name>-routes/<route>/models/, report.json                  Evaluate
// The project records `views/` (views_dirs[route name]); the export reads the same layout.
#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>
#include <filesystem>
#include <optional>

#include "engine/core/error.h"
#include "engine/io/json_util.h"
#include "engine/pipeline/generate_views.h"
#include "engine/pipeline/project_export.h"
#include "engine/pipeline/route_folders.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "widgets/evaluation_panel.h"
#include "widgets/job_runner.h"
#include "widgets/main_window.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"
#include "widgets/studio_project.h"

namespace viewseq::widgets {
namespace {

namespace fs = std::filesystem;

QString ToQString(const fs::path& p) { return QString::fromStdString(p.string()); }

// A file-name-safe form of a route name ("route 3" -> "route-3").
std::string Slug(const QString& name) {
  std::string out;
  for (const QChar c : name.trimmed().toLower()) {
    if (c.isLetterOrNumber() && c.unicode() < 128) {
      out += static_cast<char>(c.unicode());
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? std::string("route") : out;
}

Route EngineRoute(const StudioRoute& route) {
  Route r;
  r.name = route.name.toStdString();
  r.vertices = route.vertices;
  return r;
}

// Where the route's work is, and how much of it exists.
struct RouteFolders {
  fs::path root;   // views/, test/, models/ live here
  fs::path views;  // recorded in the project; empty when none
  bool has_views = false;
  bool has_test = false;
  bool has_models = false;
  bool current = true;  // the views were made for the route as it is now
};

// Whether route.json (GenerateRouteFolders) describes `route` as it is now.
bool MadeFor(const fs::path& file, const StudioRoute& route) {
  if (!fs::exists(file)) return true;  // folders from `viewseq demo`: trust them
  try {
    const nlohmann::json j = ReadJsonFile(file);
    const Route made = RouteFromJson(j, file.string());
    if (made.vertices.size() != route.vertices.size()) return false;
    for (std::size_t i = 0; i < made.vertices.size(); ++i) {
      if ((made.vertices[i] - route.vertices[i]).norm() > 1e-6) return false;
    }
    return !j.contains("spacing_m") || !j["spacing_m"].is_number() ||
           std::abs(j["spacing_m"].get<double>() - route.spacing_m) < 1e-9;
  } catch (const std::exception&) {
    return false;
  }
}

RouteFolders FoldersOf(const StudioProject& project, const StudioRoute& route) {
  RouteFolders f;
  const auto it = project.io.views_dirs.find(route.name.toStdString());
  if (it != project.io.views_dirs.end()) {
    f.views = it->second;
    f.root = f.views.parent_path();
  } else if (!project.io.file.empty()) {
    f.root = project.io.file.parent_path() / (project.io.file.stem().string() + "-routes") /
             Slug(route.name);
  }
  if (f.views.empty()) return f;
  f.has_views = fs::is_directory(f.views / "proposed") || fs::is_directory(f.views / "actual");
  f.has_test = fs::is_directory(f.root / "test");
  f.has_models = fs::exists(f.root / "models" / "objects.svm");
  f.current = MadeFor(f.root / "route.json", route);
  return f;
}

// What a workflow step works on: the project, the route the workflow acts on and its folders.
struct StepInputs {
  StudioProject project;
  StudioRoute route;
  RouteFolders folders;
};

// Requires the workflow route to exist (WhyNot of the step is empty).
StepInputs StepInputsOf(const MainWindow& window, const RouteDocument& routes) {
  StepInputs in{window.project(), *routes.Find(window.WorkflowRoute()), {}};
  in.folders = FoldersOf(in.project, in.route);
  return in;
}

// An object model for a route without label images: its own, else another route's.
fs::path ObjectModelFor(const StudioProject& project, const RouteFolders& folders) {
  if (folders.has_models) return folders.root / "models" / "objects.svm";
  if (project.io.settings.contains("object_model") &&
      project.io.settings["object_model"].is_string()) {
    const fs::path model = project.io.settings["object_model"].get<std::string>();
    if (fs::exists(model)) return model;
  }
  for (const auto& [name, views] : project.io.views_dirs) {
    const fs::path model = views.parent_path() / "models" / "objects.svm";
    if (fs::exists(model)) return model;
  }
  return {};
}

}  // namespace

int MainWindow::WorkflowRoute() const {
  const StudioRoute* selected = routes()->Find(route_editor()->selected_route());
  if (selected != nullptr) return selected->id;
  // Nothing selected: the only route with views, else the only editable route.
  const StudioProject& p = project();
  const StudioRoute* with_views = nullptr;
  const StudioRoute* editable = nullptr;
  int views_count = 0, editable_count = 0;
  for (const StudioRoute& r : routes()->routes()) {
    if (p.io.views_dirs.count(r.name.toStdString())) {
      with_views = &r;
      ++views_count;
    }
    if (r.editable) {
      editable = &r;
      ++editable_count;
    }
  }
  if (views_count == 1) return with_views->id;
  if (editable_count == 1) return editable->id;
  return -1;
}

QString MainWindow::WhyNot(const QString& step) const {
  if (jobs()->IsRunning()) return tr("A job is running (%1).").arg(jobs()->current_name());
  if (const auto* panel = findChild<EvaluationPanel*>(); panel && panel->IsRunning()) {
    return tr("The evaluation is running (Evaluation dock).");
  }
  const StudioRoute* route = routes()->Find(WorkflowRoute());
  if (route == nullptr) return tr("Select a route (click it on the map or in the list).");
  const StudioProject& p = project();
  std::size_t locations = 0;
  try {
    locations = PlaceRouteLocations(route->vertices, route->spacing_m).size();
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  if (locations < 2) {
    return tr("Route %1 has fewer than two locations: draw it longer or lower its spacing.")
        .arg(route->name);
  }
  const RouteFolders f = FoldersOf(p, *route);
  if (step == QLatin1String("generate")) {
    if (p.io.map_dir.empty() || !fs::exists(p.io.map_dir / "map.json")) {
      return tr("The project has no map yet: Build map (Jobs menu) first.");
    }
    if (p.io.file.empty()) {
      return tr("Save the project first: the views are written beside it.");
    }
    return {};
  }
  if (!f.has_views) return tr("Route %1 has no views yet: Generate views first.").arg(route->name);
  if (!f.current) {
    return tr("Route %1 changed since its views were generated: Generate views again.")
        .arg(route->name);
  }
  if (step == QLatin1String("evaluate") || (step == QLatin1String("export") && !f.has_models)) {
    // Real data (no world to render them): Evaluate asks for a folder of recorded inputs.
    if (!f.has_test &&
        !(p.io.world.empty() && Interactive() && step == QLatin1String("evaluate"))) {
      return tr("Route %1 has no test inputs (%2/test/<location>/NN.png): generate its views "
                "in a project with a world, or put recorded test images there.")
          .arg(route->name, ToQString(f.root));
    }
    if (!fs::is_directory(f.views / "actual") && ObjectModelFor(p, f).empty()) {
      return tr(
          "No object model: the route has no actual views with labels to train one, and "
          "no route of the project has models/objects.svm.");
    }
  }
  return {};
}

QString MainWindow::DefaultPackageFile(int route_id) const {
  const StudioRoute* route = routes()->Find(route_id < 0 ? WorkflowRoute() : route_id);
  const fs::path dir =
      project().io.file.empty() ? fs::current_path() : project().io.file.parent_path();
  const std::string name = route ? Slug(route->name) : std::string("route");
  return ToQString(dir / (name + ".vsroute"));
}

bool MainWindow::StartGenerateViews(int route_id) {
  if (route_id >= 0) route_editor()->Select(route_id, -1);
  if (project().io.file.empty() && Interactive()) {
    // The views go beside the project, so it needs a file first.
    const QString file =
        QFileDialog::getSaveFileName(this, tr("Save the project before generating views"),
                                     QString(), tr("ViewSeq projects (*.vsproj)"));
    if (file.isEmpty()) return false;
    if (!SaveProjectAs(file.endsWith(".vsproj") ? file : file + ".vsproj")) return false;
  }
  const QString why = WhyNot(QStringLiteral("generate"));
  if (!why.isEmpty()) {
    ReportError(tr("Generate views"), why);
    return false;
  }
  const auto [p, route, folders] = StepInputsOf(*this, *routes());
  RouteFoldersOptions options;
  try {
    options = GenerateViewsOptionsForProject(p.io.settings, p.io.file.string(), p.io.map_dir,
                                             p.io.dataset_dir, p.io.world, EngineRoute(route),
                                             route.spacing_m, static_cast<std::uint64_t>(route.id));
  } catch (const std::exception& e) {
    ReportError(tr("Generate views"), QString::fromStdString(e.what()));
    return false;
  }
  const fs::path root = folders.root;
  const QString name = route.name;
  return jobs()->Start(tr("Generate views of %1").arg(name), [this, options, root,
                                                              name](const Progress& progress) {
    const RouteFoldersResult result = GenerateRouteFolders(options, root, progress);
    return std::function<void()>([this, result, name] {
      for (const std::string& w : result.warnings) {
        statusBar()->showMessage(QString::fromStdString(w), 10000);
      }
      RecordRouteViews(name, ToQString(result.views_dir));
      statusBar()->showMessage(tr("%1 views of %2 locations of %3 written to %4; next: Evaluate")
                                   .arg(result.views)
                                   .arg(result.locations)
                                   .arg(name, ToQString(result.views_dir)),
                               10000);
    });
  });
}

bool MainWindow::StartEvaluation(int route_id) {
  if (route_id >= 0) route_editor()->Select(route_id, -1);
  const QString why = WhyNot(QStringLiteral("evaluate"));
  if (!why.isEmpty()) {
    ReportError(tr("Evaluate"), why);
    return false;
  }
  auto* panel = findChild<EvaluationPanel*>();
  if (panel == nullptr || panel->IsRunning()) return false;
  const auto [p, route, folders] = StepInputsOf(*this, *routes());
  EvaluateRouteOptions options;
  options.dataset_dir = p.io.dataset_dir;
  options.map_dir = p.io.map_dir;
  options.views_dir = folders.views;
  options.test_dir = folders.root / "test";
  if (!folders.has_test) {
    const QString dir = QFileDialog::getExistingDirectory(
        this, tr("Test inputs of %1 (<location id>/NN.png)").arg(route.name));
    if (dir.isEmpty()) return false;
    options.test_dir = dir.toStdString();
  }
  // Label images beside the actual views train the recogniser; else an existing model.
  if (!fs::is_directory(folders.views / "actual"))
    options.recognizer_model = ObjectModelFor(p, folders);
  try {
    options.experiment = ExperimentOptionsFromSettings(p.io.settings, p.io.file.string());
    options.experiment.placement.spacing_m = route.spacing_m;
    const fs::path cache =
        QStandardPaths::writableLocation(QStandardPaths::CacheLocation).toStdString();
    options.route_file = cache / "evaluation" / (Slug(route.name) + ".json");
    WriteRoute(options.route_file, EngineRoute(route));
  } catch (const std::exception& e) {
    ReportError(tr("Evaluate"), QString::fromStdString(e.what()));
    return false;
  }
  auto [runner, exporter] = MakeEvaluateRouteJob({options, folders.root});
  panel->SetRunner(std::move(runner), std::move(exporter));
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("EvaluationDock"))) {
    dock->show();
    dock->raise();
  }
  panel->Run();
  emit ProjectChanged();  // the other steps wait for the evaluation
  return panel->IsRunning();
}

// Enables the workflow's actions by what their steps need (WhyNot), their tooltips saying
// what is missing, and the hint under the buttons: the first thing missing, or that the
// selected route is ready.
void MainWindow::UpdateWorkflow(QAction* generate, QAction* evaluate, QAction* export_package,
                                QLabel* hint) {
  const struct {
    QAction* action;
    const char* step;
    QString tip;
  } steps[] = {
      {generate, "generate",
       tr("Generate the training views (and, with a world, the test inputs) of the selected "
          "route beside the project")},
      {evaluate, "evaluate",
       tr("Train the location SVMs on the route's views and localise its test inputs")},
      {export_package, "export",
       tr("Write the trained route package (.vsroute) of the selected route")},
  };
  QString next;
  for (const auto& s : steps) {
    if (s.action == nullptr) continue;
    const QString why = WhyNot(QString::fromLatin1(s.step));
    s.action->setEnabled(why.isEmpty());
    s.action->setToolTip(why.isEmpty() ? s.tip : s.tip + "\n" + why);
    s.action->setStatusTip(why.isEmpty() ? s.tip : why);
    if (next.isEmpty() && !why.isEmpty()) next = why;
  }
  const StudioRoute* route = routes()->Find(WorkflowRoute());
  if (route != nullptr && generate->isEnabled() && evaluate->isEnabled()) {
    next = tr("Route %1 is ready to evaluate and export.").arg(route->name);
  } else if (route != nullptr && generate->isEnabled() && !next.isEmpty()) {
    next = tr("Route %1: %2").arg(route->name, next);
  }
  hint->setText(next);
}

QWidget* MainWindow::AddRouteWorkflow(QMenu* jobs_menu, QToolBar* tools) {
  auto* generate = new QAction(QIcon(QStringLiteral(":/viewseq/icons/generate_views.svg")),
                               tr("&Generate views"), this);
  generate->setObjectName(QStringLiteral("GenerateViewsAction"));
  generate->setShortcut(QKeySequence(tr("Ctrl+Shift+G")));
  auto* evaluate = new QAction(QIcon(QStringLiteral(":/viewseq/icons/evaluate.svg")),
                               tr("&Evaluate route"), this);
  evaluate->setObjectName(QStringLiteral("EvaluateAction"));
  evaluate->setShortcut(QKeySequence(tr("Ctrl+Shift+E")));
  QAction* export_package = findChild<QAction*>(QStringLiteral("ExportPackageAction"));
  jobs_menu->addAction(generate);
  jobs_menu->addAction(evaluate);
  if (export_package != nullptr) jobs_menu->addAction(export_package);
  tools->addSeparator();
  tools->addAction(generate);
  tools->addAction(evaluate);
  if (export_package != nullptr) tools->addAction(export_package);

  auto* panel = new QWidget(this);
  panel->setObjectName(QStringLiteral("WorkflowPanel"));
  auto* layout = new QVBoxLayout(panel);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* buttons = new QHBoxLayout();
  for (QAction* a : {generate, evaluate, export_package}) {
    if (a == nullptr) continue;
    auto* button = new QToolButton(panel);
    button->setDefaultAction(a);
    button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    button->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    buttons->addWidget(button);
  }
  layout->addLayout(buttons);
  auto* hint = new QLabel(panel);
  hint->setObjectName(QStringLiteral("WorkflowHint"));
  hint->setWordWrap(true);
  hint->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Minimum);
  layout->addWidget(hint);

  auto refresh = [this, generate, evaluate, export_package, hint] {
    UpdateWorkflow(generate, evaluate, export_package, hint);
  };
  connect(routes(), &RouteDocument::RoutesChanged, this, refresh);
  connect(route_editor(), &RouteEditor::SelectionChanged, this, refresh);
  connect(jobs(), &JobRunner::Started, this, refresh);
  connect(jobs(), &JobRunner::Idle, this, refresh);
  connect(this, &MainWindow::ProjectChanged, this, refresh);
  if (auto* evaluation = findChild<EvaluationPanel*>()) {
    connect(evaluation, &EvaluationPanel::Finished, this, refresh);
  }
  connect(generate, &QAction::triggered, this, [this] { StartGenerateViews(); });
  connect(evaluate, &QAction::triggered, this, [this] { StartEvaluation(); });
  refresh();
  return panel;
}

}  // namespace viewseq::widgets

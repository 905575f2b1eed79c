#pragma once

#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <memory>

class QAction;
class QActionGroup;
class QLabel;
class QMenu;
class QToolBar;

namespace viewseq {
struct Dataset;
struct Map;
}  // namespace viewseq

namespace viewseq::widgets {

class MapView;
class PackageViewsPanel;
class RouteDocument;
class RouteEditor;
class JobRunner;
struct StudioProject;
struct ImportRequest;

// How the studio starts.
struct StudioOptions {
  QString open_path;           // dataset folder, Strecha scene or .vsproj; empty = campus demo
  bool build_campus = true;    // with no path: simulate and map the campus in background jobs
  int campus_frames = 0;       // 0 = the full acquisition route; small numbers for tests
  int campus_width = 512;      // simulated equirectangular image size
  bool restore_state = true;   // window state from QSettings, recovery offer, message boxes
  bool show_coverage = false;  // View > Coverage on from the start
};

// The studio's window: map view in the centre, layer panel, route list and log docks, the
// job progress in the status bar. GUI thread only.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(const StudioOptions& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  MapView* map_view() const;
  RouteDocument* routes() const;
  RouteEditor* route_editor() const;
  JobRunner* jobs() const;
  PackageViewsPanel* package_views() const;  // the training views of an opened .vsroute
  const StudioProject& project() const;
  bool IsDirty() const;

  // Opens a dataset folder, Strecha scene or project file; errors are shown in a message
  // box (or thrown when `throw_errors`). Returns success.
  bool OpenPath(const QString& path, bool throw_errors = false);
  bool SaveProjectAs(const QString& file);
  // Waits until background jobs ended (for --screenshot and tests).
  void WaitForJobs();
  // Background jobs (Jobs menu): simulate the world's acquisition route into the project's
  // dataset (then build the map when `then_map`), build the map from the dataset.
  void StartSimulation(bool then_map = false);
  void StartMapBuilding();
  // Background job writing the trained route package of `route` (a route of the saved
  // project with generated views; `method` is proposed, scaling or actual) to `out_file`.
  // Saves the project first when it has changes. Returns whether the job started.
  bool StartPackageExport(const QString& route, const QString& method, const QString& out_file,
                          bool force = false);
  // Background job importing data as a dataset (File > Import data...; the importers of
  // `viewseq import`), ending with the dataset open (a COLMAP import also opens its map).
  // Refuses, with an error shown, what `viewseq import` refuses before starting. Returns
  // whether the job started.
  bool StartImport(const ImportRequest& request);
  // Opens a dataset with a map of it as a new project. Errors as OpenPath.
  bool OpenDatasetAndMap(const QString& dataset, const QString& map, bool throw_errors = false);
  // The project's map (not the partial one of a running Build map); null without one.
  const Map* CurrentMap() const;
  // The project's dataset; null without one.
  const Dataset* CurrentDataset() const;
  // The last error shown to the user (empty when none); for --screenshot and tests.
  QString last_error() const;

  // The route workflow (mainwindow_workflow.cc): select a route, generate its views, evaluate
  // it, export it. `route_id` -1 means the selected route (else the only route with views).
  // The route the workflow steps act on; -1 when none.
  int WorkflowRoute() const;
  // Why a step cannot run now (empty when it can): "generate", "evaluate" or "export".
  QString WhyNot(const QString& step) const;
  // Background job writing the training folders of the route (engine GenerateRouteFolders)
  // beside the saved project, recorded in the project when it finished. Returns whether it
  // started (else the reason is shown).
  bool StartGenerateViews(int route_id = -1);
  // Runs the evaluation of the route in the Evaluation dock (its own progress and Cancel);
  // the trained models and report are kept beside the views for the export. Returns whether
  // it started.
  bool StartEvaluation(int route_id = -1);
  // Where Export proposes to write the route's package: <project folder>/<route>.vsroute.
  QString DefaultPackageFile(int route_id = -1) const;

 signals:
  // The project or its folders changed (opened, saved, views recorded, an evaluation
  // started); the workflow re-checks what can run.
  void ProjectChanged();
  // A Build map job drew its map so far (frames tracked, points triangulated).
  void LiveMapShown(int keyframes, int points);
  // The map view's scene was rebuilt (a project, dataset or map opened, a map built).
  void SceneRebuilt();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  // Docks of the inspection tools, and their jobs in `jobs_menu` before `before`
  // (mainwindow_docks.cc).
  void AddInspectionDocks(QMenu* jobs_menu, QAction* before);
  // Its steps, sharing the docks' widgets: the pages and docks, Jobs > Compare views and its
  // job, the inspector following the comparison, the live preview of dragged vertices and
  // locations, the labelling page's buttons.
  struct InspectionDocks;
  void AddInspectionPages(InspectionDocks& docks);
  void AddCompareViews(InspectionDocks& docks, QMenu* jobs_menu, QAction* before);
  void ConnectInspector(InspectionDocks& docks);
  void ConnectLivePreview(InspectionDocks& docks);
  void ConnectLabelling(InspectionDocks& docks);
  // File > Export route package (mainwindow_export.cc).
  void AddPackageExport(QMenu* file_menu);
  // File > Import data (mainwindow_import.cc).
  void AddDataImport(QMenu* file_menu);
  // The workflow's actions in `jobs_menu` and `tools`, and its panel (buttons and the hint
  // of what to do next), returned for the Routes dock (mainwindow_workflow.cc).
  QWidget* AddRouteWorkflow(QMenu* jobs_menu, QToolBar* tools);
  // The workflow's actions enabled by what their steps need, and the panel's hint.
  void UpdateWorkflow(QAction* generate, QAction* evaluate, QAction* export_package, QLabel* hint);
  // The map tools (mainwindow_map_tools.cc): View > Coverage (on when `show_coverage`) and
  // the measure tool in `tool_group`; returns the coverage warning for the Routes dock.
  QWidget* AddMapTools(QMenu* view_menu, QMenu* route_menu, QToolBar* tools,
                       QActionGroup* tool_group, bool show_coverage);
  // Its parts: the measure tool; what the Coverage action and its warning do (the
  // prediction job, the overlay, the flags).
  void AddMeasureTool(QMenu* route_menu, QToolBar* tools, QActionGroup* tool_group);
  void ConnectCoverage(QAction* coverage, QLabel* warning);
  // Linked browsing (mainwindow_browse.cc): the Images dock (ImageBrowser) tabbed with the
  // inspection docks, its entry in `view_menu` before `before`; a click on a keyframe or a
  // map point shows its images, the time scrubber's frame is marked on the map.
  void AddImageBrowser(QMenu* view_menu, QAction* before);
  // Records the generated views folder of a route in the project (unsaved change).
  void RecordRouteViews(const QString& route_name, const QString& views_dir);
  // Whether the studio may show dialogs (false in tests and --screenshot: defaults are used).
  bool Interactive() const;
  // A message box (when the window may show one) and last_error().
  void ReportError(const QString& title, const QString& message);

  // The window built in steps that pass on what they made in `parts`: the docks and the
  // status bar (mainwindow_layout.cc), the actions, what they do, the menus and the toolbar
  // (mainwindow_actions.cc), the wiring of the routes, editor and map view (main_window.cc)
  // and of the jobs (mainwindow_jobs.cc).
  struct Parts;
  void AddDocks(Parts& parts);
  void AddStatusBar();
  void CreateActions(Parts& parts);
  void ConnectActions(const Parts& parts);
  void AddMenus(Parts& parts);
  void AddToolBar(Parts& parts);
  void ConnectDocument();
  void ConnectJobs();
  // The docks' corners, the layout as built (View > Reset layout), the saved geometry and
  // state or the default size, kept on the screen; true on the first start.
  bool RestoreLayout();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend struct Impl;
};

}  // namespace viewseq::widgets

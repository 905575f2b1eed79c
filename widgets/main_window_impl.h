#pragma once

// The main window's private parts, shared by its files (main_window.cc, mainwindow_actions.cc,
// mainwindow_layout.cc, mainwindow_jobs.cc) and by no one else: MainWindow::Impl, the
// window's state, and MainWindow::Parts, what its constructor's steps pass on.
#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWindow>
#include <filesystem>
#include <optional>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/package/route_package.h"
#include "engine/pipeline/build_map.h"
#include "engine/world/condition.h"
#include "engine/world/scene.h"
#include "engine/world/simulator.h"
#include "widgets/about_dialog.h"
#include "widgets/job_runner.h"
#include "widgets/layer_panel.h"
#include "widgets/log_panel.h"
#include "widgets/main_window.h"
#include "widgets/map_scene_builder.h"
#include "widgets/map_view.h"
#include "widgets/package_views_panel.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"
#include "widgets/route_list_panel.h"
#include "widgets/studio_project.h"
#include "widgets/widget_resources.h"

namespace viewseq::widgets {

namespace fs = std::filesystem;

inline constexpr int kMaxRecentFiles = 8;

inline fs::path ToPath(const QString& s) { return fs::path(s.toStdString()); }
inline QString ToQString(const fs::path& p) { return QString::fromStdString(p.string()); }

struct MainWindow::Impl {
  Q_DECLARE_TR_FUNCTIONS(MainWindow)

 public:
  MainWindow* self = nullptr;
  StudioOptions options;
  MapView* view = nullptr;
  RouteDocument* routes = nullptr;
  RouteEditor* editor = nullptr;
  JobRunner* jobs = nullptr;
  LogPanel* log = nullptr;
  LayerPanel* layers = nullptr;
  PackageViewsPanel* package_views = nullptr;  // an opened .vsroute's views
  QDockWidget* package_dock = nullptr;
  RouteListPanel* route_list = nullptr;
  QLabel* status_text = nullptr;
  QLabel* hover_text = nullptr;
  QProgressBar* progress = nullptr;
  QPushButton* cancel = nullptr;
  QMenu* recent_menu = nullptr;
  QMenu* view_menu = nullptr;
  QTimer autosave;
  QVBoxLayout* route_page_layout = nullptr;  // the Routes dock: list, then the workflow
  QByteArray default_state;                  // dock layout as built (View > Reset layout)
  QAction* select_tool = nullptr;
  QAction* draw_tool = nullptr;
  // The untouched built-in campus: its cached dataset and map are not project changes.
  bool campus_demo = false;

  StudioProject project;
  bool settings_dirty = false;
  std::optional<Dataset> dataset;
  std::optional<Map> map;
  // The map so far while a Build map job runs (shown instead of `map`; dropped when the job
  // ends, so a cancelled job leaves the view as it was).
  std::optional<Map> live_map;
  std::optional<Scene> world;
  MapScene base_scene;  // everything except routes

  // Actions that depend on state.
  QAction* save = nullptr;
  QAction* simulate = nullptr;
  QAction* build_map = nullptr;
  QAction* finish_route = nullptr;
  QAction* cancel_route = nullptr;
  QAction* top_view = nullptr;
  QString last_error;  // the last error shown (ShowError), for tests

  // The project: title, scene, settings, files, recent files, recovery, the campus demo
  // (main_window.cc).
  QString RecoveryFile() const;
  fs::path CampusCacheDir() const;
  void UpdateTitle();
  void RebuildScene(bool fit);
  void SyncProjectFromState();
  void ApplyProjectSettings();
  void ShowError(const QString& title, const QString& message);
  // Loads the data a project refers to (dataset, map, world) and shows it.
  void LoadProjectData();
  void AddRecent(const QString& file);
  void UpdateRecentMenu();
  // Asks whether to save a dirty project; false when the user cancelled.
  bool MaybeSave();
  bool Save();
  bool SaveAs();
  void NewProject();
  void WriteRecovery();
  void OfferRecovery();
  void StartCampus();
  // Warns when a route runs through a building of the world: a camera cannot stand there,
  // and its views would show the walls from inside.
  void WarnAboutBuildings(int route_id);

  // Jobs: simulate the acquisition, build the map (mainwindow_jobs.cc).
  void StartSimulate(bool then_map);
  void StartBuildMap();
  void ShowLiveMap(const Map& partial);

  // Layout: the window on the screen (mainwindow_layout.cc).
  QRect AvailableScreen() const;
  // The first start: 1280 x 800, or 90 % of a smaller screen (never below 1024 x 700 when the
  // screen has that much).
  void FitDefaultSize();
  // Window geometry never exceeds the screen (a geometry saved on a larger screen, a dock
  // that asked for more room); the window stays where it can be reached.
  void KeepOnScreen(bool place_floating_docks = false);
  void ResetLayout();

  // Help (mainwindow_actions.cc).
  void ShowShortcuts();
  void ShowGettingStarted();
};

// What the constructor's steps build and pass on: the docks, the actions Impl does not keep,
// the menus and the toolbar that later steps and the other parts (mainwindow_*.cc) add to.
struct MainWindow::Parts {
  QDockWidget* layer_dock = nullptr;
  QDockWidget* route_dock = nullptr;
  QDockWidget* log_dock = nullptr;
  QWidget* route_page = nullptr;  // the Routes dock's page
  QAction* new_project = nullptr;
  QAction* open = nullptr;
  QAction* save_as = nullptr;
  QAction* import_routes = nullptr;
  QAction* export_json = nullptr;
  QAction* export_csv = nullptr;
  QAction* quit = nullptr;
  QAction* undo = nullptr;
  QAction* redo = nullptr;
  QAction* draw = nullptr;
  QActionGroup* tool_group = nullptr;  // Select, Draw (and the measure tool)
  QAction* snap = nullptr;
  QAction* fit = nullptr;
  QAction* orbit = nullptr;
  QAction* zoom_in = nullptr;
  QAction* zoom_out = nullptr;
  QAction* cancel_job = nullptr;
  QAction* reset_layout = nullptr;
  QAction* shortcuts = nullptr;
  QAction* getting_started = nullptr;
  QAction* about = nullptr;
  QMenu* route_menu = nullptr;
  QMenu* jobs_menu = nullptr;
  QAction* jobs_separator = nullptr;    // the inspection jobs go before it
  QAction* layout_separator = nullptr;  // View: the Images dock goes before it
  QToolBar* tools = nullptr;
};

}  // namespace viewseq::widgets

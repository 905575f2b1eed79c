#include "widgets/main_window.h"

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
#include "engine/mapping/posed_map.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/package/route_package.h"
#include "engine/world/condition.h"
#include "engine/world/scene.h"
#include "engine/world/simulator.h"
#include "widgets/about_dialog.h"
#include "widgets/job_runner.h"
#include "widgets/layer_panel.h"
#include "widgets/log_panel.h"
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
namespace {

constexpr int kMaxRecentFiles = 8;

fs::path ToPath(const QString& s) { return fs::path(s.toStdString()); }
QString ToQString(const fs::path& p) { return QString::fromStdString(p.string()); }

}  // namespace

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

  QString RecoveryFile() const {
    const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    return dir + "/recovery.vsproj";
  }
  fs::path CampusCacheDir() const {
    const QString dir = QStandardPaths::writableLocation(QStandardPaths::CacheLocation);
    const QString key =
        QStringLiteral("campus-w%1-f%2").arg(options.campus_width).arg(options.campus_frames);
    return ToPath(dir) / key.toStdString();
  }

  void UpdateTitle() {
    const QString name = project.file.empty() ? QString::fromStdString(project.name)
                                              : QFileInfo(ToQString(project.file)).fileName();
    self->setWindowTitle(QStringLiteral("%1[*] - ViewSeq Studio").arg(name));
    self->setWindowModified(self->IsDirty());
  }

  void RebuildScene(bool fit) {
    base_scene = MapScene();
    if (world) AddWorldToScene(*world, &base_scene);
    const std::optional<Map>& shown_map = live_map ? live_map : map;
    if (dataset) AddDatasetToScene(*dataset, !shown_map.has_value(), &base_scene);
    if (shown_map) AddMapToScene(*shown_map, &base_scene);
    MapScene scene = base_scene;
    scene.routes = routes->SceneRoutes();
    view->SetScene(scene, fit);
    emit self->SceneRebuilt();
  }

  void SyncProjectFromState() {
    project.routes = routes->routes();
    project.settings["route_spacing_m"] = editor->default_spacing();
    project.settings["snap_to_grid"] = editor->snap_to_grid();
    project.settings["grid_spacing_m"] = view->grid_spacing();
    project.settings["point_size_px"] = view->point_size();
  }

  void ApplyProjectSettings() {
    const nlohmann::json& s = project.settings;
    if (s.contains("grid_spacing_m") && s["grid_spacing_m"].is_number()) {
      view->SetGridSpacing(s["grid_spacing_m"].get<double>());
    }
    if (s.contains("point_size_px") && s["point_size_px"].is_number()) {
      view->SetPointSize(s["point_size_px"].get<double>());
    }
    if (s.contains("route_spacing_m") && s["route_spacing_m"].is_number()) {
      editor->SetDefaultSpacing(s["route_spacing_m"].get<double>());
    }
    if (s.contains("snap_to_grid") && s["snap_to_grid"].is_boolean()) {
      editor->SetSnapToGrid(s["snap_to_grid"].get<bool>());
    }
    layers->SyncFromView();
  }

  QString last_error;

  void ShowError(const QString& title, const QString& message) {
    LogError((title + ": " + message).toStdString());
    last_error = title + ": " + message;
    if (options.restore_state) QMessageBox::critical(self, title, message);
  }

  // Loads the data a project refers to (dataset, map, world) and shows it.
  void LoadProjectData() {
    dataset.reset();
    map.reset();
    world.reset();
    if (!project.world.empty()) world = ResolveWorld(project.world);
    if (!project.dataset.empty() && fs::exists(project.dataset)) {
      dataset = ReadDataset(project.dataset);
    }
    if (!project.map.empty() && fs::exists(project.map / "map.json")) map = LoadMap(project.map);
    editor->Select(-1, -1);
    routes->Reset(project.routes);
    settings_dirty = false;
    campus_demo = false;
    ApplyProjectSettings();
    RebuildScene(true);
    UpdateTitle();
    emit self->ProjectChanged();
  }

  void AddRecent(const QString& file) {
    QSettings settings;
    QStringList recent = settings.value("recentFiles").toStringList();
    recent.removeAll(file);
    recent.prepend(file);
    while (recent.size() > kMaxRecentFiles) recent.removeLast();
    settings.setValue("recentFiles", recent);
    UpdateRecentMenu();
  }

  void UpdateRecentMenu() {
    recent_menu->clear();
    const QStringList recent = QSettings().value("recentFiles").toStringList();
    for (const QString& file : recent) {
      QAction* a = recent_menu->addAction(QFileInfo(file).fileName());
      a->setToolTip(file);
      QObject::connect(a, &QAction::triggered, self, [this, file] {
        if (MaybeSave()) self->OpenPath(file);
      });
    }
    recent_menu->setEnabled(!recent.isEmpty());
  }

  // Asks whether to save a dirty project; false when the user cancelled.
  bool MaybeSave() {
    if (!self->IsDirty() || !options.restore_state) return true;
    // The buttons' texts are the studio's own, so they are translated even where Qt's
    // translations are not installed.
    QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"),
                    tr("The project has unsaved changes. Save them?"),
                    QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, self);
    box.button(QMessageBox::Save)->setText(tr("&Save"));
    box.button(QMessageBox::Discard)->setText(tr("&Discard"));
    box.button(QMessageBox::Cancel)->setText(tr("Cancel"));
    box.setDefaultButton(QMessageBox::Save);
    const int answer = box.exec();
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return Save();
    return true;
  }

  bool Save() {
    if (project.file.empty()) return SaveAs();
    return self->SaveProjectAs(ToQString(project.file));
  }

  bool SaveAs() {
    const QString file = QFileDialog::getSaveFileName(self, tr("Save project"), QString(),
                                                      tr("ViewSeq projects (*.vsproj)"));
    if (file.isEmpty()) return false;
    return self->SaveProjectAs(file.endsWith(".vsproj") ? file : file + ".vsproj");
  }

  void NewProject() {
    if (!MaybeSave()) return;
    project = StudioProject();
    dataset.reset();
    map.reset();
    world.reset();
    routes->Reset({});
    settings_dirty = false;
    campus_demo = false;
    RebuildScene(true);
    UpdateTitle();
    emit self->ProjectChanged();
  }

  void WriteRecovery() {
    if (!self->IsDirty()) return;
    try {
      SyncProjectFromState();
      QDir().mkpath(QFileInfo(RecoveryFile()).absolutePath());
      WriteStudioProject(project, ToPath(RecoveryFile()));
      LogDebug("autosaved to " + RecoveryFile().toStdString());
    } catch (const std::exception& e) {
      LogWarning(std::string("autosave failed: ") + e.what());
    }
  }

  void OfferRecovery() {
    if (!QFileInfo::exists(RecoveryFile())) return;
    const auto answer = QMessageBox::question(
        self, tr("Recover project"),
        tr("ViewSeq Studio did not exit normally. Restore the autosaved project?"));
    if (answer == QMessageBox::Yes) {
      try {
        const fs::path file = project.file;
        project = ReadStudioProject(ToPath(RecoveryFile()));
        project.file = file;
        LoadProjectData();
        settings_dirty = true;
        UpdateTitle();
      } catch (const std::exception& e) {
        ShowError(tr("Recovery failed"), QString::fromStdString(e.what()));
      }
    }
    QFile::remove(RecoveryFile());
  }

  // Jobs ----------------------------------------------------------------------------------

  void StartSimulate(bool then_map) {
    const Scene scene = world ? *world : BuildCampusScene(1);
    const fs::path out = project.dataset.empty() ? CampusCacheDir() / "dataset" : project.dataset;
    SimulationOptions sim;
    sim.camera = Camera::Equirectangular(options.campus_width, options.campus_width / 2);
    sim.max_frames = options.campus_frames;
    sim.write_depth = false;
    const std::string world_name = project.world.empty() ? "campus" : project.world;
    jobs->Start(tr("Simulate acquisition"),
                [this, scene, out, sim, then_map, world_name](const Progress& progress) {
                  SimulateAcquisition(scene, viewseq::SceneRoute(scene, "acquisition"),
                                      ConditionPreset("acquisition"), sim, out, progress);
                  Dataset result = ReadDataset(out);
                  return std::function<void()>([this, result, out, world_name, then_map] {
                    dataset = result;
                    settings_dirty = settings_dirty || project.dataset != out || !campus_demo;
                    project.dataset = out;
                    if (project.world.empty()) project.world = world_name;
                    RebuildScene(false);
                    if (then_map) QTimer::singleShot(0, self, [this] { StartBuildMap(); });
                  });
                });
  }

  void StartBuildMap() {
    if (!dataset) {
      ShowError(tr("Build map"), tr("Open or simulate a dataset first."));
      return;
    }
    const Dataset data = *dataset;
    const fs::path out =
        project.map.empty()
            ? (project.dataset.empty() ? CampusCacheDir() : project.dataset.parent_path()) /
                  (data.name.empty() ? std::string("map") : data.name + "-map")
            : project.map;
    // About twenty views of the growing map per run, drawn on the GUI thread.
    MappingObserver observer;
    observer.every_frames = std::max(1, static_cast<int>(data.frames.size()) / 20);
    observer.on_partial_map = [this](const Map& partial) {
      auto shared = std::make_shared<const Map>(partial);
      QMetaObject::invokeMethod(
          self, [this, shared] { ShowLiveMap(*shared); }, Qt::QueuedConnection);
    };
    jobs->Start(tr("Build map"), [this, data, out, observer](const Progress& progress) {
      MappingReport report;
      Map result;
      if (data.HasOdometry() || data.per_frame_cameras.empty()) {
        MappingOptions mapping;
        mapping.camera_height_m = 1.2;
        result = BuildMapFromSequence(data, mapping, progress, &report, observer);
      } else {
        result = BuildPosedMap(data, PosedMapOptions(), progress, &report);
      }
      progress.ThrowIfCancelled();
      SaveMap(result, out);
      return std::function<void()>([this, result, out] {
        map = result;
        live_map.reset();
        settings_dirty = settings_dirty || project.map != out || !campus_demo;
        project.map = out;
        RebuildScene(false);
      });
    });
  }

  void ShowLiveMap(const Map& partial) {
    if (!jobs->IsRunning()) return;  // arrived after the job ended
    live_map = partial;
    RebuildScene(false);
    status_text->setText(tr("Build map: %1 frames tracked, %2 points")
                             .arg(partial.keyframes.size())
                             .arg(partial.points.size()));
    emit self->LiveMapShown(static_cast<int>(partial.keyframes.size()),
                            static_cast<int>(partial.points.size()));
  }

  // Warns when a route runs through a building of the world: a camera cannot stand there,
  // and its views would show the walls from inside.
  void WarnAboutBuildings(int route_id) {
    const StudioRoute* r = routes->Find(route_id);
    if (r == nullptr || base_scene.boxes.empty()) return;
    for (std::size_t i = 1; i < r->vertices.size(); ++i) {
      const Eigen::Vector2d a = r->vertices[i - 1], b = r->vertices[i];
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.25));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
        for (const SceneBox& box : base_scene.boxes) {
          if (box.max.z() - box.min.z() < 2.0) continue;  // hedges, benches: not buildings
          if (p.x() > box.min.x() && p.x() < box.max.x() && p.y() > box.min.y() &&
              p.y() < box.max.y()) {
            const QString text =
                tr("Route %1 runs through a building near (%2, %3) m: no camera can stand there")
                    .arg(r->name)
                    .arg(p.x(), 0, 'f', 1)
                    .arg(p.y(), 0, 'f', 1);
            LogWarning(text.toStdString());
            status_text->setText(text);
            return;
          }
        }
      }
    }
  }

  // Layout -------------------------------------------------------------------------------

  QRect AvailableScreen() const {
    const QScreen* screen = self->screen() ? self->screen() : QGuiApplication::primaryScreen();
    return screen ? screen->availableGeometry() : QRect(0, 0, 1280, 800);
  }

  // The first start: 1280 x 800, or 90 % of a smaller screen (never below 1024 x 700 when the
  // screen has that much).
  void FitDefaultSize() {
    const QRect screen = AvailableScreen();
    const int w = std::min(1280, std::max(std::min(1024, screen.width()), screen.width() * 9 / 10));
    const int h = std::min(800, std::max(std::min(700, screen.height()), screen.height() * 9 / 10));
    self->resize(w, h);
    self->move(screen.center() - QPoint(w / 2, h / 2));
  }

  // Window geometry never exceeds the screen (a geometry saved on a larger screen, a dock
  // that asked for more room); the window stays where it can be reached.
  void KeepOnScreen(bool place_floating_docks = false) {
    if (self->isMaximized() || self->isFullScreen()) return;
    const QRect screen = AvailableScreen();
    QRect g = self->frameGeometry();
    const QSize frame = g.size() - self->size();
    const QSize size = self->size().boundedTo(screen.size() - frame);
    if (size != self->size()) self->resize(size);
    g = self->frameGeometry();
    QPoint at = g.topLeft();
    at.setX(
        std::clamp(at.x(), screen.left(), std::max(screen.left(), screen.right() - g.width() + 1)));
    at.setY(
        std::clamp(at.y(), screen.top(), std::max(screen.top(), screen.bottom() - g.height() + 1)));
    if (at != g.topLeft()) self->move(at);
    // At the start, floating docks come back beside the window rather than on top of it, and
    // on screen (later the user places them).
    if (!place_floating_docks) return;
    for (QDockWidget* dock : self->findChildren<QDockWidget*>()) {
      if (!dock->isFloating() || !dock->isVisible()) continue;
      QRect d = dock->frameGeometry();
      d.setSize(d.size().boundedTo(screen.size()));
      if (d.intersects(self->frameGeometry())) {
        const int right = self->frameGeometry().right() + 1;
        d.moveLeft(right + d.width() <= screen.right() ? right : screen.left());
      }
      d.moveTop(
          std::clamp(d.top(), screen.top(), std::max(screen.top(), screen.bottom() - d.height())));
      dock->setGeometry(d);
    }
  }

  void ResetLayout() {
    self->restoreState(default_state);
    for (QDockWidget* dock : self->findChildren<QDockWidget*>()) dock->setFloating(false);
    self->restoreState(default_state);
    KeepOnScreen();
    status_text->setText(tr("Layout reset"));
  }

  void ShowShortcuts() {
    QString text = tr(
        "<table>"
        "<tr><td><b>S</b></td><td>Select tool: click a route, vertex or location; drag a vertex "
        "or location</td></tr>"
        "<tr><td><b>Ctrl+R</b></td><td>Draw a new route: click adds a vertex</td></tr>"
        "<tr><td><b>Enter</b>, double click</td><td>Finish the route</td></tr>"
        "<tr><td><b>Esc</b></td><td>Cancel drawing</td></tr>"
        "<tr><td><b>Delete</b></td><td>Delete the selected vertex, or the selected route</td></tr>"
        "<tr><td><b>Ctrl+Z</b>, <b>Ctrl+Y</b></td><td>Undo, redo</td></tr>"
        "<tr><td><b>Ctrl+G</b></td><td>Snap to grid</td></tr>"
        "<tr><td><b>F</b>, <b>T</b>, <b>3</b></td><td>Fit all, top view, 3D view</td></tr>"
        "<tr><td><b>+</b>, <b>-</b>, wheel</td><td>Zoom</td></tr>"
        "<tr><td><b>Ctrl+M</b></td><td>Build map</td></tr>"
        "<tr><td><b>Ctrl+Shift+G</b>, <b>Ctrl+Shift+E</b></td><td>Generate views, evaluate "
        "the selected route</td></tr>"
        "<tr><td><b>Ctrl+.</b></td><td>Cancel the running job</td></tr>"
        "</table>");
    text +=
        tr("<table>"
           "<tr><td><b>M</b></td><td>Measure a distance: click two points; Esc clears</td></tr>"
           "<tr><td><b>Ctrl+Shift+C</b></td><td>Coverage: where views can be generated "
           "well</td></tr>"
           "</table>");
    text +=
        tr("<table>"
           "<tr><td><b>Ctrl+I</b></td><td>Images: click a keyframe or a map point to see its "
           "images; the slider scrubs through the acquisition</td></tr>"
           "</table>");
    if (options.restore_state) QMessageBox::information(self, tr("Keyboard shortcuts"), text);
  }

  void ShowGettingStarted() {
    const QString text =
        tr("<p><b>Getting started</b></p><ol>"
           "<li>The campus demo builds its dataset and map in the background (status bar).</li>"
           "<li>Draw a route (Ctrl+R): click vertices on the map, Enter finishes. The Select "
           "tool (S) moves vertices; the Routes dock edits them numerically.</li>"
           "<li>Save the project (Ctrl+S), then Generate views, Evaluate and Export with the "
           "buttons under the route list; the line under them says what is missing.</li>"
           "</ol><p>Help &gt; Keyboard shortcuts lists the keys.</p>");
    if (options.restore_state) QMessageBox::information(self, tr("Getting started"), text);
  }

  void StartCampus() {
    world = BuildCampusScene(1);
    project = StudioProject();
    project.name = tr("campus demo").toStdString();
    project.world = "campus";
    std::vector<StudioRoute> demo;
    for (const char* name : {"acquisition", "test"}) {
      const auto it = world->routes.find(name);
      if (it == world->routes.end()) continue;
      StudioRoute r;
      r.id = static_cast<int>(demo.size()) + 1;
      r.name = QString::fromLatin1(name);
      r.vertices = it->second;
      r.editable = std::string(name) != "acquisition";
      demo.push_back(r);
    }
    project.routes = demo;
    const fs::path cache = CampusCacheDir();
    project.dataset = cache / "dataset";
    project.map = cache / "map";
    routes->Reset(project.routes);
    try {
      if (IsDatasetFolder(project.dataset)) dataset = ReadDataset(project.dataset);
      if (fs::exists(project.map / "map.json")) map = LoadMap(project.map);
    } catch (const std::exception& e) {
      // A damaged cache is rebuilt.
      LogWarning(std::string("campus cache unusable, rebuilding: ") + e.what());
      dataset.reset();
      map.reset();
    }
    campus_demo = true;
    RebuildScene(true);
    UpdateTitle();
    emit self->ProjectChanged();
    if (!options.build_campus) return;
    if (!dataset) {
      StartSimulate(true);
    } else if (!map) {
      StartBuildMap();
    }
  }
};

MainWindow::MainWindow(const StudioOptions& options, QWidget* parent)
    : QMainWindow(parent), impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.self = this;
  d.options = options;
  EnsureWidgetResources();
  setWindowIcon(QIcon(":/viewseq/viewseq-studio.svg"));
  setObjectName("MainWindow");

  d.view = new MapView(this);
  setCentralWidget(d.view);
  d.routes = new RouteDocument(this);
  d.editor = new RouteEditor(d.view, d.routes, this);
  d.jobs = new JobRunner(this);

  // Docks.
  d.layers = new LayerPanel(d.view, this);
  auto* layer_dock = new QDockWidget(tr("Layers"), this);
  layer_dock->setObjectName("LayersDock");
  // The side docks scroll rather than force the window taller than a small screen.
  auto scrolled = [this](QWidget* page) {
    auto* area = new QScrollArea(this);
    area->setWidget(page);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    area->setMinimumWidth(page->minimumSizeHint().width());
    return area;
  };
  layer_dock->setWidget(scrolled(d.layers));
  addDockWidget(Qt::LeftDockWidgetArea, layer_dock);
  d.route_list = new RouteListPanel(d.routes, d.editor, this);
  auto* route_dock = new QDockWidget(tr("Routes"), this);
  route_dock->setObjectName("RoutesDock");
  auto* route_page = new QWidget(this);
  d.route_page_layout = new QVBoxLayout(route_page);
  d.route_page_layout->setContentsMargins(0, 0, 0, 0);
  d.route_page_layout->addWidget(d.route_list, 1);
  route_dock->setWidget(scrolled(route_page));
  addDockWidget(Qt::LeftDockWidgetArea, route_dock);
  // One above the other they do not fit 700 px of height with a bottom dock open: tabbed,
  // the Routes dock (where the workflow is) in front.
  tabifyDockWidget(layer_dock, route_dock);
  route_dock->raise();
  d.log = new LogPanel(this);
  d.log->InstallAsEngineSink();
  auto* log_dock = new QDockWidget(tr("Log"), this);
  log_dock->setObjectName("LogDock");
  log_dock->setWidget(d.log);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock);
  log_dock->hide();
  d.package_views = new PackageViewsPanel(this);
  d.package_dock = new QDockWidget(tr("Package views"), this);
  d.package_dock->setObjectName("PackageViewsDock");
  d.package_dock->setWidget(d.package_views);
  addDockWidget(Qt::RightDockWidgetArea, d.package_dock);
  d.package_dock->hide();

  // Status bar: message, cursor position, job progress and Cancel.
  d.status_text = new QLabel(this);
  d.hover_text = new QLabel(this);
  d.progress = new QProgressBar(this);
  d.progress->setRange(0, 1000);
  d.progress->setMaximumWidth(220);
  d.progress->setTextVisible(true);
  d.progress->setAccessibleName(tr("Job progress"));
  d.progress->hide();
  d.cancel = new QPushButton(QIcon(":/viewseq/icons/cancel.svg"), tr("Cancel"), this);
  d.cancel->setToolTip(tr("Cancel the running job; the project stays as it was"));
  d.cancel->setAccessibleName(tr("Cancel job"));
  d.cancel->hide();
  statusBar()->addWidget(d.status_text, 1);
  statusBar()->addPermanentWidget(d.hover_text);
  statusBar()->addPermanentWidget(d.progress);
  statusBar()->addPermanentWidget(d.cancel);
  connect(d.cancel, &QPushButton::clicked, d.jobs, &JobRunner::Cancel);

  // Actions.
  auto icon = [](const char* name) {
    return QIcon(QStringLiteral(":/viewseq/icons/%1.svg").arg(name));
  };
  auto make = [this](const QIcon& i, const QString& text, const QKeySequence& key,
                     const QString& tip) {
    auto* a = new QAction(i, text, this);
    if (!key.isEmpty()) a->setShortcut(key);
    a->setToolTip(key.isEmpty()
                      ? tip
                      : QStringLiteral("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
    a->setStatusTip(tip);
    return a;
  };
  QAction* new_project =
      make(icon("new"), tr("&New project"), QKeySequence::New, tr("Start an empty project"));
  QAction* open = make(icon("open"), tr("&Open..."), QKeySequence::Open,
                       tr("Open a project, a dataset folder or a Strecha scene"));
  d.save = make(icon("save"), tr("&Save"), QKeySequence::Save, tr("Save the project"));
  QAction* save_as = make(QIcon(), tr("Save &as..."), QKeySequence::SaveAs,
                          tr("Save the project under a new name"));
  QAction* import_routes = make(QIcon(), tr("&Import routes..."), QKeySequence(),
                                tr("Add routes from a JSON or CSV file"));
  QAction* export_json = make(QIcon(), tr("Export routes as &JSON..."), QKeySequence(),
                              tr("Write the routes in the engine's JSON format"));
  QAction* export_csv = make(QIcon(), tr("Export routes as &CSV..."), QKeySequence(),
                             tr("Write the route vertices as CSV"));
  QAction* quit = make(QIcon(), tr("&Quit"), QKeySequence::Quit, tr("Quit ViewSeq Studio"));
  QAction* undo = d.routes->undo_stack()->createUndoAction(this, tr("&Undo"));
  undo->setIcon(icon("undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = d.routes->undo_stack()->createRedoAction(this, tr("&Redo"));
  redo->setIcon(icon("redo"));
  redo->setShortcuts({QKeySequence(QKeySequence::Redo), QKeySequence(tr("Ctrl+Y"))});
  d.select_tool = make(icon("select"), tr("&Select"), QKeySequence(tr("S")),
                       tr("Select a route, vertex or location; drag to move, Delete removes"));
  d.select_tool->setObjectName("SelectToolAction");
  d.select_tool->setCheckable(true);
  d.select_tool->setChecked(true);
  QAction* draw = d.draw_tool =
      make(icon("draw_route"), tr("&Draw route"), QKeySequence(tr("Ctrl+R")),
           tr("Draw a new route: click to add vertices"));
  draw->setObjectName("DrawRouteAction");
  draw->setCheckable(true);
  auto* tool_group = new QActionGroup(this);
  tool_group->addAction(d.select_tool);
  tool_group->addAction(draw);
  d.finish_route = make(QIcon(), tr("&Finish route"), QKeySequence(),
                        tr("Finish the route being drawn (Enter)"));
  d.cancel_route = make(QIcon(), tr("Ca&ncel drawing"), QKeySequence(),
                        tr("Discard the route being drawn (Esc)"));
  QAction* snap = make(icon("snap_grid"), tr("&Snap to grid"), QKeySequence(tr("Ctrl+G")),
                       tr("Round vertices to the grid"));
  snap->setCheckable(true);
  QAction* fit =
      make(icon("fit_all"), tr("&Fit all"), QKeySequence(tr("F")), tr("Show everything"));
  d.top_view = make(icon("top_view"), tr("&Top view"), QKeySequence(tr("T")),
                    tr("Orthographic view from above"));
  QAction* orbit = make(icon("orbit_view"), tr("&3D view"), QKeySequence(tr("3")),
                        tr("Perspective view; right drag rotates"));
  QAction* zoom_in = make(QIcon(), tr("Zoom &in"), QKeySequence::ZoomIn, tr("Zoom in"));
  QAction* zoom_out = make(QIcon(), tr("Zoom &out"), QKeySequence::ZoomOut, tr("Zoom out"));
  d.simulate = make(icon("simulate"), tr("&Simulate acquisition"), QKeySequence(),
                    tr("Render the acquisition route of the world into a dataset"));
  d.build_map = make(icon("build_map"), tr("Build &map"), QKeySequence(tr("Ctrl+M")),
                     tr("Build the map from the dataset"));
  QAction* cancel_job = make(icon("cancel"), tr("&Cancel job"), QKeySequence(tr("Ctrl+.")),
                             tr("Cancel the running job"));
  cancel_job->setObjectName("CancelJobAction");
  QAction* reset_layout = make(QIcon(), tr("&Reset layout"), QKeySequence(),
                               tr("Put the docks back where they were at the first start"));
  QAction* shortcuts = make(QIcon(), tr("&Keyboard shortcuts"), QKeySequence(tr("F1")),
                            tr("The keys of the map and the tools"));
  QAction* getting_started =
      make(QIcon(), tr("&Getting started"), QKeySequence(), tr("What to do first"));
  QAction* about =
      make(QIcon(), tr("&About ViewSeq Studio"), QKeySequence(), tr("Versions and licence"));

  connect(new_project, &QAction::triggered, this, [this] { impl_->NewProject(); });
  connect(open, &QAction::triggered, this, [this] {
    if (!impl_->MaybeSave()) return;
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open project or dataset"), QString(),
                                     tr("Projects, route packages and datasets (*.vsproj *.vsroute "
                                        "dataset.json);;All files (*)"));
    if (path.isEmpty()) return;
    OpenPath(QFileInfo(path).fileName() == "dataset.json" ? QFileInfo(path).absolutePath() : path);
  });
  connect(d.save, &QAction::triggered, this, [this] { impl_->Save(); });
  connect(save_as, &QAction::triggered, this, [this] { impl_->SaveAs(); });
  connect(import_routes, &QAction::triggered, this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Import routes"), QString(),
                                                      tr("Routes (*.json *.csv)"));
    if (file.isEmpty()) return;
    try {
      const auto imported = file.endsWith(".csv", Qt::CaseInsensitive)
                                ? ReadRoutesCsv(file.toStdString())
                                : ReadRoutesJson(file.toStdString());
      impl_->routes->undo_stack()->beginMacro(tr("Import routes"));
      for (const StudioRoute& r : imported)
        impl_->routes->AddRoute(r.name, r.vertices, r.spacing_m);
      impl_->routes->undo_stack()->endMacro();
    } catch (const std::exception& e) {
      impl_->ShowError(tr("Import failed"), QString::fromStdString(e.what()));
    }
  });
  auto export_routes = [this](bool csv) {
    const QString file = QFileDialog::getSaveFileName(
        this, tr("Export routes"), QString(), csv ? tr("CSV (*.csv)") : tr("JSON (*.json)"));
    if (file.isEmpty()) return;
    try {
      if (csv) {
        WriteRoutesCsv(file.toStdString(), impl_->routes->routes());
      } else {
        WriteRoutesJson(file.toStdString(), impl_->routes->routes());
      }
      impl_->status_text->setText(tr("Routes written to %1").arg(file));
    } catch (const std::exception& e) {
      impl_->ShowError(tr("Export failed"), QString::fromStdString(e.what()));
    }
  };
  connect(export_json, &QAction::triggered, this, [export_routes] { export_routes(false); });
  connect(export_csv, &QAction::triggered, this, [export_routes] { export_routes(true); });
  connect(quit, &QAction::triggered, this, &QWidget::close);
  connect(draw, &QAction::triggered, this, [this] {
    if (!impl_->editor->IsActive()) impl_->editor->Start();
  });
  connect(d.select_tool, &QAction::triggered, this, [this] { impl_->editor->Finish(); });
  connect(reset_layout, &QAction::triggered, this, [this] { impl_->ResetLayout(); });
  connect(shortcuts, &QAction::triggered, this, [this] { impl_->ShowShortcuts(); });
  connect(getting_started, &QAction::triggered, this, [this] { impl_->ShowGettingStarted(); });
  connect(d.finish_route, &QAction::triggered, d.editor, &RouteEditor::Finish);
  connect(d.cancel_route, &QAction::triggered, d.editor, &RouteEditor::Cancel);
  connect(snap, &QAction::toggled, this, [this](bool on) {
    impl_->editor->SetSnapToGrid(on);
    impl_->settings_dirty = true;
    impl_->UpdateTitle();
  });
  connect(fit, &QAction::triggered, d.view, &MapView::FitAll);
  connect(d.top_view, &QAction::triggered, this, [this] { impl_->view->SetTopView(true); });
  connect(orbit, &QAction::triggered, this, [this] { impl_->view->SetTopView(false); });
  connect(zoom_in, &QAction::triggered, this, [this] { impl_->view->Zoom(1.25); });
  connect(zoom_out, &QAction::triggered, this, [this] { impl_->view->Zoom(0.8); });
  connect(d.simulate, &QAction::triggered, this, [this] { impl_->StartSimulate(false); });
  connect(d.build_map, &QAction::triggered, this, [this] { impl_->StartBuildMap(); });
  connect(cancel_job, &QAction::triggered, d.jobs, &JobRunner::Cancel);
  connect(about, &QAction::triggered, this, [this] { AboutDialog(this).exec(); });

  // Menus.
  QMenu* file_menu = menuBar()->addMenu(tr("&File"));
  file_menu->addAction(new_project);
  file_menu->addAction(open);
  d.recent_menu = file_menu->addMenu(tr("Open &recent"));
  file_menu->addAction(d.save);
  file_menu->addAction(save_as);
  file_menu->addSeparator();
  AddDataImport(file_menu);
  file_menu->addAction(import_routes);
  file_menu->addAction(export_json);
  file_menu->addAction(export_csv);
  AddPackageExport(file_menu);
  file_menu->addSeparator();
  file_menu->addAction(quit);
  QMenu* edit_menu = menuBar()->addMenu(tr("&Edit"));
  edit_menu->addAction(undo);
  edit_menu->addAction(redo);
  QMenu* route_menu = menuBar()->addMenu(tr("&Route"));
  route_menu->addAction(d.select_tool);
  route_menu->addAction(draw);
  route_menu->addAction(d.finish_route);
  route_menu->addAction(d.cancel_route);
  route_menu->addAction(snap);
  d.view_menu = menuBar()->addMenu(tr("&View"));
  d.view_menu->addAction(fit);
  d.view_menu->addAction(d.top_view);
  d.view_menu->addAction(orbit);
  d.view_menu->addAction(zoom_in);
  d.view_menu->addAction(zoom_out);
  d.view_menu->addSeparator();
  d.view_menu->addAction(layer_dock->toggleViewAction());
  d.view_menu->addAction(route_dock->toggleViewAction());
  d.view_menu->addAction(log_dock->toggleViewAction());
  d.view_menu->addAction(d.package_dock->toggleViewAction());
  QAction* layout_separator = d.view_menu->addSeparator();
  d.view_menu->addAction(reset_layout);
  QMenu* jobs_menu = menuBar()->addMenu(tr("&Jobs"));
  jobs_menu->addAction(d.simulate);
  jobs_menu->addAction(d.build_map);
  QAction* jobs_separator = jobs_menu->addSeparator();
  jobs_menu->addAction(cancel_job);

  QToolBar* tools = addToolBar(tr("Main"));
  tools->setObjectName("MainToolBar");
  tools->addAction(new_project);
  tools->addAction(open);
  tools->addAction(d.save);
  tools->addSeparator();
  tools->addAction(undo);
  tools->addAction(redo);
  tools->addSeparator();
  tools->addAction(d.select_tool);
  tools->addAction(draw);
  tools->addAction(snap);
  tools->addSeparator();
  tools->addAction(fit);
  tools->addAction(d.top_view);
  tools->addAction(orbit);
  tools->addSeparator();
  tools->addAction(d.simulate);
  tools->addAction(d.build_map);
  tools->addAction(cancel_job);

  // Wiring.
  connect(d.routes, &RouteDocument::RoutesChanged, this,
          [this] { impl_->view->SetRoutes(impl_->routes->SceneRoutes()); });
  connect(d.routes->undo_stack(), &QUndoStack::cleanChanged, this,
          [this] { impl_->UpdateTitle(); });
  connect(d.routes->undo_stack(), &QUndoStack::indexChanged, this,
          [this] { impl_->UpdateTitle(); });
  connect(d.editor, &RouteEditor::StatusMessage, d.status_text, &QLabel::setText);
  connect(d.editor, &RouteEditor::ActiveChanged, this, [this](bool active) {
    impl_->finish_route->setEnabled(active);
    impl_->cancel_route->setEnabled(active);
    (active ? impl_->draw_tool : impl_->select_tool)->setChecked(true);
    if (!active) impl_->WarnAboutBuildings(impl_->editor->selected_route());
  });
  d.finish_route->setEnabled(false);
  d.cancel_route->setEnabled(false);
  connect(d.view, &MapView::Picked, this, [this](const MapPick& pick) {
    // Routes by name, locations by the label the map shows.
    const StudioRoute* route = impl_->routes->Find(pick.route_id);
    QString location;
    if (route != nullptr && pick.kind == MapPick::Kind::kLocation) {
      for (const SceneRoute& r : impl_->view->scene().routes) {
        if (r.id == pick.route_id && pick.index >= 0 &&
            pick.index < static_cast<int>(r.locations.size())) {
          location = QString::fromStdString(r.locations[pick.index].name);
        }
      }
    }
    impl_->status_text->setText(route ? pick.Describe(route->name, location) : pick.Describe());
  });
  connect(d.view, &MapView::HoverChanged, d.hover_text, &QLabel::setText);
  connect(d.jobs, &JobRunner::Started, this, [this](const QString& name) {
    impl_->progress->setValue(0);
    impl_->progress->setFormat(QStringLiteral("%p%"));
    impl_->progress->setToolTip(name);
    impl_->progress->show();
    impl_->cancel->show();
    impl_->status_text->setText(name);
    impl_->simulate->setEnabled(false);
    impl_->build_map->setEnabled(false);
  });
  connect(d.jobs, &JobRunner::ProgressChanged, this, [this](double f, const QString& stage) {
    impl_->progress->setValue(static_cast<int>(f * 1000));
    impl_->status_text->setText(impl_->jobs->current_name() + ": " + stage);
  });
  connect(d.jobs, &JobRunner::Idle, this, [this] {
    if (impl_->live_map) {
      impl_->live_map.reset();
      impl_->RebuildScene(false);
    }
    impl_->progress->hide();
    impl_->cancel->hide();
    impl_->simulate->setEnabled(true);
    impl_->build_map->setEnabled(true);
    impl_->UpdateTitle();
  });
  // A job that changes the project marks it in the result it applies (not every job does:
  // an export only writes a file).
  connect(d.jobs, &JobRunner::Succeeded, this, [this](const QString& name) {
    impl_->status_text->setText(tr("%1 finished").arg(name));
  });
  connect(d.jobs, &JobRunner::Cancelled, this, [this](const QString& name) {
    impl_->status_text->setText(tr("%1 cancelled; nothing was changed").arg(name));
  });
  connect(d.jobs, &JobRunner::Failed, this, [this](const QString& name, const QString& message) {
    impl_->status_text->setText(tr("%1 failed").arg(name));
    impl_->ShowError(tr("%1 failed").arg(name), message);
  });
  connect(&d.autosave, &QTimer::timeout, this, [this] { impl_->WriteRecovery(); });
  d.autosave.start(120 * 1000);

  AddInspectionDocks(jobs_menu, jobs_separator);
  AddImageBrowser(d.view_menu, layout_separator);
  // The workflow above the list, so that it stays in sight when the dock is short.
  d.route_page_layout->insertWidget(0, AddRouteWorkflow(jobs_menu, tools));
  d.route_page_layout->insertWidget(
      1, AddMapTools(d.view_menu, route_menu, tools, tool_group, d.options.show_coverage));
  route_dock->widget()->setMinimumWidth(route_page->minimumSizeHint().width());
  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->addAction(getting_started);
  help_menu->addAction(shortcuts);
  help_menu->addSeparator();
  help_menu->addAction(about);

  // Docks at the bottom span the whole width (the comparison needs it), the side docks the
  // height above them.
  setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
  // A dock that is opened may ask for more room than the screen has.
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    auto keep = [this] { QTimer::singleShot(0, this, [this] { impl_->KeepOnScreen(); }); };
    connect(dock, &QDockWidget::visibilityChanged, this, keep);
  }
  d.default_state = saveState();
  bool first_start = true;
  if (options.restore_state) {
    QSettings settings;
    first_start = !settings.contains("mainWindow/geometry");
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    restoreState(settings.value("mainWindow/state").toByteArray());
  }
  if (first_start) d.FitDefaultSize();
  d.KeepOnScreen(/*place_floating_docks=*/true);
  d.UpdateRecentMenu();

  if (options.open_path.isEmpty()) {
    d.StartCampus();
  } else {
    OpenPath(options.open_path);
  }
  if (options.restore_state) QTimer::singleShot(0, this, [this] { impl_->OfferRecovery(); });
  if (options.restore_state && first_start) {
    QTimer::singleShot(0, this, [this] { impl_->ShowGettingStarted(); });
  }
}

MainWindow::~MainWindow() {
  impl_->jobs->Cancel();
  impl_->jobs->WaitForIdle();
  // The route document and its undo stack are children destroyed after impl_; clearing the
  // stack emits signals whose receivers here would use impl_, so cut them first.
  impl_->routes->undo_stack()->disconnect(this);
  impl_->routes->disconnect(this);
}

MapView* MainWindow::map_view() const { return impl_->view; }
RouteDocument* MainWindow::routes() const { return impl_->routes; }
RouteEditor* MainWindow::route_editor() const { return impl_->editor; }
JobRunner* MainWindow::jobs() const { return impl_->jobs; }
PackageViewsPanel* MainWindow::package_views() const { return impl_->package_views; }

const StudioProject& MainWindow::project() const {
  impl_->project.routes = impl_->routes->routes();
  return impl_->project;
}

bool MainWindow::IsDirty() const {
  return impl_->settings_dirty || !impl_->routes->undo_stack()->isClean();
}

bool MainWindow::OpenPath(const QString& path, bool throw_errors) {
  Impl& d = *impl_;
  try {
    const fs::path p = ToPath(path);
    if (p.extension() == ".vsproj") {
      d.project = ReadStudioProject(p);
      d.LoadProjectData();
      d.AddRecent(ToQString(d.project.file));
    } else if (p.extension() == ".vsroute") {
      // A route package opens read-only: its route and locations on the map, nothing to save
      // back into it. Reading validates the whole package (checksums, models, views).
      const RoutePackageContents package = ReadRoutePackage(p);
      d.project = StudioProject();
      d.project.name = package.manifest.route_name + " (" + p.filename().string() + ")";
      StudioRoute route;
      route.id = 1;
      route.name = QString::fromStdString(package.manifest.route_name);
      route.vertices = package.manifest.route_polyline;
      route.editable = false;
      // The map shows the package's own locations: the placement spacing is not in the
      // manifest, so it is recovered from the locations (and the route shows none otherwise).
      std::vector<Eigen::Vector2d> positions;
      for (const PackageLocation& l : package.manifest.locations) {
        positions.push_back(l.world_from_cam.translation.head<2>());
      }
      const std::optional<double> spacing = SpacingThatPlaces(route.vertices, positions);
      route.spacing_m = spacing.value_or(0.0);
      d.project.routes.push_back(route);
      d.LoadProjectData();
      d.package_views->ShowPackage(package);
      d.package_dock->show();
      d.package_dock->raise();
      d.status_text->setText(tr("Opened route package %1 read-only: %2 locations, %3 views")
                                 .arg(path)
                                 .arg(package.manifest.locations.size())
                                 .arg(QString::fromStdString(package.manifest.view_method)));
      return true;
    } else {
      Dataset data = ReadDataset(p);
      d.project = StudioProject();
      d.project.name = data.name.empty() ? p.filename().string() : data.name;
      d.project.dataset = fs::absolute(p);
      if (data.synthetic && !data.world.empty()) d.project.world = data.world;
      d.LoadProjectData();
    }
    d.package_views->Clear();
    d.package_dock->hide();
    d.status_text->setText(tr("Opened %1").arg(path));
    return true;
  } catch (const std::exception& e) {
    if (throw_errors) throw;
    d.ShowError(tr("Cannot open %1").arg(path), QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::OpenDatasetAndMap(const QString& dataset, const QString& map, bool throw_errors) {
  Impl& d = *impl_;
  try {
    StudioProject project;
    const Dataset data = ReadDataset(ToPath(dataset));
    project.name = data.name.empty() ? ToPath(dataset).filename().string() : data.name;
    project.dataset = fs::absolute(ToPath(dataset));
    project.map = fs::absolute(ToPath(map));
    d.project = project;
    d.LoadProjectData();
    d.package_views->Clear();
    d.package_dock->hide();
    d.status_text->setText(tr("Opened %1 with the map %2").arg(dataset, map));
    return true;
  } catch (const std::exception& e) {
    if (throw_errors) throw;
    d.ShowError(tr("Cannot open %1").arg(dataset), QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::SaveProjectAs(const QString& file) {
  Impl& d = *impl_;
  try {
    d.SyncProjectFromState();
    WriteStudioProject(d.project, ToPath(file));
    d.project.file = fs::absolute(ToPath(file));
    if (d.project.name == "untitled" || d.project.name.empty()) {
      d.project.name = QFileInfo(file).completeBaseName().toStdString();
    }
    d.routes->undo_stack()->setClean();
    d.settings_dirty = false;
    QFile::remove(d.RecoveryFile());
    d.AddRecent(ToQString(d.project.file));
    d.UpdateTitle();
    d.status_text->setText(tr("Saved %1").arg(file));
    emit ProjectChanged();
    return true;
  } catch (const std::exception& e) {
    d.ShowError(tr("Cannot save %1").arg(file), QString::fromStdString(e.what()));
    return false;
  }
}

void MainWindow::WaitForJobs() {
  // A finished job may chain the next one (simulate, then map) from a zero timer.
  for (int quiet = 0; quiet < 3;) {
    if (impl_->jobs->IsRunning()) {
      impl_->jobs->WaitForIdle();
      quiet = 0;
    } else {
      QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
      ++quiet;
    }
  }
}

void MainWindow::StartSimulation(bool then_map) { impl_->StartSimulate(then_map); }

void MainWindow::StartMapBuilding() { impl_->StartBuildMap(); }

const Map* MainWindow::CurrentMap() const { return impl_->map ? &*impl_->map : nullptr; }

const Dataset* MainWindow::CurrentDataset() const {
  return impl_->dataset ? &*impl_->dataset : nullptr;
}

QString MainWindow::last_error() const { return impl_->last_error; }

bool MainWindow::Interactive() const { return impl_->options.restore_state; }

void MainWindow::RecordRouteViews(const QString& route_name, const QString& views_dir) {
  impl_->project.views_dirs[route_name.toStdString()] = ToPath(views_dir);
  impl_->settings_dirty = true;
  impl_->campus_demo = false;
  impl_->UpdateTitle();
  emit ProjectChanged();
}

void MainWindow::ReportError(const QString& title, const QString& message) {
  impl_->ShowError(title, message);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!impl_->MaybeSave()) {
    event->ignore();
    return;
  }
  impl_->jobs->Cancel();
  if (impl_->options.restore_state) {
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
  }
  QFile::remove(impl_->RecoveryFile());
  event->accept();
}

}  // namespace viewseq::widgets

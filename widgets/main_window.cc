#include "widgets/main_window_impl.h"

namespace viewseq::widgets {

QString MainWindow::Impl::RecoveryFile() const {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return dir + "/recovery.vsproj";
}

fs::path MainWindow::Impl::CampusCacheDir() const {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::CacheLocation);
  const QString key =
      QStringLiteral("campus-w%1-f%2").arg(options.campus_width).arg(options.campus_frames);
  return ToPath(dir) / key.toStdString();
}

void MainWindow::Impl::UpdateTitle() {
  const QString name = project.io.file.empty() ? QString::fromStdString(project.io.name)
                                               : QFileInfo(ToQString(project.io.file)).fileName();
  self->setWindowTitle(QStringLiteral("%1[*] - ViewSeq Studio").arg(name));
  self->setWindowModified(self->IsDirty());
}

void MainWindow::Impl::RebuildScene(bool fit) {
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

void MainWindow::Impl::SyncProjectFromState() {
  project.routes = routes->routes();
  project.io.settings["route_spacing_m"] = editor->default_spacing();
  project.io.settings["snap_to_grid"] = editor->snap_to_grid();
  project.io.settings["grid_spacing_m"] = view->grid_spacing();
  project.io.settings["point_size_px"] = view->point_size();
}

void MainWindow::Impl::ApplyProjectSettings() {
  const nlohmann::json& s = project.io.settings;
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

void MainWindow::Impl::ShowError(const QString& title, const QString& message) {
  LogError((title + ": " + message).toStdString());
  last_error = title + ": " + message;
  if (options.restore_state) QMessageBox::critical(self, title, message);
}

void MainWindow::Impl::LoadProjectData() {
  dataset.reset();
  map.reset();
  world.reset();
  if (!project.io.world.empty()) world = ResolveWorld(project.io.world);
  if (!project.io.dataset_dir.empty() && fs::exists(project.io.dataset_dir)) {
    dataset = ReadDataset(project.io.dataset_dir);
  }
  if (!project.io.map_dir.empty() && fs::exists(project.io.map_dir / "map.json"))
    map = LoadMap(project.io.map_dir);
  editor->Select(-1, -1);
  routes->Reset(project.routes);
  settings_dirty = false;
  campus_demo = false;
  ApplyProjectSettings();
  RebuildScene(true);
  UpdateTitle();
  emit self->ProjectChanged();
}

void MainWindow::Impl::AddRecent(const QString& file) {
  QSettings settings;
  QStringList recent = settings.value("recentFiles").toStringList();
  recent.removeAll(file);
  recent.prepend(file);
  while (recent.size() > kMaxRecentFiles) recent.removeLast();
  settings.setValue("recentFiles", recent);
  UpdateRecentMenu();
}

void MainWindow::Impl::UpdateRecentMenu() {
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

bool MainWindow::Impl::MaybeSave() {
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

bool MainWindow::Impl::Save() {
  if (project.io.file.empty()) return SaveAs();
  return self->SaveProjectAs(ToQString(project.io.file));
}

bool MainWindow::Impl::SaveAs() {
  const QString file = QFileDialog::getSaveFileName(self, tr("Save project"), QString(),
                                                    tr("ViewSeq projects (*.vsproj)"));
  if (file.isEmpty()) return false;
  return self->SaveProjectAs(file.endsWith(".vsproj") ? file : file + ".vsproj");
}

void MainWindow::Impl::NewProject() {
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

void MainWindow::Impl::WriteRecovery() {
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

void MainWindow::Impl::OfferRecovery() {
  if (!QFileInfo::exists(RecoveryFile())) return;
  const auto answer = QMessageBox::question(
      self, tr("Recover project"),
      tr("ViewSeq Studio did not exit normally. Restore the autosaved project?"));
  if (answer == QMessageBox::Yes) {
    try {
      const fs::path file = project.io.file;
      project = ReadStudioProject(ToPath(RecoveryFile()));
      project.io.file = file;
      LoadProjectData();
      settings_dirty = true;
      UpdateTitle();
    } catch (const std::exception& e) {
      ShowError(tr("Recovery failed"), QString::fromStdString(e.what()));
    }
  }
  QFile::remove(RecoveryFile());
}

void MainWindow::Impl::StartCampus() {
  world = BuildCampusScene(1);
  project = StudioProject();
  project.io.name = tr("campus demo").toStdString();
  project.io.world = "campus";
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
  project.io.dataset_dir = cache / "dataset";
  project.io.map_dir = cache / "map";
  routes->Reset(project.routes);
  try {
    if (IsDatasetFolder(project.io.dataset_dir)) dataset = ReadDataset(project.io.dataset_dir);
    if (fs::exists(project.io.map_dir / "map.json")) map = LoadMap(project.io.map_dir);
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

void MainWindow::Impl::WarnAboutBuildings(int route_id) {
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

  Parts parts;
  AddDocks(parts);
  AddStatusBar();
  CreateActions(parts);
  ConnectActions(parts);
  AddMenus(parts);
  AddToolBar(parts);
  ConnectDocument();
  ConnectJobs();
  connect(&d.autosave, &QTimer::timeout, this, [this] { impl_->WriteRecovery(); });
  d.autosave.start(120 * 1000);

  AddInspectionDocks(parts.jobs_menu, parts.jobs_separator);
  AddImageBrowser(d.view_menu, parts.layout_separator);
  // The workflow above the list, so that it stays in sight when the dock is short.
  d.route_page_layout->insertWidget(0, AddRouteWorkflow(parts.jobs_menu, parts.tools));
  d.route_page_layout->insertWidget(1, AddMapTools(d.view_menu, parts.route_menu, parts.tools,
                                                   parts.tool_group, d.options.show_coverage));
  parts.route_dock->widget()->setMinimumWidth(parts.route_page->minimumSizeHint().width());
  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->addAction(parts.getting_started);
  help_menu->addAction(parts.shortcuts);
  help_menu->addSeparator();
  help_menu->addAction(parts.about);
  const bool first_start = RestoreLayout();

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

void MainWindow::ConnectDocument() {
  Impl& d = *impl_;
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
      d.AddRecent(ToQString(d.project.io.file));
    } else if (p.extension() == ".vsroute") {
      // A route package opens read-only: its route and locations on the map, nothing to save
      // back into it. Reading validates the whole package (checksums, models, views).
      const RoutePackageContents package = ReadRoutePackage(p);
      d.project = StudioProject();
      d.project.io.name = package.manifest.route_name + " (" + p.filename().string() + ")";
      StudioRoute route;
      route.id = 1;
      route.name = QString::fromStdString(package.manifest.route_name);
      route.vertices = package.manifest.route_polyline;
      route.editable = false;
      // The map shows the package's own locations: at the spacing the manifest records when
      // it places them (packages before 1.2 record none), else at one recovered from them; the
      // route shows none when no spacing reproduces them.
      std::vector<Eigen::Vector2d> positions;
      for (const PackageLocation& l : package.manifest.locations) {
        positions.push_back(l.world_from_cam.translation.head<2>());
      }
      const std::optional<double> spacing =
          SpacingThatPlaces(route.vertices, positions, package.manifest.placement_spacing_m);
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
      d.project.io.name = data.name.empty() ? p.filename().string() : data.name;
      d.project.io.dataset_dir = fs::absolute(p);
      if (data.synthetic && !data.world.empty()) d.project.io.world = data.world;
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
    project.io.name = data.name.empty() ? ToPath(dataset).filename().string() : data.name;
    project.io.dataset_dir = fs::absolute(ToPath(dataset));
    project.io.map_dir = fs::absolute(ToPath(map));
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
    d.project.io.file = fs::absolute(ToPath(file));
    if (d.project.io.name == "untitled" || d.project.io.name.empty()) {
      d.project.io.name = QFileInfo(file).completeBaseName().toStdString();
    }
    d.routes->undo_stack()->setClean();
    d.settings_dirty = false;
    QFile::remove(d.RecoveryFile());
    d.AddRecent(ToQString(d.project.io.file));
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
  impl_->project.io.views_dirs[route_name.toStdString()] = ToPath(views_dir);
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

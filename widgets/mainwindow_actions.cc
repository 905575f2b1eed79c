// The main window's actions, what they do, the menus and the toolbar, and the Help texts.
#include "widgets/main_window_impl.h"

namespace viewseq::widgets {

void MainWindow::CreateActions(Parts& parts) {
  Impl& d = *impl_;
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
  parts.new_project =
      make(icon("new"), tr("&New project"), QKeySequence::New, tr("Start an empty project"));
  parts.open = make(icon("open"), tr("&Open..."), QKeySequence::Open,
                    tr("Open a project, a dataset folder or a Strecha scene"));
  d.save = make(icon("save"), tr("&Save"), QKeySequence::Save, tr("Save the project"));
  parts.save_as = make(QIcon(), tr("Save &as..."), QKeySequence::SaveAs,
                       tr("Save the project under a new name"));
  parts.import_routes = make(QIcon(), tr("&Import routes..."), QKeySequence(),
                             tr("Add routes from a JSON or CSV file"));
  parts.export_json = make(QIcon(), tr("Export routes as &JSON..."), QKeySequence(),
                           tr("Write the routes in the engine's JSON format"));
  parts.export_csv = make(QIcon(), tr("Export routes as &CSV..."), QKeySequence(),
                          tr("Write the route vertices as CSV"));
  parts.quit = make(QIcon(), tr("&Quit"), QKeySequence::Quit, tr("Quit ViewSeq Studio"));
  parts.undo = d.routes->undo_stack()->createUndoAction(this, tr("&Undo"));
  parts.undo->setIcon(icon("undo"));
  parts.undo->setShortcut(QKeySequence::Undo);
  parts.redo = d.routes->undo_stack()->createRedoAction(this, tr("&Redo"));
  parts.redo->setIcon(icon("redo"));
  parts.redo->setShortcuts({QKeySequence(QKeySequence::Redo), QKeySequence(tr("Ctrl+Y"))});
  d.select_tool = make(icon("select"), tr("&Select"), QKeySequence(tr("S")),
                       tr("Select a route, vertex or location; drag to move, Delete removes"));
  d.select_tool->setObjectName("SelectToolAction");
  d.select_tool->setCheckable(true);
  d.select_tool->setChecked(true);
  parts.draw = d.draw_tool = make(icon("draw_route"), tr("&Draw route"), QKeySequence(tr("Ctrl+R")),
                                  tr("Draw a new route: click to add vertices"));
  parts.draw->setObjectName("DrawRouteAction");
  parts.draw->setCheckable(true);
  parts.tool_group = new QActionGroup(this);
  parts.tool_group->addAction(d.select_tool);
  parts.tool_group->addAction(parts.draw);
  d.finish_route = make(QIcon(), tr("&Finish route"), QKeySequence(),
                        tr("Finish the route being drawn (Enter)"));
  d.cancel_route = make(QIcon(), tr("Ca&ncel drawing"), QKeySequence(),
                        tr("Discard the route being drawn (Esc)"));
  parts.snap = make(icon("snap_grid"), tr("&Snap to grid"), QKeySequence(tr("Ctrl+G")),
                    tr("Round vertices to the grid"));
  parts.snap->setCheckable(true);
  parts.fit = make(icon("fit_all"), tr("&Fit all"), QKeySequence(tr("F")), tr("Show everything"));
  d.top_view = make(icon("top_view"), tr("&Top view"), QKeySequence(tr("T")),
                    tr("Orthographic view from above"));
  parts.orbit = make(icon("orbit_view"), tr("&3D view"), QKeySequence(tr("3")),
                     tr("Perspective view; right drag rotates"));
  parts.zoom_in = make(QIcon(), tr("Zoom &in"), QKeySequence::ZoomIn, tr("Zoom in"));
  parts.zoom_out = make(QIcon(), tr("Zoom &out"), QKeySequence::ZoomOut, tr("Zoom out"));
  d.simulate = make(icon("simulate"), tr("&Simulate acquisition"), QKeySequence(),
                    tr("Render the acquisition route of the world into a dataset"));
  d.build_map = make(icon("build_map"), tr("Build &map"), QKeySequence(tr("Ctrl+M")),
                     tr("Build the map from the dataset"));
  parts.cancel_job = make(icon("cancel"), tr("&Cancel job"), QKeySequence(tr("Ctrl+.")),
                          tr("Cancel the running job"));
  parts.cancel_job->setObjectName("CancelJobAction");
  parts.reset_layout = make(QIcon(), tr("&Reset layout"), QKeySequence(),
                            tr("Put the docks back where they were at the first start"));
  parts.shortcuts = make(QIcon(), tr("&Keyboard shortcuts"), QKeySequence(tr("F1")),
                         tr("The keys of the map and the tools"));
  parts.getting_started =
      make(QIcon(), tr("&Getting started"), QKeySequence(), tr("What to do first"));
  parts.about =
      make(QIcon(), tr("&About ViewSeq Studio"), QKeySequence(), tr("Versions and licence"));
}

void MainWindow::ConnectActions(const Parts& parts) {
  Impl& d = *impl_;
  connect(parts.new_project, &QAction::triggered, this, [this] { impl_->NewProject(); });
  connect(parts.open, &QAction::triggered, this, [this] {
    if (!impl_->MaybeSave()) return;
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open project or dataset"), QString(),
                                     tr("Projects, route packages and datasets (*.vsproj *.vsroute "
                                        "dataset.json);;All files (*)"));
    if (path.isEmpty()) return;
    OpenPath(QFileInfo(path).fileName() == "dataset.json" ? QFileInfo(path).absolutePath() : path);
  });
  connect(d.save, &QAction::triggered, this, [this] { impl_->Save(); });
  connect(parts.save_as, &QAction::triggered, this, [this] { impl_->SaveAs(); });
  connect(parts.import_routes, &QAction::triggered, this, [this] {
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
  connect(parts.export_json, &QAction::triggered, this, [export_routes] { export_routes(false); });
  connect(parts.export_csv, &QAction::triggered, this, [export_routes] { export_routes(true); });
  connect(parts.quit, &QAction::triggered, this, &QWidget::close);
  connect(parts.draw, &QAction::triggered, this, [this] {
    if (!impl_->editor->IsActive()) impl_->editor->Start();
  });
  connect(d.select_tool, &QAction::triggered, this, [this] { impl_->editor->Finish(); });
  connect(parts.reset_layout, &QAction::triggered, this, [this] { impl_->ResetLayout(); });
  connect(parts.shortcuts, &QAction::triggered, this, [this] { impl_->ShowShortcuts(); });
  connect(parts.getting_started, &QAction::triggered, this,
          [this] { impl_->ShowGettingStarted(); });
  connect(d.finish_route, &QAction::triggered, d.editor, &RouteEditor::Finish);
  connect(d.cancel_route, &QAction::triggered, d.editor, &RouteEditor::Cancel);
  connect(parts.snap, &QAction::toggled, this, [this](bool on) {
    impl_->editor->SetSnapToGrid(on);
    impl_->settings_dirty = true;
    impl_->UpdateTitle();
  });
  connect(parts.fit, &QAction::triggered, d.view, &MapView::FitAll);
  connect(d.top_view, &QAction::triggered, this, [this] { impl_->view->SetTopView(true); });
  connect(parts.orbit, &QAction::triggered, this, [this] { impl_->view->SetTopView(false); });
  connect(parts.zoom_in, &QAction::triggered, this, [this] { impl_->view->Zoom(1.25); });
  connect(parts.zoom_out, &QAction::triggered, this, [this] { impl_->view->Zoom(0.8); });
  connect(d.simulate, &QAction::triggered, this, [this] { impl_->StartSimulate(false); });
  connect(d.build_map, &QAction::triggered, this, [this] { impl_->StartBuildMap(); });
  connect(parts.cancel_job, &QAction::triggered, d.jobs, &JobRunner::Cancel);
  connect(parts.about, &QAction::triggered, this, [this] { AboutDialog(this).exec(); });
}

void MainWindow::AddMenus(Parts& parts) {
  Impl& d = *impl_;
  QMenu* file_menu = menuBar()->addMenu(tr("&File"));
  file_menu->addAction(parts.new_project);
  file_menu->addAction(parts.open);
  d.recent_menu = file_menu->addMenu(tr("Open &recent"));
  file_menu->addAction(d.save);
  file_menu->addAction(parts.save_as);
  file_menu->addSeparator();
  AddDataImport(file_menu);
  file_menu->addAction(parts.import_routes);
  file_menu->addAction(parts.export_json);
  file_menu->addAction(parts.export_csv);
  AddPackageExport(file_menu);
  file_menu->addSeparator();
  file_menu->addAction(parts.quit);
  QMenu* edit_menu = menuBar()->addMenu(tr("&Edit"));
  edit_menu->addAction(parts.undo);
  edit_menu->addAction(parts.redo);
  parts.route_menu = menuBar()->addMenu(tr("&Route"));
  parts.route_menu->addAction(d.select_tool);
  parts.route_menu->addAction(parts.draw);
  parts.route_menu->addAction(d.finish_route);
  parts.route_menu->addAction(d.cancel_route);
  parts.route_menu->addAction(parts.snap);
  d.view_menu = menuBar()->addMenu(tr("&View"));
  d.view_menu->addAction(parts.fit);
  d.view_menu->addAction(d.top_view);
  d.view_menu->addAction(parts.orbit);
  d.view_menu->addAction(parts.zoom_in);
  d.view_menu->addAction(parts.zoom_out);
  d.view_menu->addSeparator();
  d.view_menu->addAction(parts.layer_dock->toggleViewAction());
  d.view_menu->addAction(parts.route_dock->toggleViewAction());
  d.view_menu->addAction(parts.log_dock->toggleViewAction());
  d.view_menu->addAction(d.package_dock->toggleViewAction());
  parts.layout_separator = d.view_menu->addSeparator();
  d.view_menu->addAction(parts.reset_layout);
  parts.jobs_menu = menuBar()->addMenu(tr("&Jobs"));
  parts.jobs_menu->addAction(d.simulate);
  parts.jobs_menu->addAction(d.build_map);
  parts.jobs_separator = parts.jobs_menu->addSeparator();
  parts.jobs_menu->addAction(parts.cancel_job);
}

void MainWindow::AddToolBar(Parts& parts) {
  Impl& d = *impl_;
  parts.tools = addToolBar(tr("Main"));
  parts.tools->setObjectName("MainToolBar");
  parts.tools->addAction(parts.new_project);
  parts.tools->addAction(parts.open);
  parts.tools->addAction(d.save);
  parts.tools->addSeparator();
  parts.tools->addAction(parts.undo);
  parts.tools->addAction(parts.redo);
  parts.tools->addSeparator();
  parts.tools->addAction(d.select_tool);
  parts.tools->addAction(parts.draw);
  parts.tools->addAction(parts.snap);
  parts.tools->addSeparator();
  parts.tools->addAction(parts.fit);
  parts.tools->addAction(d.top_view);
  parts.tools->addAction(parts.orbit);
  parts.tools->addSeparator();
  parts.tools->addAction(d.simulate);
  parts.tools->addAction(d.build_map);
  parts.tools->addAction(parts.cancel_job);
}

void MainWindow::Impl::ShowShortcuts() {
  QString text =
      tr("<table>"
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

void MainWindow::Impl::ShowGettingStarted() {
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

}  // namespace viewseq::widgets

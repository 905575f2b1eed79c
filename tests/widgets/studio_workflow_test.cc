// The studio's main job end to end, in the window, with synthetic input events: build the
// map, draw a route, select and move a vertex, undo, generate the route's views, save,
// reopen, evaluate the selected route, export it and read the package back. Also: a route
// package opened read-only cannot be changed, and the default layout has no overlapping docks.
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QAbstractSpinBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>
#include <QtTest>

#include "engine/package/route_package.h"
#include "tests/engine/package/package_fixture.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/evaluation_panel.h"
#include "widgets/job_runner.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"
#include "widgets/studio_project.h"
#include "widgets/view_comparison.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

class StudioWorkflowTest : public QObject {
  Q_OBJECT

 private:
  testing::OwnCache cache_;

  static StudioOptions SmallCampus() { return testing::SmallCampus(24, 256); }

  static QPoint At(MapView* view, const Eigen::Vector2d& p) {
    return testing::WidgetPosition(view, p);
  }

  static void Drag(MapView* view, QPoint from, QPoint to) {
    auto send = [&](QEvent::Type type, QPoint pos, Qt::MouseButtons buttons) {
      QMouseEvent e(type, QPointF(pos), view->mapToGlobal(QPointF(pos)), Qt::LeftButton, buttons,
                    Qt::NoModifier);
      QCoreApplication::sendEvent(view, &e);
    };
    send(QEvent::MouseButtonPress, from, Qt::LeftButton);
    for (int i = 1; i <= 6; ++i)
      send(QEvent::MouseMove, from + (to - from) * i / 6, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, to, Qt::NoButton);
  }

  // Clicks the main toolbar's button of an action, as a user would.
  static bool ClickToolButton(MainWindow& w, const QString& action_name) {
    auto* action = w.findChild<QAction*>(action_name);
    auto* bar = w.findChild<QToolBar*>(QStringLiteral("MainToolBar"));
    if (action == nullptr || bar == nullptr) return false;
    QWidget* button = bar->widgetForAction(action);
    if (button == nullptr || !button->isVisible()) return false;
    QTest::mouseClick(button, Qt::LeftButton);
    return true;
  }

  // A Ctrl shortcut of the window, pressed with the map focused (a focused text field would
  // take Ctrl+Z for itself).
  static void Shortcut(MapView* view, Qt::Key key) {
    view->setFocus();
    QTest::keyClick(view, key, Qt::ControlModifier);
  }

  static bool Enabled(MainWindow& w, const char* action_name) {
    auto* action = w.findChild<QAction*>(QString::fromLatin1(action_name));
    return action != nullptr && action->isEnabled();
  }

  static QString Hint(MainWindow& w) {
    auto* hint = w.findChild<QLabel*>(QStringLiteral("WorkflowHint"));
    return hint ? hint->text() : QString();
  }

  // Types a value into a spin box of the Routes dock (found by accessible name) and presses
  // Enter.
  static bool TypeInto(MainWindow& w, const QString& accessible_name, const QString& text) {
    for (auto* box : w.findChildren<QDoubleSpinBox*>()) {
      if (box->accessibleName() != accessible_name) continue;
      if (!box->isEnabled() || !box->isVisible()) return false;
      box->setFocus();
      QTest::keyClick(box, Qt::Key_A, Qt::ControlModifier);  // select all
      QTest::keyClicks(box, text);
      QTest::keyClick(box, Qt::Key_Return);
      return true;
    }
    return false;
  }

 private slots:
  // A cache of its own, empty at the start: other studio tests use and clear theirs while
  // this one runs (ctest -j).
  void initTestCase() { QVERIFY(cache_.Install()); }

  void DrawGenerateSaveReopenEvaluateExport() {
    QTemporaryDir dir;
    const QString file = dir.filePath("walk.vsproj");
    MainWindow w(SmallCampus());
    w.resize(1280, 800);
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));  // for the shortcuts
    MapView* view = w.map_view();

    // Without a map nothing can be generated, and the window says so.
    QVERIFY(!Enabled(w, "GenerateViewsAction"));
    w.StartSimulation(true);
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QVERIFY(fs::exists(w.project().io.map_dir / "map.json"));
    const std::vector<Eigen::Vector3d> road = view->scene().estimated_trajectory;
    QVERIFY(road.size() >= 10);

    // Draw: the Draw tool, three clicks along the mapped road, Enter.
    const Eigen::Vector2d a = road.front().head<2>(), b = road.back().head<2>();
    const Eigen::Vector2d along = (b - a).normalized();
    const Eigen::Vector2d side(-along.y(), along.x());
    // 3 m beside the road: clicks on the route are not taken by the acquisition route's
    // locations.
    const std::vector<Eigen::Vector2d> clicks = {a + 3 * side, 0.5 * (a + b) + 3 * side,
                                                 b + 3 * side};
    const int routes_before = static_cast<int>(w.routes()->routes().size());
    QVERIFY(ClickToolButton(w, QStringLiteral("DrawRouteAction")));
    QVERIFY(w.route_editor()->IsActive());
    for (const Eigen::Vector2d& p : clicks)
      QTest::mouseClick(view, Qt::LeftButton, {}, At(view, p));
    QTest::keyClick(view, Qt::Key_Return);
    QVERIFY(!w.route_editor()->IsActive());
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), routes_before + 1);
    const int id = w.routes()->routes().back().id;
    QCOMPARE(w.route_editor()->selected_route(), id);  // the drawn route is selected
    QCOMPARE(view->selected_route(), id);              // and highlighted on the map
    QCOMPARE(static_cast<int>(w.routes()->Find(id)->vertices.size()), 3);

    // The road of 24 frames is short: spacing 2 m, typed into the property panel.
    QVERIFY(TypeInto(w, QStringLiteral("Location spacing"), QStringLiteral("2")));
    QCOMPARE(w.routes()->Find(id)->spacing_m, 2.0);
    const int locations =
        static_cast<int>(PlaceRouteLocations(w.routes()->Find(id)->vertices, 2.0).size());
    QVERIFY2(locations >= 3, qPrintable(QString::number(locations)));

    // Select tool: drag the middle vertex 2 m sideways (one undo step), then undo it.
    const std::vector<Eigen::Vector2d> drawn = w.routes()->Find(id)->vertices;
    Drag(view, At(view, drawn[1]), At(view, drawn[1] + 2 * side));
    QVERIFY((w.routes()->Find(id)->vertices[1] - (drawn[1] + 2 * side)).norm() < 0.3);
    QCOMPARE(w.route_editor()->selected_vertex(), 1);
    Shortcut(view, Qt::Key_Z);
    QCOMPARE(w.routes()->Find(id)->vertices, drawn);
    // The vertex, numerically: x typed into the panel moves it; Ctrl+Z takes it back.
    const QString x = QString::number(drawn[1].x() + 0.5, 'f', 2);
    QVERIFY(TypeInto(w, QStringLiteral("Vertex x"), x));
    QVERIFY(std::abs(w.routes()->Find(id)->vertices[1].x() - (drawn[1].x() + 0.5)) < 0.006);
    Shortcut(view, Qt::Key_Z);
    QCOMPARE(w.routes()->Find(id)->vertices, drawn);

    // Generating needs a saved project (the views go beside it); the window says so.
    QVERIFY(!Enabled(w, "GenerateViewsAction"));
    QVERIFY2(Hint(w).contains("Save the project"), qPrintable(Hint(w)));
    QVERIFY(!Enabled(w, "EvaluateAction"));
    QVERIFY(!Enabled(w, "ExportPackageAction"));
    QVERIFY(w.SaveProjectAs(file));
    // The quick preset's view size and learning settings (settings.demo, as `viewseq demo
    // --quick` records them), written into the project as a user would edit it.
    {
      StudioProject p = ReadStudioProject(file.toStdString());
      p.io.settings["demo"] = {{"quick", true}};
      WriteStudioProject(p, file.toStdString());
    }
    QVERIFY(w.OpenPath(file));
    const int route_id = [&] {
      for (const StudioRoute& r : w.routes()->routes()) {
        if (r.vertices == drawn) return r.id;
      }
      return -1;
    }();
    QVERIFY(route_id >= 0);
    // Nothing is selected after opening (two routes could be meant): the window says so.
    QCOMPARE(w.WorkflowRoute(), -1);
    QVERIFY(!Enabled(w, "GenerateViewsAction"));
    QVERIFY2(Hint(w).contains("Select a route"), qPrintable(Hint(w)));
    // A click on the route's line selects it.
    const Eigen::Vector2d on_line = 0.5 * (drawn[0] + drawn[1]);
    QTest::mouseClick(view, Qt::LeftButton, {}, At(view, on_line));
    QCOMPARE(w.route_editor()->selected_route(), route_id);
    QCOMPARE(w.WorkflowRoute(), route_id);
    QVERIFY(Enabled(w, "GenerateViewsAction"));
    QVERIFY(!Enabled(w, "EvaluateAction"));
    QVERIFY2(w.WhyNot("evaluate").contains("Generate views first"),
             qPrintable(w.WhyNot("evaluate")));

    // Generate views: a background job with progress and Cancel. Cancelled, nothing is left.
    QSignalSpy cancelled(w.jobs(), &JobRunner::Cancelled);
    QObject::connect(w.jobs(), &JobRunner::ProgressChanged, &w, [&w] { w.jobs()->Cancel(); });
    QVERIFY(ClickToolButton(w, QStringLiteral("GenerateViewsAction")));
    QVERIFY(w.jobs()->IsRunning());
    QVERIFY(w.statusBar()->findChild<QProgressBar*>()->isVisible());
    w.WaitForJobs();
    QObject::disconnect(w.jobs(), &JobRunner::ProgressChanged, &w, nullptr);
    QCOMPARE(cancelled.count(), 1);
    QVERIFY(w.project().io.views_dirs.empty());
    const std::string route_name = w.routes()->Find(route_id)->name.toStdString();
    const fs::path route_dir = fs::path(dir.path().toStdString()) / "walk-routes" /
                               QString::fromStdString(route_name).replace(' ', '-').toStdString();
    QVERIFY(!fs::exists(route_dir));
    if (fs::exists(route_dir.parent_path())) QVERIFY(fs::is_empty(route_dir.parent_path()));
    QVERIFY(!w.IsDirty());

    QSignalSpy ok(w.jobs(), &JobRunner::Succeeded);
    QVERIFY(ClickToolButton(w, QStringLiteral("GenerateViewsAction")));
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QCOMPARE(ok.count(), 1);
    QVERIFY(w.project().io.views_dirs.count(route_name));
    const fs::path views = w.project().io.views_dirs.at(route_name);
    // Beside the project, all three methods for every location, and the test inputs.
    QCOMPARE(views.parent_path(), route_dir);
    const std::vector<Location> placed = [&] {
      Route r;
      r.vertices = drawn;
      PlacementOptions o;
      o.spacing_m = 2.0;
      return PlaceLocations(r, o);
    }();
    QCOMPARE(static_cast<int>(placed.size()), locations);
    for (const char* method : {"actual", "proposed", "scaling"}) {
      for (const Location& l : placed) {
        QVERIFY2(fs::exists(views / method / l.id / "00.png"), (views / method / l.id).c_str());
      }
    }
    QVERIFY(fs::exists(views / "actual" / placed[0].id / "00_labels.png"));
    QVERIFY(fs::exists(views.parent_path() / "test" / placed.back().id / "00.png"));
    QVERIFY(w.IsDirty());  // recorded in the project, not yet saved
    QVERIFY(w.isWindowModified());
    QVERIFY(Enabled(w, "EvaluateAction"));
    QVERIFY(Enabled(w, "ExportPackageAction"));

    // Editing the route makes the views stale until the edit is undone.
    w.route_editor()->Select(route_id, 0);
    QVERIFY(TypeInto(w, QStringLiteral("Vertex x"), QString::number(drawn[0].x() + 1, 'f', 2)));
    QVERIFY(!Enabled(w, "EvaluateAction"));
    QVERIFY2(Hint(w).contains("changed since"), qPrintable(Hint(w)));
    Shortcut(view, Qt::Key_Z);
    QVERIFY(Enabled(w, "EvaluateAction"));

    // Save, reopen: the views are still the route's.
    Shortcut(view, Qt::Key_S);
    QVERIFY(!w.IsDirty());
    QVERIFY(w.OpenPath(file));
    QCOMPARE(w.project().io.views_dirs.at(route_name), views);
    QVERIFY(Enabled(w, "EvaluateAction"));

    // Evaluate the selected route: select it by clicking its line on the map.
    QTest::mouseClick(view, Qt::LeftButton, {}, At(view, on_line));
    QCOMPARE(w.route_editor()->selected_route(), route_id);
    auto* panel = w.findChild<EvaluationPanel*>();
    QVERIFY(panel);
    QSignalSpy finished(panel, &EvaluationPanel::Finished);
    QVERIFY(ClickToolButton(w, QStringLiteral("EvaluateAction")));
    QVERIFY(panel->IsRunning());
    QVERIFY(finished.wait(600 * 1000));
    QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(finished.at(0).at(1).toString()));
    // Table I of this route: one row per method, the route's own locations.
    QCOMPARE(panel->TableRowCount(), 3);
    QCOMPARE(static_cast<int>(panel->figures().location_names.size()), locations);
    QCOMPARE(panel->figures().location_names.front(), placed.front().id);
    QVERIFY(fs::exists(views.parent_path() / "models" / "objects.svm"));
    QVERIFY(fs::exists(views.parent_path() / "models" / "proposed" / "locations.json"));

    // Export the selected route: the default file is named after it, beside the project.
    const QString package_file = w.DefaultPackageFile();
    QCOMPARE(QFileInfo(package_file).absolutePath(), QFileInfo(file).absolutePath());
    QVERIFY2(QFileInfo(package_file)
                 .fileName()
                 .startsWith(QString::fromStdString(route_name).replace(' ', '-')),
             qPrintable(package_file));
    QVERIFY(ClickToolButton(w, QStringLiteral("ExportPackageAction")));
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QVERIFY(!w.IsDirty());
    QVERIFY(!w.isWindowModified());  // the export's automatic save shows in the title
    const RoutePackageContents package = ReadRoutePackage(package_file.toStdString());
    QCOMPARE(package.manifest.route_name, route_name);
    QCOMPARE(package.manifest.view_method, std::string("proposed"));
    QCOMPARE(static_cast<int>(package.manifest.locations.size()), locations);
    for (int l = 0; l < locations; ++l) {
      QCOMPARE(package.manifest.locations[l].name, placed[l].id);
    }
  }

  // Problem 5: a package opens read-only; Delete and the Routes dock change nothing.
  void PackageOpenedReadOnlyCannotBeChanged() {
    QTemporaryDir dir;
    const QString file = dir.filePath("test.vsroute");
    WriteRoutePackage(test::MakeTestPackageContents(), file.toStdString());
    MainWindow w(SmallCampus());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.OpenPath(file), qPrintable(w.last_error()));
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 1);
    const StudioRoute route = w.routes()->routes().front();
    MapView* view = w.map_view();
    QTest::mouseClick(view, Qt::LeftButton, {}, At(view, route.vertices.front()));
    QCOMPARE(w.route_editor()->selected_route(), route.id);
    QTest::keyClick(view, Qt::Key_Delete);
    Drag(view, At(view, route.vertices.front()), At(view, route.vertices.front()) + QPoint(40, 0));
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 1);
    QCOMPARE(w.routes()->routes().front(), route);
    // The Routes dock's Delete button neither.
    for (auto* button : w.findChildren<QPushButton*>()) {
      if (button->accessibleName() == QStringLiteral("Delete route")) {
        QTest::mouseClick(button, Qt::LeftButton);
      }
    }
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 1);
    QVERIFY(!w.IsDirty());
    QVERIFY(!w.isWindowModified());
    QVERIFY(!TypeInto(w, QStringLiteral("Vertex x"), QStringLiteral("3")));
  }

  // Problem 4: at 1024x700 and 1600x1000 no dock overlaps another or the status bar, the
  // window stays within the screen, and the comparison's views are at least 320 px wide.
  void DefaultLayoutHasNoOverlap_data() {
    QTest::addColumn<QSize>("size");
    QTest::newRow("1024x700") << QSize(1024, 700);
    QTest::newRow("1600x1000") << QSize(1600, 1000);
  }
  void DefaultLayoutHasNoOverlap() {
    QFETCH(QSize, size);
    const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
    if (screen.width() < size.width() || screen.height() < size.height()) {
      QSKIP("the screen is smaller than the layout to test (run Xvfb with 1920x1200)");
    }
    MainWindow w(SmallCampus());
    w.resize(size);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The docks a user opens to judge views: layers, routes, the comparison and the evaluation.
    for (const char* name : {"LayersDock", "RoutesDock", "ViewComparisonDock", "EvaluationDock"}) {
      auto* dock = w.findChild<QDockWidget*>(QString::fromLatin1(name));
      QVERIFY(dock);
      dock->show();
    }
    w.findChild<QDockWidget*>(QStringLiteral("ViewComparisonDock"))->raise();
    QTest::qWait(50);
    QCoreApplication::processEvents();
    // For a person to look at: the window as shown (the GL map composed in).
    testing::GrabWindow(w).save(QStringLiteral(VIEWSEQ_TEST_OUTPUT_DIR "/layout_%1x%2.png")
                                    .arg(size.width())
                                    .arg(size.height()));
    QVERIFY2(w.size().width() <= size.width() && w.size().height() <= size.height(),
             qPrintable(QStringLiteral("window grew to %1x%2").arg(w.width()).arg(w.height())));
    QVERIFY(w.frameGeometry().width() <= screen.width());
    QVERIFY(w.frameGeometry().height() <= screen.height());
    std::vector<std::pair<QString, QRect>> shown;
    for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
      if (!dock->isVisible() || dock->isFloating() || dock->visibleRegion().isEmpty()) continue;
      shown.push_back({dock->objectName(), QRect(dock->mapTo(&w, QPoint(0, 0)), dock->size())});
    }
    QVERIFY(shown.size() >= 2);  // the side docks are tabbed, as are the bottom ones
    const QRect status(w.statusBar()->mapTo(&w, QPoint(0, 0)), w.statusBar()->size());
    QVERIFY(w.statusBar()->isVisible());
    for (std::size_t i = 0; i < shown.size(); ++i) {
      QVERIFY2(w.rect().contains(shown[i].second), qPrintable(shown[i].first));
      QVERIFY2(!shown[i].second.intersects(status), qPrintable(shown[i].first));
      for (std::size_t j = i + 1; j < shown.size(); ++j) {
        QVERIFY2(!shown[i].second.intersects(shown[j].second),
                 qPrintable(shown[i].first + " overlaps " + shown[j].first));
      }
    }
    // The map keeps room, and the comparison's views are wide enough to judge.
    QVERIFY(w.map_view()->width() >= 200 && w.map_view()->height() >= 150);
    auto* comparison = w.findChild<ViewComparison*>();
    QVERIFY(comparison);
    for (int c = 0; c < 3; ++c) {
      QWidget* canvas = comparison->Canvas(static_cast<ViewComparison::Column>(c));
      QVERIFY2(canvas->width() >= 320, qPrintable(QString::number(canvas->width())));
      QVERIFY2(canvas->height() >= 160, qPrintable(QString::number(canvas->height())));
    }
    // No dock is squashed below what its controls need ("Colour by", "Point size" of the
    // Layers dock, the workflow buttons of the Routes dock).
    for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
      if (!dock->isVisible() || dock->visibleRegion().isEmpty()) continue;
      QVERIFY2(dock->widget()->height() >= dock->widget()->minimumSizeHint().height(),
               qPrintable(dock->objectName()));
    }
    // The Layers dock, brought to the front, has its controls too.
    auto* layers = w.findChild<QDockWidget*>(QStringLiteral("LayersDock"));
    layers->raise();
    QCoreApplication::processEvents();
    QVERIFY(!layers->visibleRegion().isEmpty());
    QVERIFY(layers->widget()->height() >= layers->widget()->minimumSizeHint().height());
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::StudioWorkflowTest)

#include "studio_workflow_test.moc"

// The studio window: a cancelled or failed job leaves the project unchanged; a finished one
// applies its result; save / open through the window round-trips; Strecha scenes open.
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "engine/core/error.h"
#include "engine/package/route_package.h"
#include "tests/engine/package/package_fixture.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/evaluation_panel.h"
#include "widgets/job_runner.h"
#include "widgets/map_view.h"
#include "widgets/package_views_panel.h"
#include "widgets/route_document.h"
#include "widgets/studio_project.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

class MainWindowTest : public QObject {
  Q_OBJECT

 private:
  static StudioOptions SmallCampus() { return testing::SmallCampus(3, 64); }

 private slots:
  void initTestCase() {
    // Each run starts from an empty cache (the ctest environment points it into the build).
    QDir(QStandardPaths::writableLocation(QStandardPaths::CacheLocation)).removeRecursively();
  }

  void CampusDemoShowsWorldAndRoutes() {
    MainWindow w(SmallCampus());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const MapScene& scene = w.map_view()->scene();
    QVERIFY(scene.boxes.size() >= 8);  // buildings at least
    QVERIFY(scene.trees.size() >= 40);
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 2);
    QVERIFY(!w.IsDirty());
  }

  void CancelledJobLeavesProjectUnchanged() {
    MainWindow w(SmallCampus());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const StudioProject before = w.project();
    const fs::path dataset = before.io.dataset_dir;
    QVERIFY(!dataset.empty());
    QVERIFY(!fs::exists(dataset));
    QSignalSpy cancelled(w.jobs(), &JobRunner::Cancelled);
    w.StartSimulation(true);
    QVERIFY(w.jobs()->IsRunning());
    w.jobs()->Cancel();
    w.WaitForJobs();
    QCOMPARE(cancelled.count(), 1);
    QVERIFY(w.project() == before);
    QVERIFY(!fs::exists(dataset));  // nothing half-written in place
    QVERIFY(w.map_view()->scene().points.empty());
    QVERIFY(!w.IsDirty());
  }

  void FinishedJobsApplyTheirResult() {
    MainWindow w(SmallCampus());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy ok(w.jobs(), &JobRunner::Succeeded);
    w.StartSimulation(false);
    w.WaitForJobs();
    QCOMPARE(ok.count(), 1);
    QVERIFY(fs::exists(w.project().io.dataset_dir / "dataset.json"));
    QCOMPARE(static_cast<int>(w.map_view()->scene().truth_trajectory.size()), 3);
    QVERIFY(w.last_error().isEmpty());
  }

  // Building a map shows the map growing; a cancelled build leaves the view as it was.
  void MapGrowsWhileItIsBuiltAndACancelledBuildLeavesNoTrace() {
    StudioOptions options = SmallCampus();
    options.campus_frames = 24;
    options.campus_width = 256;
    MainWindow w(options);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.StartSimulation(false);
    w.WaitForJobs();
    QVERIFY(w.map_view()->scene().estimated_trajectory.empty());

    // Cancelled at its first view of the growing map: the partial map disappears again.
    QSignalSpy live(&w, &MainWindow::LiveMapShown);
    QObject::connect(&w, &MainWindow::LiveMapShown, &w, [&w] { w.jobs()->Cancel(); });
    w.StartMapBuilding();
    w.WaitForJobs();
    QVERIFY(live.count() >= 1);
    QVERIFY(w.map_view()->scene().estimated_trajectory.empty());
    QVERIFY(w.map_view()->scene().points.empty());
    QObject::disconnect(&w, &MainWindow::LiveMapShown, &w, nullptr);

    // Run to the end: views with more and more frames, then the whole map.
    live.clear();
    QSignalSpy ok(w.jobs(), &JobRunner::Succeeded);
    w.StartMapBuilding();
    w.WaitForJobs();
    QCOMPARE(ok.count(), 1);
    QVERIFY2(live.count() >= 10, qPrintable(QString::number(live.count())));
    for (int i = 1; i < live.count(); ++i) {
      QVERIFY(live.at(i).at(0).toInt() > live.at(i - 1).at(0).toInt());
      QVERIFY(live.at(i).at(1).toInt() >= live.at(i - 1).at(1).toInt());
    }
    QVERIFY(live.last().at(0).toInt() <= 24);
    QCOMPARE(static_cast<int>(w.map_view()->scene().estimated_trajectory.size()), 24);
    QVERIFY(w.map_view()->scene().points.size() >=
            static_cast<std::size_t>(live.last().at(1).toInt()));
  }

  void FailedJobLeavesProjectUnchanged() {
    JobRunner runner;
    QSignalSpy failed(&runner, &JobRunner::Failed);
    bool applied = false;
    runner.Start("failing", [&applied](const Progress& progress) -> std::function<void()> {
      progress.Update(0.5, "half way");
      throw InputError("broken.json", 3, "frames", "must be positive");
      return [&applied] { applied = true; };
    });
    runner.WaitForIdle();
    QCOMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(1).toString().contains("broken.json"));
    QVERIFY(!applied);
  }

  void SaveAndReopenThroughTheWindow() {
    QTemporaryDir tmp;
    const QString file = tmp.path() + "/demo.vsproj";
    StudioProject saved;
    {
      MainWindow w(SmallCampus());
      w.routes()->AddRoute("drawn", {{0, 0}, {25, 0}, {25, 15}}, 5);
      QVERIFY(w.IsDirty());
      QVERIFY(w.windowTitle().contains("[*]"));
      QVERIFY(w.SaveProjectAs(file));
      QVERIFY(!w.IsDirty());
      saved = w.project();
    }
    MainWindow w2(SmallCampus());
    QVERIFY(w2.OpenPath(file, true));
    QVERIFY(w2.project() == saved);
    QCOMPARE(static_cast<int>(w2.routes()->routes().size()), 3);
    QVERIFY(!w2.IsDirty());
  }

  void OpensStrechaScene() {
    const QString scene = QStringLiteral(VIEWSEQ_SHARED_DATA_DIR "/strecha/castle-P19");
    if (!QFileInfo::exists(scene)) QSKIP("no Strecha data");
    StudioOptions o = SmallCampus();
    o.open_path = scene;
    MainWindow w(o);
    QVERIFY(w.last_error().isEmpty());
    QCOMPARE(static_cast<int>(w.map_view()->scene().cameras.size()), 19);
    QCOMPARE(static_cast<int>(w.map_view()->scene().truth_trajectory.size()), 19);
  }

  void OpenErrorNamesTheFile() {
    MainWindow w(SmallCampus());
    QVERIFY(!w.OpenPath("/no/such/dataset"));
    QVERIFY(w.last_error().contains("/no/such/dataset"));
  }

  void PackageExportNeedsASavedProjectAndViews() {
    QTemporaryDir dir;
    const QString out = dir.filePath("test.vsroute");
    MainWindow w(SmallCampus());
    QVERIFY(!w.StartPackageExport("test", "proposed", out));
    QVERIFY(w.last_error().contains("Save the project first"));
    QVERIFY(w.SaveProjectAs(dir.filePath("campus.vsproj")));
    QVERIFY(!w.StartPackageExport("test", "drawn", out));
    QVERIFY(w.last_error().contains("drawn"));
    // The route has no generated views: the job fails naming the project, writes nothing.
    QVERIFY(w.StartPackageExport("test", "proposed", out));
    w.WaitForJobs();
    QVERIFY2(w.last_error().contains("campus.vsproj"), qPrintable(w.last_error()));
    QVERIFY(w.last_error().contains("no views were generated"));
    QVERIFY(!QFileInfo::exists(out));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files).size(), 1);  // the project only
  }

  // VIEWSEQ_EXPORT_PROJECT=DIR/campus.vsproj (from `viewseq demo --out DIR`) exports its test
  // route through the window and checks the package; skipped otherwise (the engine's
  // ProjectExport test covers the export itself in CI).
  void PackageExportOfADemoProject() {
    const QString project = qEnvironmentVariable("VIEWSEQ_EXPORT_PROJECT");
    if (project.isEmpty()) QSKIP("VIEWSEQ_EXPORT_PROJECT not set");
    QTemporaryDir dir;
    const QString out = dir.filePath("test.vsroute");
    StudioOptions options = SmallCampus();
    options.open_path = project;
    MainWindow w(options);
    QVERIFY(w.StartPackageExport("test", "proposed", out));
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    const RoutePackageContents package = ReadRoutePackage(out.toStdString());
    QCOMPARE(package.manifest.view_method, std::string("proposed"));
    QVERIFY(package.manifest.locations.size() >= 2);

    // Jobs > Evaluate localization runs on the same folders and shows the figures.
    auto* evaluate = w.findChild<QAction*>("EvaluateAction");
    QVERIFY(evaluate);
    auto* panel = w.findChild<EvaluationPanel*>();
    QVERIFY(panel);
    QSignalSpy finished(panel, &EvaluationPanel::Finished);
    evaluate->trigger();
    QVERIFY(finished.wait(120 * 1000));
    QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(finished.at(0).at(1).toString()));

    // The package opens read-only with its route.
    QVERIFY2(w.OpenPath(out), qPrintable(w.last_error()));
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 1);
    QVERIFY(!w.routes()->routes().front().editable);
    QCOMPARE(w.routes()->routes().front().vertices.size(), package.manifest.route_polyline.size());
  }

  void PackageOpensWithItsViews() {
    QTemporaryDir dir;
    const fs::path file = dir.filePath("test.vsroute").toStdString();
    const RoutePackageContents contents = test::MakeTestPackageContents();
    WriteRoutePackage(contents, file);
    MainWindow w(SmallCampus());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(w.package_views()->location_count(), 0);
    QVERIFY2(w.OpenPath(QString::fromStdString(file.string())), qPrintable(w.last_error()));
    PackageViewsPanel* panel = w.package_views();
    QVERIFY(panel->isVisible());
    QCOMPARE(panel->location_count(), 3);
    QCOMPARE(panel->view_count(), 6);
    QCOMPARE(panel->decoded_view_count(), 6);
    // The view shown is the package's own image: its size and its colour.
    QVERIFY(panel->SelectView(2, 1));
    const QImage shown = panel->shown_view().toImage();
    QCOMPARE(shown.size(), QSize(64, 48));
    const cv::Vec3b expected(40 + 70 * 2, 60 + 90 * 1, 200 - 60 * 2);  // BGR
    const QColor pixel = shown.pixelColor(10, 10);
    QCOMPARE(pixel.blue(), int{expected[0]});
    QCOMPARE(pixel.green(), int{expected[1]});
    QCOMPARE(pixel.red(), int{expected[2]});
    // The fixture's three locations are not a placement of its polyline (no spacing puts
    // them there), so the map shows the route without claiming locations.
    QCOMPARE(static_cast<int>(w.map_view()->scene().routes.size()), 1);
    QVERIFY(w.map_view()->scene().routes.front().locations.empty());
    QVERIFY(!panel->SelectView(3, 0));
    QVERIFY(!panel->SelectView(0, 2));
    // Opening something else empties and hides the panel.
    QVERIFY(w.OpenPath(QString::fromStdString(
        (fs::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha" / "fountain-P11").string())));
    QCOMPARE(w.package_views()->location_count(), 0);
    QVERIFY(!w.package_views()->isVisible());
  }

  void DamagedPackageIsRefusedNamingTheFile() {
    QTemporaryDir dir;
    const QString file = dir.filePath("broken.vsroute");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("PK\x03\x04 this is not a route package");
    f.close();
    MainWindow w(SmallCampus());
    const auto routes_before = w.routes()->routes();
    QVERIFY(!w.OpenPath(file));
    QVERIFY2(w.last_error().contains("broken.vsroute"), qPrintable(w.last_error()));
    QCOMPARE(w.routes()->routes(), routes_before);
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::MainWindowTest)

#include "main_window_test.moc"

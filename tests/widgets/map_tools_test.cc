// The map tools of the studio's window with synthetic input events: View > Coverage (a
// background job over the map, the overlay coloured under the routes with its legend, the
// routes that leave the covered area flagged) and the measure tool (two clicks, Esc clears,
// nothing edited).
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QAction>
#include <QLabel>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "engine/mapping/map.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/job_runner.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {

using testing::GrabWindow;
using testing::SmallCampus;
using testing::WidgetPosition;

class MapToolsTest : public QObject {
  Q_OBJECT

 private:
  testing::OwnCache cache_;

  // Pixels whose colour is within `tolerance` of `colour` (each channel).
  static int CountNear(const QImage& image, const QColor& colour, int tolerance) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        if (std::abs(c.red() - colour.red()) <= tolerance &&
            std::abs(c.green() - colour.green()) <= tolerance &&
            std::abs(c.blue() - colour.blue()) <= tolerance) {
          ++n;
        }
      }
    }
    return n;
  }

  // The overlay's colour of a fraction, as drawn.
  static QColor Drawn(double fraction) {
    const Rgb c = MapView::CoverageColor(fraction);
    return QColor::fromRgbF(c.r, c.g, c.b);
  }

  static void Click(MapView* view, QPoint at) {
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
  }

 private slots:
  // A cache of its own, empty at the start: other studio tests use and clear theirs while
  // this one runs (ctest -j).
  void initTestCase() { QVERIFY(cache_.Install()); }

  void CoverageOverlayFlagsTheTestRoute() {
    MainWindow w(SmallCampus(48, 256));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    MapView* view = w.map_view();
    auto* coverage = w.findChild<QAction*>(QStringLiteral("CoverageAction"));
    QVERIFY(coverage);
    QVERIFY(coverage->isCheckable());

    // Without a map there is nothing to predict from, and the window says so.
    coverage->setChecked(true);
    QVERIFY(view->coverage().empty());
    QVERIFY(w.statusBar()->currentMessage().contains("needs a map"));
    coverage->setChecked(false);

    w.StartSimulation(true);
    w.WaitForJobs();
    QVERIFY2(w.last_error().isEmpty(), qPrintable(w.last_error()));
    QVERIFY(w.CurrentMap() != nullptr);
    const QImage before = view->Snapshot();

    // Turning it on predicts in a background job with progress, then draws.
    QSignalSpy started(w.jobs(), &JobRunner::Started);
    QSignalSpy progress(w.jobs(), &JobRunner::ProgressChanged);
    coverage->setChecked(true);
    QCOMPARE(started.count(), 1);
    QCOMPARE(started.at(0).at(0).toString(), QStringLiteral("Predict coverage"));
    w.WaitForJobs();
    QVERIFY(progress.count() >= 2);
    const MapCoverage& c = view->coverage();
    QVERIFY(!c.empty());
    QCOMPARE(static_cast<int>(c.score.size()), c.cols * c.rows);
    // Good on the acquisition road, poor 30 m beside it (past the margin: off the grid).
    const Map* map = w.CurrentMap();
    const Eigen::Vector3d road =
        map->keyframes[map->keyframes.size() / 2].world_from_cam.translation;
    auto score_at = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d cell = (p - c.origin) / c.cell_m;
      const long col = std::lround(cell.x()), row = std::lround(cell.y());
      if (col < 0 || row < 0 || col >= c.cols || row >= c.rows) return std::nan("");
      return static_cast<double>(c.score[row * c.cols + col]);
    };
    double best = 0, worst = 1;
    for (float s : c.score) {
      best = std::max(best, static_cast<double>(s));
      worst = std::min(worst, static_cast<double>(s));
    }
    QVERIFY2(score_at(road.head<2>()) > 0.5 * best, qPrintable(QString::number(best)));
    QVERIFY(worst < 0.05);

    // The campus test route runs mostly away from this short stretch of road: flagged.
    auto* warning = w.findChild<QLabel*>(QStringLiteral("CoverageWarning"));
    QVERIFY(warning);
    QVERIFY(warning->isVisible());
    QVERIFY2(warning->text().contains("test"), qPrintable(warning->text()));
    QVERIFY(!c.flags.empty());

    // On screen: the overlay's poor and good colours where there were none, and the legend.
    QCoreApplication::processEvents();
    const QImage after = view->Snapshot();
    const int tolerance = 30;
    const int red_before = CountNear(before, Drawn(0), tolerance);
    const int red_after = CountNear(after, Drawn(0), tolerance);
    const int green_after = CountNear(after, Drawn(1), tolerance);
    QVERIFY2(red_after > red_before + after.width() * after.height() / 20,
             qPrintable(QStringLiteral("%1 -> %2").arg(red_before).arg(red_after)));
    QVERIFY2(green_after > 200, qPrintable(QString::number(green_after)));
    QWidget* legend = view->coverage_legend();
    QVERIFY(legend->isVisible());
    QVERIFY(view->rect().contains(QRect(legend->mapTo(view, QPoint(0, 0)), legend->size())));
    const QImage shot = GrabWindow(w);
    shot.save(QStringLiteral(VIEWSEQ_TEST_OUTPUT_DIR "/coverage_overlay.png"));
    const QPoint bar_left = legend->mapTo(&w, QPoint(14, 32));
    const QColor poor = shot.pixelColor(bar_left);
    QVERIFY2(poor.red() > 130 && poor.green() < 70, qPrintable(poor.name()));

    // A route drawn far from the road is flagged when it is added; undo removes the flag.
    const std::size_t flags = view->coverage().flags.size();
    RouteDocument* routes = w.routes();
    routes->AddRoute(
        "far", {road.head<2>() + Eigen::Vector2d(0, 60), road.head<2>() + Eigen::Vector2d(20, 60)});
    QVERIFY(view->coverage().flags.size() > flags);
    QVERIFY(warning->text().contains("far"));
    routes->undo_stack()->undo();
    QCOMPARE(view->coverage().flags.size(), flags);

    // Off: overlay, legend and warning go.
    coverage->setChecked(false);
    QVERIFY(!legend->isVisible());
    QVERIFY(!warning->isVisible());
  }

  void MeasureToolMeasuresAndEditsNothing() {
    MainWindow w(SmallCampus(3, 64));
    w.resize(1024, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    MapView* view = w.map_view();
    auto* measure = w.findChild<QAction*>(QStringLiteral("MeasureToolAction"));
    QVERIFY(measure);
    measure->trigger();
    QVERIFY(view->IsMeasureMode());
    const int undo_index = w.routes()->undo_stack()->index();
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> measured;
    connect(view, &MapView::Measured, this,
            [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
              measured.push_back({p, q});
            });
    QSignalSpy cancelled(view, &MapView::MeasureCancelled);
    const Eigen::Vector2d a(0, 0), b(30, 40);
    Click(view, WidgetPosition(view, a));
    QTest::mouseMove(view, WidgetPosition(view, b));
    Click(view, WidgetPosition(view, b));
    QCOMPARE(measured.size(), std::size_t{1});
    const auto [from, to] = measured[0];
    // Within the size of a pixel (the clicks are rounded to pixels).
    QVERIFY2(std::abs((to - from).norm() - 50.0) < 1.0,
             qPrintable(QString::number((to - from).norm())));
    QVERIFY(w.statusBar()->currentMessage().startsWith("Distance 5"));
    Click(view, WidgetPosition(view, b));  // starts a new measurement
    view->setFocus();
    QTest::keyClick(view, Qt::Key_Escape);
    QCOMPARE(cancelled.count(), 1);
    QCOMPARE(w.routes()->undo_stack()->index(), undo_index);
    QCOMPARE(static_cast<int>(w.routes()->routes().size()), 2);
    // Select ends it.
    w.findChild<QAction*>(QStringLiteral("SelectToolAction"))->trigger();
    QVERIFY(!view->IsMeasureMode());
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::MapToolsTest)
#include "map_tools_test.moc"

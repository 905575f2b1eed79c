// The studio's default layout at 1024x700 and 1600x1000, compared with baseline screenshots
// (tests/data/studio_layout_<W>x<H>.png, stored at half size): the window as shown, with
// Layers, Routes, View comparison and Evaluation open, matches its baseline within an SSIM
// tolerance, and no dock overlaps another, the status bar or the window's edge. On failure
// the output and a diff image are written next to the build (VIEWSEQ_TEST_OUTPUT_DIR);
// VIEWSEQ_UPDATE_BASELINES=1 rewrites the baselines. The comparison is checked to fail on a
// different layout (the side docks closed).
#include <vtk_glew.h>
// clang-format off
#include "widgets/main_window.h"
// clang-format on

#include <QDockWidget>
#include <QScreen>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>

#include <opencv2/core.hpp>

#include "engine/synthesis/view_quality.h"
#include "tests/widgets/studio_test_fixture.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/map_view.h"

namespace viewseq::widgets {

// Structural similarity the half-size window must keep with its baseline. Runs on one machine
// give 1.0000; with the side docks closed both sizes give 0.78-0.79. The margin is for other
// renderer and font versions moving edges by a pixel, which a judged layout survives.
constexpr double kMinSsim = 0.93;

class LayoutBaselineTest : public QObject {
  Q_OBJECT

 private:
  testing::OwnCache cache_;

  // The first dock that overlaps another dock, the status bar or leaves the window; empty
  // when none does.
  static QString OverlapProblem(MainWindow& w) {
    std::vector<std::pair<QString, QRect>> shown;
    for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
      if (!dock->isVisible() || dock->isFloating() || dock->visibleRegion().isEmpty()) continue;
      shown.push_back({dock->objectName(), QRect(dock->mapTo(&w, QPoint(0, 0)), dock->size())});
    }
    const QRect status(w.statusBar()->mapTo(&w, QPoint(0, 0)), w.statusBar()->size());
    for (std::size_t i = 0; i < shown.size(); ++i) {
      if (!w.rect().contains(shown[i].second)) return shown[i].first + " leaves the window";
      if (shown[i].second.intersects(status)) return shown[i].first + " covers the status bar";
      for (std::size_t j = i + 1; j < shown.size(); ++j) {
        if (shown[i].second.intersects(shown[j].second)) {
          return shown[i].first + " overlaps " + shown[j].first;
        }
      }
    }
    return shown.size() < 2 ? QStringLiteral("fewer than two docks shown") : QString();
  }

  static cv::Mat ToMat(const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
    return cv::Mat(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.bits()),
                   rgb.bytesPerLine())
        .clone();
  }

  // The window as a user sees it, at half size (the stored baselines' size).
  static QImage HalfShot(MainWindow& w) {
    QTest::qWait(100);
    QCoreApplication::processEvents();
    const QImage shot = testing::GrabWindow(w).convertToFormat(QImage::Format_RGB888);
    return shot.scaled(shot.size() / 2, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
  }

  // Amplified absolute difference, red where a pixel differs by more than 48 levels.
  static QImage DiffImage(const QImage& a, const QImage& b) {
    QImage diff(a.size(), QImage::Format_RGB32);
    for (int y = 0; y < a.height(); ++y) {
      for (int x = 0; x < a.width(); ++x) {
        const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
        const int d = std::max({std::abs(p.red() - q.red()), std::abs(p.green() - q.green()),
                                std::abs(p.blue() - q.blue())});
        diff.setPixelColor(x, y, d > 48 ? QColor(255, 0, 0) : QColor(d * 5, d * 5, d * 5));
      }
    }
    return diff;
  }

 private slots:
  void initTestCase() {
    // No cached campus map: the window shows the world and its routes, the same every run.
    QVERIFY(cache_.Install());
  }

  void MatchesBaselineWithoutOverlap_data() {
    QTest::addColumn<QSize>("size");
    QTest::newRow("1024x700") << QSize(1024, 700);
    QTest::newRow("1600x1000") << QSize(1600, 1000);
  }
  void MatchesBaselineWithoutOverlap() {
    QFETCH(QSize, size);
    const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
    if (screen.width() < size.width() || screen.height() < size.height()) {
      QSKIP("the screen is smaller than the layout to test (run Xvfb with 1920x1200)");
    }
    MainWindow w(testing::SmallCampus(3, 64));
    w.resize(size);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    for (const char* name : {"LayersDock", "RoutesDock", "ViewComparisonDock", "EvaluationDock"}) {
      auto* dock = w.findChild<QDockWidget*>(QString::fromLatin1(name));
      QVERIFY(dock);
      dock->show();
    }
    w.findChild<QDockWidget*>(QStringLiteral("ViewComparisonDock"))->raise();
    w.findChild<QDockWidget*>(QStringLiteral("RoutesDock"))->raise();
    const QImage shot = HalfShot(w);
    QCOMPARE(w.size(), size);
    const QString problem = OverlapProblem(w);
    QVERIFY2(problem.isEmpty(), qPrintable(problem));

    const QString name = QStringLiteral("studio_layout_%1x%2").arg(size.width()).arg(size.height());
    const QString baseline_file = QStringLiteral(VIEWSEQ_SOURCE_DIR "/tests/data/") + name + ".png";
    const QString out_dir = QStringLiteral(VIEWSEQ_TEST_OUTPUT_DIR);
    if (qEnvironmentVariableIsSet("VIEWSEQ_UPDATE_BASELINES")) {
      QVERIFY(shot.save(baseline_file));
      QSKIP("baseline written");
    }
    const QImage baseline = QImage(baseline_file).convertToFormat(QImage::Format_RGB888);
    QVERIFY2(!baseline.isNull(), qPrintable(baseline_file + " is missing"));
    QCOMPARE(shot.size(), baseline.size());
    const double ssim = Ssim(ToMat(shot), ToMat(baseline));
    qInfo("%s: SSIM %.4f with the baseline", qPrintable(name), ssim);
    if (ssim < kMinSsim) {
      shot.save(out_dir + "/" + name + "_output.png");
      DiffImage(shot, baseline).save(out_dir + "/" + name + "_diff.png");
      QFAIL(qPrintable(QStringLiteral("%1 differs from its baseline: SSIM %2 < %3; wrote "
                                      "%1_output.png and %1_diff.png to %4")
                           .arg(name)
                           .arg(ssim)
                           .arg(kMinSsim)
                           .arg(out_dir)));
    }

    // The comparison tells layouts apart: with the side docks closed it fails.
    for (const char* dock : {"LayersDock", "RoutesDock"}) {
      w.findChild<QDockWidget*>(QString::fromLatin1(dock))->close();
    }
    const double other = Ssim(ToMat(HalfShot(w)), ToMat(baseline));
    qInfo("%s without the side docks: SSIM %.4f", qPrintable(name), other);
    QVERIFY2(other < kMinSsim, qPrintable(QString::number(other)));
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::LayoutBaselineTest)

#include "layout_baseline_test.moc"

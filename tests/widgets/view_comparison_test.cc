// Tests of the view comparison: three images at one size, the figures under them, keyboard
// stepping, the Fig. 8 overlay and a screenshot baseline.
#include "widgets/view_comparison.h"

#include <QSignalSpy>
#include <QTest>

#include <opencv2/imgproc.hpp>

#include "tests/widgets/inspection_test_util.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace {

using testing::TestImage;

constexpr int kW = 160, kH = 120, kWin = 20;

std::vector<cv::Rect> Grid(int scale = 1) {
  std::vector<cv::Rect> rects;
  for (int y = 0; y + kWin <= kH; y += kWin) {
    for (int x = 0; x + kWin <= kW; x += kWin) {
      rects.emplace_back(x * scale, y * scale, kWin * scale, kWin * scale);
    }
  }
  return rects;
}

// Rows of a simple street scene: sky on top, trees and buildings, road at the bottom.
std::vector<ObjectClass> Classes(int variant) {
  std::vector<ObjectClass> classes;
  for (int r = 0; r < kH / kWin; ++r) {
    for (int c = 0; c < kW / kWin; ++c) {
      ObjectClass k = ObjectClass::kSky;
      if (r >= 2) k = (c + variant) % 3 == 0 ? ObjectClass::kTree : ObjectClass::kBuilding;
      if (r >= 4) k = ObjectClass::kUniform;
      classes.push_back(k);
    }
  }
  return classes;
}

ComparisonLocation MakeLocation(int i, bool with_actual) {
  ComparisonLocation location;
  location.name = "location " + std::to_string(i);
  if (with_actual) {
    location.actual.image_bgr = TestImage(kW, kH, i);
    location.actual.window_rects = Grid();
    location.actual.window_classes = Classes(0);
  }
  location.proposed.image_bgr = TestImage(kW, kH, i);
  cv::GaussianBlur(location.proposed.image_bgr, location.proposed.image_bgr, cv::Size(5, 5), 1.5);
  location.proposed.window_rects = Grid();
  location.proposed.window_classes = Classes(0);
  location.proposed.window_classes[20] = ObjectClass::kTree;
  location.scaled.image_bgr = TestImage(kW, kH, i + 1);
  location.scaled.window_rects = Grid();
  location.scaled.window_classes = Classes(1);
  ComputeComparisonFigures(&location);
  return location;
}

}  // namespace

class ViewComparisonTest : public QObject {
  Q_OBJECT

 private slots:
  void ShowsThreeImagesOfTheSameSize() {
    ViewComparison comparison;
    comparison.resize(900, 360);
    std::vector<ComparisonLocation> locations = {MakeLocation(0, true), MakeLocation(1, true)};
    // An actual photograph of another resolution is drawn at the generated views' size.
    cv::resize(locations[1].actual.image_bgr, locations[1].actual.image_bgr, cv::Size(320, 240));
    locations[1].actual.window_rects = Grid(2);
    comparison.SetLocations(locations);
    comparison.show();
    QVERIFY(QTest::qWaitForWindowExposed(&comparison));
    for (int index : {0, 1}) {
      comparison.SetCurrentIndex(index);
      QApplication::processEvents();
      const QSize shown = comparison.Canvas(ViewComparison::kProposed)->ImageRectInWidget().size();
      QVERIFY(!shown.isEmpty());
      QVERIFY(shown.width() >= 200);
      for (auto column :
           {ViewComparison::kActual, ViewComparison::kProposed, ViewComparison::kScaled}) {
        ViewCanvas* canvas = comparison.Canvas(column);
        QVERIFY(canvas->HasImage());
        QCOMPARE(canvas->ImageSize(), QSize(kW, kH));
        QCOMPARE(canvas->ImageRectInWidget().size(), shown);
        QCOMPARE(canvas->WindowCount(), 48);
      }
    }
  }

  void FiguresUnderEachViewAreTheComputedOnes() {
    ComparisonLocation location = MakeLocation(3, true);
    QVERIFY(location.proposed.ssim && location.scaled.ssim);
    // The blurred copy is far more similar to actual than the other pattern.
    QVERIFY(*location.proposed.ssim > 0.6);
    QVERIFY(*location.scaled.ssim < *location.proposed.ssim);
    QVERIFY(location.proposed.label_agreement);
    QVERIFY(std::abs(*location.proposed.label_agreement - 47.0 / 48.0) < 1e-12);
    int same = 0;
    for (std::size_t i = 0; i < 48; ++i) same += Classes(0)[i] == Classes(1)[i] ? 1 : 0;
    QVERIFY(location.scaled.label_agreement);
    QVERIFY(std::abs(*location.scaled.label_agreement - same / 48.0) < 1e-12);
    QVERIFY(same < 48);

    ViewComparison comparison;
    comparison.SetLocations({location});
    QCOMPARE(comparison.FiguresText(ViewComparison::kProposed),
             QStringLiteral("SSIM %1   labels %2 %")
                 .arg(*location.proposed.ssim, 0, 'f', 3)
                 .arg(100.0 * 47.0 / 48.0, 0, 'f', 1));
    QVERIFY(comparison.FiguresText(ViewComparison::kScaled)
                .startsWith(QStringLiteral("SSIM %1").arg(*location.scaled.ssim, 0, 'f', 3)));
  }

  void WithoutActualThereAreNoFigures() {
    ComparisonLocation location = MakeLocation(2, false);
    QVERIFY(!location.proposed.ssim);
    QVERIFY(!location.scaled.label_agreement);
    ViewComparison comparison;
    comparison.SetLocations({location});
    QVERIFY(!comparison.Canvas(ViewComparison::kActual)->HasImage());
    QVERIFY(comparison.Canvas(ViewComparison::kProposed)->HasImage());
    QVERIFY(comparison.FiguresText(ViewComparison::kProposed).contains("SSIM -"));
  }

  void KeyboardStepsThroughLocationsAndEmitsTheSelection() {
    ViewComparison comparison;
    comparison.SetLocations({MakeLocation(0, true), MakeLocation(1, true), MakeLocation(2, true)});
    QSignalSpy spy(&comparison, &ViewComparison::CurrentLocationChanged);
    QTest::keyClick(&comparison, Qt::Key_Right);
    QTest::keyClick(&comparison, Qt::Key_Right);
    QTest::keyClick(&comparison, Qt::Key_Right);  // clamped at the last
    QTest::keyClick(&comparison, Qt::Key_Left);
    QCOMPARE(spy.count(), 3);
    QCOMPARE(spy.at(0).at(0).toInt(), 1);
    QCOMPARE(spy.at(1).at(0).toInt(), 2);
    QCOMPARE(spy.at(2).at(0).toInt(), 1);
    QCOMPARE(comparison.CurrentIndex(), 1);
    QTest::keyClick(&comparison, Qt::Key_Home);
    QCOMPARE(comparison.CurrentIndex(), 0);
  }

  void OverlayMarksTreesBuildingsAndUniformButNotSky() {
    ViewComparison comparison;
    comparison.resize(900, 360);
    comparison.SetLocations({MakeLocation(0, true)});
    comparison.show();
    QVERIFY(QTest::qWaitForWindowExposed(&comparison));
    ViewCanvas* canvas = comparison.Canvas(ViewComparison::kActual);
    auto pixel_at_window = [&](int window) {
      const QImage shot = canvas->grab().toImage();
      return shot.pixelColor(canvas->WindowCentreInWidget(window) * shot.devicePixelRatio());
    };
    const int tree_window = 2 * 8 + 0;  // row 2, column 0 of variant 0
    const int building_window = 2 * 8 + 1;
    const int uniform_window = 5 * 8 + 3;
    const int sky_window = 0;
    QVERIFY(Classes(0)[tree_window] == ObjectClass::kTree);
    QCOMPARE(pixel_at_window(tree_window), ObjectClassQColor(ObjectClass::kTree));
    QCOMPARE(pixel_at_window(building_window), ObjectClassQColor(ObjectClass::kBuilding));
    QCOMPARE(pixel_at_window(uniform_window), ObjectClassQColor(ObjectClass::kUniform));
    QVERIFY(pixel_at_window(sky_window) != ObjectClassQColor(ObjectClass::kSky));
    comparison.SetOverlayVisible(false);
    QVERIFY(pixel_at_window(tree_window) != ObjectClassQColor(ObjectClass::kTree));
  }

  void ScreenshotMatchesBaseline() {
    ViewComparison comparison;
    comparison.setStyleSheet(QStringLiteral("font-family: 'DejaVu Sans'; font-size: 9pt;"));
    comparison.resize(720, 300);
    comparison.SetLocations({MakeLocation(0, true)});
    comparison.show();
    QVERIFY(QTest::qWaitForWindowExposed(&comparison));
    VIEWSEQ_EXPECT_BASELINE(comparison.grab().toImage(), "inspection_comparison_baseline");
  }
};

}  // namespace viewseq::widgets

QTEST_MAIN(viewseq::widgets::ViewComparisonTest)
#include "view_comparison_test.moc"

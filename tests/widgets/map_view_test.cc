// The map view renders what it is given where it projects, matches a baseline image, and
// picks what is under the cursor.
#include <vtk_glew.h>
// clang-format off
#include "widgets/map_view.h"
// clang-format on

#include <QDir>
#include <QSignalSpy>
#include <QtTest>
#include <cmath>

#include "tests/widgets/widget_test_support.h"

namespace viewseq::widgets {
namespace {

constexpr Rgb kBackground{0.1, 0.1, 0.1};

// A known scene: a trajectory along x with cameras, a box and a tree, a route with locations.
MapScene KnownScene() {
  MapScene scene;
  for (int i = 0; i <= 20; ++i) {
    scene.truth_trajectory.emplace_back(-20.0 + 2 * i, -5.0, 1.2);
  }
  for (int i = 0; i <= 10; ++i) {
    SceneCamera c;
    c.id = i;
    c.position = Eigen::Vector3d(-20.0 + 4 * i, -5.0, 1.2);
    c.forward = Eigen::Vector3d::UnitX();
    scene.cameras.push_back(c);
  }
  SceneBox box;
  box.min = Eigen::Vector3d(-15, 5, 0);
  box.max = Eigen::Vector3d(-5, 12, 10);
  box.color = {0.8, 0.5, 0.4};
  scene.boxes.push_back(box);
  SceneTree tree;
  tree.base = Eigen::Vector3d(10, 8, 0);
  scene.trees.push_back(tree);
  SceneRoute route;
  route.id = 1;
  route.vertices = {{0, -12}, {15, -12}, {15, 0}};
  for (int i = 0; i < 3; ++i) {
    SceneLocation loc;
    loc.id = i;
    loc.name = "P0" + std::to_string(i);
    loc.position = Eigen::Vector3d(5.0 * i, -12, 1.2);
    route.locations.push_back(loc);
  }
  scene.routes.push_back(route);
  for (int i = 0; i < 200; ++i) {
    ScenePoint p;
    p.position = Eigen::Vector3d(-18 + 0.18 * i, 16 + std::sin(i * 0.3), 0.05 * i);
    p.observations = i % 7;
    scene.points.push_back(p);
  }
  return scene;
}

bool IsBackground(const QImage& image, const QPointF& p) {
  const QColor c =
      image.pixelColor(static_cast<int>(std::lround(p.x() * image.devicePixelRatio())),
                       static_cast<int>(std::lround(p.y() * image.devicePixelRatio())));
  return std::abs(c.red() - 26) <= 3 && std::abs(c.green() - 26) <= 3 &&
         std::abs(c.blue() - 26) <= 3;
}

// True when any pixel within `radius` logical pixels of p is not background.
bool DrawnNear(const QImage& image, const QPointF& p, int radius = 2) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const QPointF q(p.x() + dx, p.y() + dy);
      if (q.x() < 0 || q.y() < 0 || q.x() >= image.width() || q.y() >= image.height()) continue;
      if (!IsBackground(image, q)) return true;
    }
  }
  return false;
}

}  // namespace

class MapViewTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<MapView> MakeView() {
    auto view = std::make_unique<MapView>();
    view->setFixedSize(400, 300);
    view->SetBackground(kBackground);
    view->show();
    if (!QTest::qWaitForWindowExposed(view.get())) return nullptr;
    view->SetScene(KnownScene(), true);
    return view;
  }

 private slots:
  void TrajectoryIsDrawnWhereItProjects() {
    auto view = MakeView();
    QVERIFY(view);
    const QImage image = view->Snapshot();
    QVERIFY(!image.isNull());
    QCOMPARE(image.width(), static_cast<int>(400 * image.devicePixelRatio()));
    // Points on the trajectory between two camera glyphs project onto drawn pixels.
    int drawn = 0;
    for (double x : {-17.0, -9.0, -1.0, 7.0, 15.0}) {
      const auto p = view->ProjectToWidget(Eigen::Vector3d(x, -5.0, 1.2));
      QVERIFY(p.has_value());
      QVERIFY(p->x() > 0 && p->x() < 400 && p->y() > 0 && p->y() < 300);
      if (DrawnNear(image, *p)) ++drawn;
    }
    QCOMPARE(drawn, 5);
    // Far from everything (between the trajectory and the points, away from the grid lines,
    // which are off here) stays background.
    view->SetLayerVisible(MapLayer::kGrid, false);
    view->SetLayerVisible(MapLayer::kScaleBar, false);
    view->SetLayerVisible(MapLayer::kAxes, false);
    const QImage clean = view->Snapshot();
    const auto empty = view->ProjectToWidget(Eigen::Vector3d(2.0, 3.0, 0.0));
    QVERIFY(empty.has_value());
    QVERIFY(IsBackground(clean, *empty));
    // Hiding the trajectory layer clears its pixels.
    view->SetLayerVisible(MapLayer::kTruthTrajectory, false);
    view->SetLayerVisible(MapLayer::kCameras, false);
    const QImage hidden = view->Snapshot();
    const auto on_line = view->ProjectToWidget(Eigen::Vector3d(-17.0, -5.0, 1.2));
    QVERIFY(!DrawnNear(hidden, *on_line, 1));
  }

  void MatchesBaseline() {
    auto view = MakeView();
    QVERIFY(view);
    view->SetLayerVisible(MapLayer::kScaleBar, false);
    view->SetLayerVisible(MapLayer::kLocations, false);  // labels depend on font rendering
    const QImage image = view->Snapshot().convertToFormat(QImage::Format_RGB32);
    const QString baseline_file =
        QStringLiteral(VIEWSEQ_SOURCE_DIR "/tests/data/map_view_baseline.png");
    const QString out_dir = QStringLiteral(VIEWSEQ_TEST_OUTPUT_DIR);
    if (qEnvironmentVariableIsSet("VIEWSEQ_UPDATE_BASELINES")) {
      QVERIFY(image.save(baseline_file));
      QSKIP("baseline written");
    }
    QImage baseline(baseline_file);
    QVERIFY2(!baseline.isNull(), qPrintable(baseline_file + " is missing"));
    baseline = baseline.convertToFormat(QImage::Format_RGB32);
    QCOMPARE(image.size(), baseline.size());
    // Tolerance: llvmpipe versions differ in rasterisation of line ends and blending; a pixel
    // counts as different when a channel differs by more than 48, and up to 1.5 % may.
    QImage diff(image.size(), QImage::Format_RGB32);
    diff.fill(Qt::black);
    int different = 0;
    double total = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor a = image.pixelColor(x, y), b = baseline.pixelColor(x, y);
        const int d = std::max({std::abs(a.red() - b.red()), std::abs(a.green() - b.green()),
                                std::abs(a.blue() - b.blue())});
        total += d;
        if (d > 48) {
          ++different;
          diff.setPixelColor(x, y, QColor(255, 0, 0));
        } else if (d > 0) {
          diff.setPixelColor(x, y, QColor(d * 5, d * 5, d * 5));
        }
      }
    }
    const double fraction = static_cast<double>(different) / (image.width() * image.height());
    const double mean = total / (image.width() * image.height());
    if (fraction > 0.015 || mean > 4.0) {
      image.save(out_dir + "/map_view_output.png");
      diff.save(out_dir + "/map_view_diff.png");
      QFAIL(qPrintable(QStringLiteral("differs from baseline: %1 % pixels, mean %2; wrote "
                                      "map_view_output.png and map_view_diff.png to %3")
                           .arg(fraction * 100)
                           .arg(mean)
                           .arg(out_dir)));
    }
  }

  void PicksCameraAndLocation() {
    auto view = MakeView();
    QVERIFY(view);
    const auto cam = view->ProjectToWidget(Eigen::Vector3d(-12.0, -5.0, 1.2));  // camera 2
    MapPick pick = view->PickAt(cam->toPoint());
    QCOMPARE(static_cast<int>(pick.kind), static_cast<int>(MapPick::Kind::kCamera));
    QCOMPARE(pick.id, 2);
    const auto loc = view->ProjectToWidget(Eigen::Vector3d(10.0, -12.0, 1.2));
    pick = view->PickAt(loc->toPoint());
    QCOMPARE(static_cast<int>(pick.kind), static_cast<int>(MapPick::Kind::kLocation));
    QCOMPARE(pick.index, 2);
    QVERIFY(pick.Describe().contains("Location"));
    // A click reports the pick.
    QSignalSpy spy(view.get(), &MapView::Picked);
    QTest::mouseClick(view.get(), Qt::LeftButton, {}, cam->toPoint());
    QCOMPARE(spy.count(), 1);
    // Nothing nearby: the ground position under the cursor.
    const auto ground_at = view->ProjectToWidget(Eigen::Vector3d(3.0, 2.0, 0.0));
    pick = view->PickAt(ground_at->toPoint());
    QCOMPARE(static_cast<int>(pick.kind), static_cast<int>(MapPick::Kind::kGround));
    QVERIFY((pick.position.head<2>() - Eigen::Vector2d(3.0, 2.0)).norm() < 0.3);
  }

  void OverlayIsDrawnAndCleared() {
    auto view = MakeView();
    QVERIFY(view);
    view->SetLayerVisible(MapLayer::kGrid, false);
    view->SetLayerVisible(MapLayer::kScaleBar, false);
    view->SetLayerVisible(MapLayer::kAxes, false);
    // A frustum-like segment, a highlighted point and a patch in the empty space between the
    // trajectory and the points.
    const Eigen::Vector3d a(-4.0, 2.0, 0.5), b(4.0, 2.0, 0.5), point(0.0, 4.0, 0.5);
    MapOverlay overlay;
    overlay.segments.push_back({a, b});
    overlay.points.push_back(point);
    overlay.patches.push_back({Eigen::Vector3d(8, 2, 0.5), Eigen::Vector3d(10, 2, 0.5),
                               Eigen::Vector3d(10, 4, 0.5), Eigen::Vector3d(8, 4, 0.5)});
    const auto mid = view->ProjectToWidget((a + b) / 2);
    const auto dot = view->ProjectToWidget(point);
    const auto patch = view->ProjectToWidget(Eigen::Vector3d(9, 3, 0.5));
    QVERIFY(mid && dot && patch);
    QVERIFY(IsBackground(view->Snapshot(), *mid));
    view->SetOverlay(overlay);
    const QImage drawn = view->Snapshot();
    QVERIFY(DrawnNear(drawn, *mid));
    QVERIFY(DrawnNear(drawn, *dot));
    QVERIFY(!IsBackground(drawn, *patch));
    view->SetOverlay(MapOverlay());
    const QImage cleared = view->Snapshot();
    QVERIFY(IsBackground(cleared, *mid));
    QVERIFY(IsBackground(cleared, *patch));
  }

  void GroundAtInvertsProjection() {
    auto view = MakeView();
    QVERIFY(view);
    for (const Eigen::Vector2d& g :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(-14, 9), Eigen::Vector2d(12, -10)}) {
      const auto p = view->ProjectToWidget(Eigen::Vector3d(g.x(), g.y(), 0));
      QVERIFY(p.has_value());
      const auto back = view->GroundAt(p->toPoint());
      QVERIFY(back.has_value());
      QVERIFY2((*back - g).norm() < 0.25, qPrintable(QString::number((*back - g).norm())));
    }
  }

  void ZoomAndThreeDViewKeepSceneVisible() {
    auto view = MakeView();
    QVERIFY(view);
    const auto before = view->ProjectToWidget(Eigen::Vector3d(10, 0, 0));
    view->Zoom(2.0);
    const auto after = view->ProjectToWidget(Eigen::Vector3d(10, 0, 0));
    const auto centre_before = QPointF(200, 150);
    QVERIFY(std::abs((after->x() - centre_before.x()) / (before->x() - centre_before.x()) - 2.0) <
            0.1);
    view->SetTopView(false);
    QVERIFY(!view->IsTopView());
    const QImage image = view->Snapshot();
    int drawn = 0;
    for (double x : {-17.0, -1.0, 15.0}) {
      const auto p = view->ProjectToWidget(Eigen::Vector3d(x, -5.0, 1.2));
      if (p && DrawnNear(image, *p)) ++drawn;
    }
    QCOMPARE(drawn, 3);
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::MapViewTest)

#include "map_view_test.moc"

// Picking and drawing are correct on a high-DPI screen (device pixel ratio 2): a click at the
// logical position of a world point picks that point, and a route drawn with clicks lands
// where the cursor was.
#include <vtk_glew.h>
// clang-format off
#include "widgets/map_view.h"
// clang-format on

#include <QtTest>

#include "tests/widgets/widget_test_support.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"

namespace viewseq::widgets {

class MapViewHiDpiTest : public QObject {
  Q_OBJECT

 private slots:
  void PickingUsesDevicePixels() {
    MapView view;
    view.setFixedSize(300, 240);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QCOMPARE(view.devicePixelRatioF(), 2.0);
    MapScene scene;
    for (int i = 0; i < 9; ++i) {
      SceneCamera c;
      c.id = 100 + i;
      c.position = Eigen::Vector3d(-20 + 5.0 * i, (i % 3) * 6.0 - 6.0, 1);
      scene.cameras.push_back(c);
    }
    view.SetScene(scene, true);
    const QImage image = view.Snapshot();
    QCOMPARE(image.width(), 600);  // rendered at device resolution
    for (const SceneCamera& c : scene.cameras) {
      const auto p = view.ProjectToWidget(c.position);
      QVERIFY(p.has_value());
      QVERIFY(p->x() > 0 && p->x() < 300 && p->y() > 0 && p->y() < 240);
      const MapPick pick = view.PickAt(p->toPoint());
      QCOMPARE(static_cast<int>(pick.kind), static_cast<int>(MapPick::Kind::kCamera));
      QCOMPARE(pick.id, c.id);
    }
    // Clicking to draw: the vertex lands under the cursor.
    RouteDocument doc;
    RouteEditor editor(&view, &doc);
    const int id = editor.Start();
    const auto a = view.ProjectToWidget(Eigen::Vector3d(-12, 3, 0));
    const auto b = view.ProjectToWidget(Eigen::Vector3d(14, -4, 0));
    QTest::mouseClick(&view, Qt::LeftButton, {}, a->toPoint());
    QTest::mouseClick(&view, Qt::LeftButton, {}, b->toPoint());
    editor.Finish();
    const StudioRoute* r = doc.Find(id);
    QVERIFY(r != nullptr);
    QCOMPARE(static_cast<int>(r->vertices.size()), 2);
    QVERIFY((r->vertices[0] - Eigen::Vector2d(-12, 3)).norm() < 0.5);
    QVERIFY((r->vertices[1] - Eigen::Vector2d(14, -4)).norm() < 0.5);
  }
};

}  // namespace viewseq::widgets

int main(int argc, char** argv) {
  qputenv("QT_SCALE_FACTOR", "2");
  viewseq::widgets::testing::SetTestSurfaceFormat();
  QApplication app(argc, argv);
  viewseq::widgets::MapViewHiDpiTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "map_view_hidpi_test.moc"

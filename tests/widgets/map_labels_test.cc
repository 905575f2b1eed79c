// Location labels at low zoom: decluttered (none overlaps another, most hidden when they
// would pile up), every route keeps at least one label even beside a parallel route, and
// zooming in brings labels back.
#include <vtk_glew.h>
// clang-format off
#include "widgets/map_view.h"
// clang-format on

#include <QtTest>
#include <cstdio>

#include "tests/widgets/widget_test_support.h"

namespace viewseq::widgets {
namespace {

// Two 200 m routes 1.5 m apart (a route drawn beside the road), a location every 5 m.
MapScene ParallelRoutes() {
  MapScene scene;
  for (int r = 0; r < 2; ++r) {
    SceneRoute route;
    route.id = r + 1;
    route.name = r == 0 ? "road" : "kerb";
    const double y = 1.5 * r;
    route.vertices = {{0, y}, {200, y}};
    for (int i = 0; i <= 40; ++i) {
      SceneLocation loc;
      loc.id = i;
      char name[32];
      std::snprintf(name, sizeof(name), "%s:P%02d", route.name.c_str(), i);
      loc.name = name;
      loc.position = Eigen::Vector3d(5.0 * i, y, 1.2);
      route.locations.push_back(loc);
    }
    scene.routes.push_back(route);
  }
  return scene;
}

}  // namespace

class MapLabelsTest : public QObject {
  Q_OBJECT

 private:
  static int CountOf(const std::vector<MapLabel>& labels, const QString& prefix) {
    int n = 0;
    for (const MapLabel& l : labels) n += l.text.startsWith(prefix);
    return n;
  }

 private slots:
  void LowZoomLabelsDeclutterAndEveryRouteKeepsOne() {
    MapView view;
    view.setFixedSize(500, 400);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.SetScene(ParallelRoutes(), true);
    (void)view.Snapshot();  // a render declutters
    const std::vector<MapLabel> far = view.VisibleLocationLabels();
    // Most of the 82 labels would pile up at 2 px per metre: they are hidden.
    QVERIFY2(far.size() >= 2 && far.size() <= 41, qPrintable(QString::number(far.size())));
    for (std::size_t i = 0; i < far.size(); ++i) {
      for (std::size_t j = i + 1; j < far.size(); ++j) {
        QVERIFY2(!far[i].rect.adjusted(0.01, 0.01, -0.01, -0.01).intersects(far[j].rect),
                 qPrintable(far[i].text + " overlaps " + far[j].text));
      }
    }
    // Each route keeps its name on the map.
    QVERIFY2(CountOf(far, "road:") >= 1, "the first route lost all its labels");
    QVERIFY2(CountOf(far, "kerb:") >= 1, "the route beside it lost all its labels");
    // Zooming in brings labels back.
    view.Zoom(6);
    (void)view.Snapshot();
    const std::vector<MapLabel> near = view.VisibleLocationLabels();
    QVERIFY2(near.size() > far.size(),
             qPrintable(QStringLiteral("%1 -> %2").arg(far.size()).arg(near.size())));
    // Hidden with their layer.
    view.SetLayerVisible(MapLayer::kLocations, false);
    (void)view.Snapshot();
    QVERIFY(view.VisibleLocationLabels().empty());
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::MapLabelsTest)

#include "map_labels_test.moc"

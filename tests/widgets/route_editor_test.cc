// Drawing a route with synthesised mouse and key events gives the expected vertices and
// locations; every edit is undoable, drags merge into one step, Esc cancels.
#include <vtk_glew.h>
// clang-format off
#include "widgets/route_editor.h"
// clang-format on

#include <QMouseEvent>
#include <QSignalSpy>
#include <QtTest>

#include "tests/widgets/widget_test_support.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {

class RouteEditorTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<MapView> view_;
  std::unique_ptr<RouteDocument> doc_;
  std::unique_ptr<RouteEditor> editor_;

  QPoint At(double x, double y) const {
    const auto p = view_->ProjectToWidget(Eigen::Vector3d(x, y, 0));
    return p ? p->toPoint() : QPoint(-1, -1);
  }
  void Click(double x, double y) { QTest::mouseClick(view_.get(), Qt::LeftButton, {}, At(x, y)); }
  void Drag(QPoint from, QPoint to) {
    auto send = [&](QEvent::Type type, QPoint pos, Qt::MouseButtons buttons) {
      QMouseEvent e(type, QPointF(pos), view_->mapToGlobal(QPointF(pos)), Qt::LeftButton, buttons,
                    Qt::NoModifier);
      QCoreApplication::sendEvent(view_.get(), &e);
    };
    send(QEvent::MouseButtonPress, from, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i)
      send(QEvent::MouseMove, from + (to - from) * i / 5, Qt::LeftButton);
    send(QEvent::MouseButtonRelease, to, Qt::NoButton);
  }
  const StudioRoute& Route(int id) const { return *doc_->Find(id); }

 private slots:
  void init() {
    view_ = std::make_unique<MapView>();
    view_->setFixedSize(500, 400);
    view_->show();
    QVERIFY(QTest::qWaitForWindowExposed(view_.get()));
    MapScene scene;
    scene.truth_trajectory = {{-60, -50, 0}, {60, 50, 0}};  // sets the extent
    view_->SetScene(scene, true);
    view_->SetGridSpacing(5);
    doc_ = std::make_unique<RouteDocument>();
    editor_ = std::make_unique<RouteEditor>(view_.get(), doc_.get());
    connect(doc_.get(), &RouteDocument::RoutesChanged, this,
            [this] { view_->SetRoutes(doc_->SceneRoutes()); });
  }
  void cleanup() {
    editor_.reset();
    doc_.reset();
    view_.reset();
  }

  void DrawGivesVerticesAndLocations() {
    editor_->SetSnapToGrid(true);
    editor_->SetDefaultSpacing(10);
    const int id = editor_->Start();
    QVERIFY(view_->IsDrawMode());
    // Clicks slightly off the grid points; snapping puts them on it.
    Click(0.6, -0.4);
    Click(30.4, 0.7);
    Click(29.6, 20.3);
    QTest::keyClick(view_.get(), Qt::Key_Return);
    QVERIFY(!editor_->IsActive());
    QVERIFY(!view_->IsDrawMode());
    const StudioRoute& r = Route(id);
    QCOMPARE(static_cast<int>(r.vertices.size()), 3);
    QVERIFY((r.vertices[0] - Eigen::Vector2d(0, 0)).norm() < 1e-9);
    QVERIFY((r.vertices[1] - Eigen::Vector2d(30, 0)).norm() < 1e-9);
    QVERIFY((r.vertices[2] - Eigen::Vector2d(30, 20)).norm() < 1e-9);
    QCOMPARE(r.LengthM(), 50.0);
    // Positions every 10 m, restarting at the turn, which gets two locations (one per
    // direction): 0, 10, 20, 30a, 30b, 40, 50.
    const auto locs = PlaceRouteLocations(r.vertices, r.spacing_m);
    QCOMPARE(static_cast<int>(locs.size()), 7);
    QVERIFY(std::abs(locs[0].heading_rad) < 1e-9);
    QVERIFY((locs[3].position.head<2>() - Eigen::Vector2d(30, 0)).norm() < 1e-9);
    QVERIFY((locs[4].position.head<2>() - Eigen::Vector2d(30, 0)).norm() < 1e-9);
    QVERIFY(std::abs(locs[3].heading_rad) < 1e-9);
    QVERIFY(std::abs(locs[4].heading_rad - M_PI / 2) < 1e-9);
    QVERIFY((locs[6].position.head<2>() - Eigen::Vector2d(30, 20)).norm() < 1e-9);
    // The view shows them.
    QCOMPARE(static_cast<int>(view_->scene().routes.at(0).locations.size()), 7);
    // Picking a location on the map names it.
    const MapPick pick = view_->PickAt(At(10, 0));
    QCOMPARE(static_cast<int>(pick.kind), static_cast<int>(MapPick::Kind::kLocation));
  }

  // A route package before format 1.2 does not record its placement spacing; it is
  // recovered from the locations, and nothing is claimed when no spacing reproduces them. A
  // recorded spacing is taken when it places them.
  void SpacingIsRecoveredFromPlacedLocations() {
    const std::vector<Eigen::Vector2d> route = {{0, 0}, {23, 0}, {23, 17}};
    std::vector<Eigen::Vector2d> positions;
    for (const SceneLocation& l : PlaceRouteLocations(route, 4.0)) {
      positions.push_back(l.position.head<2>());
    }
    QVERIFY(positions.size() > 8);
    const std::optional<double> spacing = SpacingThatPlaces(route, positions);
    QVERIFY(spacing.has_value());
    QVERIFY(std::abs(*spacing - 4.0) < 1e-6);
    QCOMPARE(SpacingThatPlaces(route, positions, 4.0), std::optional<double>(4.0));
    const std::optional<double> despite = SpacingThatPlaces(route, positions, 5.0);
    QVERIFY(despite.has_value() && std::abs(*despite - 4.0) < 1e-6);  // 5 m places others
    positions[2].x() += 0.5;                                          // not a placement any more
    QVERIFY(!SpacingThatPlaces(route, positions, 4.0).has_value());
    QVERIFY(!SpacingThatPlaces(route, positions).has_value());
    QVERIFY(!SpacingThatPlaces(route, {{0, 0}}).has_value());
  }

  void WithoutSnapVerticesFollowTheCursor() {
    const int id = editor_->Start();
    Click(3.3, 4.4);
    Click(-20.2, 7.9);
    QTest::mouseDClick(view_.get(), Qt::LeftButton, {}, At(-20.2, 7.9));
    QVERIFY(!editor_->IsActive());
    const StudioRoute& r = Route(id);
    QVERIFY(r.vertices.size() >= 2);
    // One logical pixel is about 0.3 m at this zoom.
    QVERIFY((r.vertices[0] - Eigen::Vector2d(3.3, 4.4)).norm() < 0.4);
    QVERIFY((r.vertices[1] - Eigen::Vector2d(-20.2, 7.9)).norm() < 0.4);
  }

  void UndoRedoRestoreEachState() {
    editor_->SetSnapToGrid(true);
    QUndoStack* stack = doc_->undo_stack();
    std::vector<std::vector<StudioRoute>> states{doc_->routes()};
    const int id = editor_->Start();
    states.push_back(doc_->routes());
    for (auto [x, y] : {std::pair{0.0, 0.0}, {20.0, 0.0}, {20.0, 20.0}}) {
      Click(x, y);
      states.push_back(doc_->routes());
    }
    // Drag the middle vertex while drawing: many moves, one undo step.
    const int before_drag = stack->count();
    Drag(At(20, 0), At(25, -10));
    QCOMPARE(stack->count(), before_drag + 1);
    QTest::keyClick(view_.get(), Qt::Key_Return);
    states.push_back(doc_->routes());
    QVERIFY((Route(id).vertices[1] - Eigen::Vector2d(25, -10)).norm() < 1e-9);
    doc_->RenameRoute(id, "renamed");
    states.push_back(doc_->routes());
    doc_->SetSpacing(id, 5);
    states.push_back(doc_->routes());
    const int n = static_cast<int>(states.size());
    for (int i = n - 2; i >= 0; --i) {
      stack->undo();
      QVERIFY2(doc_->routes() == states[i], qPrintable(QString("undo to state %1").arg(i)));
    }
    for (int i = 1; i < n; ++i) {
      stack->redo();
      QVERIFY2(doc_->routes() == states[i], qPrintable(QString("redo to state %1").arg(i)));
    }
  }

  void DeleteRemovesSelectedVertexAndEscCancels() {
    editor_->SetSnapToGrid(true);
    const int id = editor_->Start();
    Click(0, 0);
    Click(10, 0);
    Click(10, 10);
    QTest::keyClick(view_.get(), Qt::Key_Delete);  // the last added vertex is selected
    QCOMPARE(static_cast<int>(Route(id).vertices.size()), 2);
    QTest::keyClick(view_.get(), Qt::Key_Return);
    QCOMPARE(static_cast<int>(doc_->routes().size()), 1);
    // A second route, cancelled: nothing of it remains.
    editor_->Start();
    QCOMPARE(static_cast<int>(doc_->routes().size()), 2);
    Click(-10, -10);
    Click(-20, -10);
    QTest::keyClick(view_.get(), Qt::Key_Escape);
    QVERIFY(!editor_->IsActive());
    QCOMPARE(static_cast<int>(doc_->routes().size()), 1);
    QCOMPARE(static_cast<int>(Route(id).vertices.size()), 2);
  }

  void DuplicateAndRemoveRoutes() {
    const int a = doc_->AddRoute("a", {{0, 0}, {10, 0}});
    const int b = doc_->DuplicateRoute(a);
    QVERIFY(b != a);
    QCOMPARE(Route(b).vertices, Route(a).vertices);
    doc_->SetRouteVisible(a, false);
    QCOMPARE(static_cast<int>(doc_->SceneRoutes().size()), 1);
    doc_->RemoveRoute(b);
    QCOMPARE(static_cast<int>(doc_->routes().size()), 1);
    doc_->undo_stack()->undo();
    QCOMPARE(static_cast<int>(doc_->routes().size()), 2);
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::RouteEditorTest)

#include "route_editor_test.moc"
